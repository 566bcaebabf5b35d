"""tcf-segmenters: the ``euclidean`` and ``lccp`` segmenter backends of tcf.

The entry point ``tcf_segmenters.plugin`` registers ``segmenter/euclidean`` and
``segmenter/lccp``; the heavy imports (open3d, scipy) happen only in the factory modules
:mod:`tcf_segmenters.euclidean` and :mod:`tcf_segmenters.lccp` (and
:mod:`tcf_segmenters.supervoxels`, which the latter imports).
"""

from tcf_segmenters.config import EuclideanConfig, LccpConfig

__all__ = ["EuclideanConfig", "LccpConfig"]
