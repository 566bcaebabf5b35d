"""tcf-segmenters: the ``euclidean`` and ``lccp`` segmenter backends of tcf.

The entry point ``tcf_segmenters.plugin`` registers ``segmenter/euclidean`` and
``segmenter/lccp``; open3d and scipy are imported only by :mod:`tcf_segmenters.euclidean`,
:mod:`tcf_segmenters.lccp` and :mod:`tcf_segmenters.supervoxels`.
"""

from tcf_segmenters.config import EuclideanConfig, LccpConfig

__all__ = ["EuclideanConfig", "LccpConfig"]
