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

    The defaults are tuned on simulated Kinect frames of the clutter generator's scenes
    (boxes 3-7 cm wide, touching pairs, stacks; ``benchmarks/segmentation_quality.py``): the
    voxel is in the thesis's 5-7.5 mm range, the seed a little under its 2-3 cm (our objects
    are small: a 2 cm seed leaves one supervoxel across a stack's visible 1-2 cm rim), and the
    segmentation is geometric only (colour weight 0), as in the thesis.
    """

    name: str = "lccp"

    # --- VCCS supervoxels -------------------------------------------------------------------
    voxel_resolution: float = 0.006  # voxel edge (m)
    seed_resolution: float = 0.0175  # seed grid edge (m): the supervoxels' size
    spatial_importance: float = 1.0  # w_s of D = sqrt(w_c Dc^2 + w_s Ds^2 / (3 R_seed^2) + w_n Dn^2)
    normal_importance: float = 1.0  # w_n (Dn = 1 - |n_voxel . n_supervoxel|)
    color_importance: float = 0.0  # w_c (Dc = RGB distance, channels in [0, 1]); 0: geometry only (thesis)
    # Voxel normals: "moments" = plane fit to the raw points of the voxel's 3x3x3 block;
    # "open3d" = open3d estimate_normals on the voxel centroids with the radius (m) / max-nn below.
    normal_method: str = "moments"
    normal_radius: float = 0.012
    normal_max_nn: int = 30
    # Normals are flipped towards the sensor. PCL flips them towards the camera-frame origin;
    # our cloud is in world without a sensor origin, so by default the sensor's side is
    # estimated from the cloud (supervoxels.orient_supervoxel_normals). Set the sensor
    # position (m, frame of the cloud, e.g. the Kinect's sensor.position) to use it instead.
    viewpoint: Optional[List[float]] = None

    # --- LCCP ---------------------------------------------------------------------------------
    concavity_tolerance_deg: float = 2.0  # concave connections with normals closer than this are merged (deg)
    # Both patches must lie behind each other's tangent plane, within this angle (deg); None:
    # LCCP's one-sided test only, which takes a top beside a neighbour's side face for a box edge.
    strict_convexity_deg: Optional[float] = 10.0
    k_factor: int = 1  # extended convexity: a convex edge needs k common neighbours convex to both (0: off)
    use_sanity_criterion: bool = True  # singular connections (along the planes' intersection line) are cut
    sanity_angle_deg: float = 60.0  # ... when closer than this to it (deg, PCL's), relaxed for near-parallel normals
    use_smoothness_check: bool = True  # a step between near-parallel patches cuts the connection
    smoothness_threshold: float = 0.2  # step slack, in multiples of voxel_resolution
    min_segment_size: int = 6  # segments of fewer supervoxels merge into their largest adjacent segment
    min_points: int = 30  # final segments with fewer input points are left unassigned (-1)

    def __post_init__(self) -> None:
        if not 0.0 < self.voxel_resolution < self.seed_resolution:
            raise ValueError(
                f"need 0 < segmenter.voxel_resolution ({self.voxel_resolution}) < "
                f"segmenter.seed_resolution ({self.seed_resolution}) m"
            )
        if min(self.spatial_importance, self.normal_importance, self.color_importance) < 0.0:
            raise ValueError("segmenter.spatial_importance, normal_importance and color_importance must be >= 0")
        if self.normal_method not in ("moments", "open3d"):
            raise ValueError(f"segmenter.normal_method must be 'moments' or 'open3d', got {self.normal_method!r}")
        if self.normal_radius <= 0.0 or self.normal_max_nn < 3:
            raise ValueError("segmenter.normal_radius must be positive and normal_max_nn at least 3")
        if self.viewpoint is not None and len(self.viewpoint) != 3:
            raise ValueError(f"segmenter.viewpoint must be null or [x, y, z] (m), got {self.viewpoint}")
        if self.strict_convexity_deg is not None and not 0.0 <= self.strict_convexity_deg <= 90.0:
            raise ValueError(
                f"segmenter.strict_convexity_deg must be null or in [0, 90], got {self.strict_convexity_deg}"
            )
        if self.k_factor < 0 or self.min_segment_size < 0 or self.min_points < 1:
            raise ValueError("segmenter.k_factor, min_segment_size must be >= 0 and min_points >= 1")
