"""Parameters of the ``euclidean`` and ``lccp`` segmenters (the ``segmenter`` group's schemas).

Only OmegaConf-friendly types and no heavy import: the registry imports this module when it
lists plugins and builds the ConfigStore. Lengths are metres, angles degrees (as in PCL's
LCCP API, so values from the thesis and PCL examples carry over), weights dimensionless.
Positions (``viewpoint``) are in the frame of the cloud being segmented (``world``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional


@dataclass
class EuclideanConfig:
    """Euclidean cluster extraction: connected components of points closer than ``tolerance``.

    Run as open3d's DBSCAN with ``min_points=1`` (every point a core point, so DBSCAN is exactly
    PCL's EuclideanClusterExtraction) on a ``voxel``-downsampled copy; every input point gets
    the label of its voxel.
    """

    name: str = "euclidean"
    tolerance: float = 0.01  # cluster distance (m): points closer than this are in one cluster
    min_points: int = 30  # clusters with fewer input points are left unassigned (-1)
    max_points: int = 1_000_000  # clusters with more input points are left unassigned (-1), as in PCL
    voxel: float = 0.005  # downsampling voxel edge (m); 0 clusters the raw points

    def __post_init__(self) -> None:
        if self.tolerance <= 0.0:
            raise ValueError(f"segmenter.tolerance must be positive (m), got {self.tolerance}")
        if self.voxel < 0.0 or self.voxel >= self.tolerance:
            raise ValueError(
                f"segmenter.voxel ({self.voxel}) must be in [0, tolerance = {self.tolerance}) m: "
                "a voxel as large as the cluster distance would bridge gaps"
            )
        if self.min_points < 1 or self.max_points < self.min_points:
            raise ValueError(f"need 1 <= segmenter.min_points <= max_points, got {self.min_points}, {self.max_points}")


@dataclass
class LccpConfig:
    """VCCS supervoxels (Papon et al. 2013) + LCCP (Stein et al. 2014), see :mod:`tcf_segmenters.lccp`.

    Defaults: the thesis's resolutions (Sec. 4.3.2 and its tos_supervoxels set-up: voxels
    5-7.5 mm, seeds 2-3 cm, geometry only) and PCL's LCCP example values for the rest.
    """

    name: str = "lccp"

    # --- VCCS supervoxels -------------------------------------------------------------------
    voxel_resolution: float = 0.0075  # voxel edge (m)
    seed_resolution: float = 0.025  # seed grid edge (m): the supervoxels' size
    spatial_importance: float = 1.0  # w_s of D = sqrt(w_c Dc^2 + w_s Ds^2 / (3 R_seed^2) + w_n Dn^2)
    normal_importance: float = 4.0  # w_n (Dn = 1 - |n_voxel . n_supervoxel|)
    color_importance: float = 0.0  # w_c (Dc = RGB distance, channels in [0, 1]); 0: geometry only (thesis)
    normal_radius: float = 0.02  # voxel normals: open3d hybrid search radius over voxel centroids (m)
    normal_max_nn: int = 30  # ... and at most this many neighbours
    # The point normals are flipped towards (a side of) the sensor. PCL flips them towards the
    # camera-frame origin; our cloud is in world without a sensor origin, so by default the
    # viewing direction is estimated from the cloud (see supervoxels.orient_normals). Set the
    # sensor position (m, frame of the cloud) to use it instead.
    viewpoint: Optional[List[float]] = None

    # --- LCCP ---------------------------------------------------------------------------------
    concavity_tolerance_deg: float = 10.0  # concave connections with normals closer than this are merged (deg)
    use_smoothness_check: bool = True  # a step between near-parallel patches cuts the connection
    smoothness_threshold: float = 0.1  # step slack, in multiples of voxel_resolution
    use_sanity_criterion: bool = True  # singular connections (along the planes' intersection line) are cut
    sanity_angle_deg: float = 60.0  # ... when closer than this to it (deg; PCL's value), relaxed for near-parallel normals
    k_factor: int = 1  # extended convexity: a convex edge needs k common neighbours convex to both (0: off)
    min_segment_size: int = 2  # segments of fewer supervoxels merge into their largest adjacent segment
    min_points: int = 30  # final segments with fewer input points are left unassigned (-1)

    def __post_init__(self) -> None:
        if not 0.0 < self.voxel_resolution < self.seed_resolution:
            raise ValueError(
                f"need 0 < segmenter.voxel_resolution ({self.voxel_resolution}) < "
                f"segmenter.seed_resolution ({self.seed_resolution}) m"
            )
        if min(self.spatial_importance, self.normal_importance, self.color_importance) < 0.0:
            raise ValueError("segmenter.spatial_importance, normal_importance and color_importance must be >= 0")
        if self.normal_radius <= 0.0 or self.normal_max_nn < 3:
            raise ValueError("segmenter.normal_radius must be positive and normal_max_nn at least 3")
        if self.viewpoint is not None and len(self.viewpoint) != 3:
            raise ValueError(f"segmenter.viewpoint must be null or [x, y, z] (m), got {self.viewpoint}")
        if self.k_factor < 0 or self.min_segment_size < 0 or self.min_points < 1:
            raise ValueError("segmenter.k_factor, min_segment_size must be >= 0 and min_points >= 1")
