"""Entry point of the ``tcf`` plugin group: registers the ``euclidean`` and ``lccp`` segmenters.

Imports nothing heavy: open3d and scipy are imported by the factory modules
``tcf_segmenters.euclidean`` and ``tcf_segmenters.lccp``.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_segmenters.config import EuclideanConfig, LccpConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy specs of ``segmenter/euclidean`` and ``segmenter/lccp`` to the tcf registry."""
    registry.add(
        "segmenter",
        "euclidean",
        factory="tcf_segmenters.euclidean:create",
        config=EuclideanConfig,
        requires=["numpy", "open3d"],
        description="Euclidean cluster extraction (open3d DBSCAN, min_points=1) on a voxel-downsampled copy",
    )
    registry.add(
        "segmenter",
        "lccp",
        factory="tcf_segmenters.lccp:create",
        config=LccpConfig,
        requires=["numpy", "scipy", "open3d"],
        description="LCCP (Stein et al. 2014) on VCCS supervoxels (Papon et al. 2013), the thesis's segmenter",
    )
