"""Parameters of perception (tabletop extraction, outlier filter, object modelling).

Every length is in metres, every angle in degrees (as the name says), in the frame of the
cloud being perceived. Only OmegaConf-friendly types, so the dataclass can be a Hydra
structured config (``perception.KEY=VALUE``) and a misspelt key is a config error.

The thesis (Sec. 4.3, 4.4.1) names the algorithms but few values; where the thesis author's
code (``tos_supervoxels``: PCL ``SACSegmentation`` with a 0.01 m distance threshold, prism
height limits, a minimum cluster size) gives one, the comment says so; the other values are
ours and say why.
"""

from __future__ import annotations

from dataclasses import dataclass

from tcf.errors import ConfigError


@dataclass
class PerceptionConfig:
    """Perception parameters (SI units); the RANSAC seed is the caller's (``perceive(..., seed)``)."""

    # --- statistical outlier removal (thesis Sec. 4.3 step 1, PCL StatisticalOutlierRemoval) ---
    mean_k: int = 10  # neighbours whose mean distance is each point's statistic
    std_ratio: float = 1.0  # drop points whose statistic exceeds mean + std_ratio * std

    # --- table plane by RANSAC (Sec. 4.3.1 step 1) ---
    plane_threshold: float = 0.01  # inlier distance to the plane (m), the author's PCL value
    ransac_iterations: int = 1000
    ransac_points: int = 3  # points per RANSAC hypothesis
    plane_downsample: float = 0.005  # voxel size (m) of the copy RANSAC runs on; classification uses every point
    # "No plane" when the table has fewer inliers than either bound (of the finite points).
    min_plane_fraction: float = 0.1
    min_plane_points: int = 100
    # The table is the largest connected patch of plane inliers on a grid of this cell (m):
    # other inliers at table height (the robot's base, a distant shelf) must not widen the hull.
    table_component_cell: float = 0.02
    # The table is horizontal: in ``world`` (or with an explicit ``up``) the largest plane's normal
    # must be within this of up, else that plane is a wall or a big object's side and the table is
    # not the dominant surface (an error, not a silently wrong table). Camera-frame clouds without
    # extrinsics have no known up and are not checked.
    max_table_tilt_deg: float = 30.0
    # A plausible table, not the largest plane (tcf.perception.tabletop): up to table_candidates planes
    # of at least table_candidate_fraction of the valid points are found one after the other; of the
    # ones that qualify (min_plane_fraction, tilt) a plane with a parallel one nearer the sensor is not
    # the table (a floor behind a table: the floor was the largest plane), then the most points above it
    # in its prism wins. Planes within table_parallel_deg are parallel.
    table_candidates: int = 3
    table_candidate_fraction: float = 0.05
    # RANSAC's stopping confidence for the planes after the first (hypotheses until an all-inlier sample
    # was drawn with this probability at the best plane's inlier ratio): they only have to be found to be
    # compared. The usual 0.99: 300 instead of 1000 hypotheses on the ~25 %-inlier residual of a cluttered
    # frame. The first plane keeps 1 - 1e-8 (open3d's segment_plane default).
    table_candidate_probability: float = 0.99
    table_parallel_deg: float = 15.0
    # ... and "nearer" means at least this far (m) on the sensor's side: a table top stands higher over a floor,
    # a plane through the tops of objects on the table (mOSD learn39: 23k inliers) lower over the table.
    table_floor_gap: float = 0.3
    # A plane after the largest competes only when its patches cover this share of their hull's 2 cm cells:
    # planes RANSAC fitted through box tops at several heights covered 0.2-0.4 of it (tests/test_perception.py).
    table_min_coverage: float = 0.5
    # The table's full extent: inlier patches of at least this share of the largest one's points join it
    # (a pile of objects cut a real table in two: one strip was the table and the pile was dropped).
    table_join_fraction: float = 0.2
    # Warnings (a log line and a flag in perception.json): the table holds less than warn_table_fraction
    # of the valid points; more points above the table lie outside its hull, within warn_discard_margin
    # (m) of it, than inside; the chosen plane is the farthest of the large parallel planes (the floor?).
    warn_table_fraction: float = 0.15
    warn_discard_margin: float = 0.15

    # --- polygonal prism (Sec. 4.3.1 steps 2-3): height band above the table (m) ---
    # The thesis gives no value; the author's tos_supervoxels uses zmin = 0.02 and zmax = 2.0
    # (PCL setHeightLimits). 2.5 mm keeps thin objects; prism_excludes_table keeps the table's
    # own noise out of the band.
    min_height: float = 0.0025
    max_height: float = 2.0
    # A point is either table or object (Sec. 4.3.1: the plane's points are the table), so the
    # band starts above the inlier band when True. With a Kinect (sigma ~2 mm at 1 m) about 3.5 %
    # of the table's own points lie above 2.5 mm and would otherwise become object points.
    prism_excludes_table: bool = True

    # --- object modelling (Sec. 4.4.1, 5.1, 5.2) ---
    refine_top: bool = True  # principal directions and top centroid from the top surface only
    # Rule: dir1/dir3 along the sides of the top's minimum-area rectangle, not its principal axes
    # (Sec. 5.1): a square top has no principal axes, and the PCA's arbitrary diagonal made 5 cm cubes
    # 7 cm wide for the grasp (packed blocks). false: PCA, as the thesis.
    directions_from_outline: bool = True
    top_max_angle_deg: float = 45.0  # the top plane's normal is within this of the table normal
    # Inlier distance (m) of the top-surface plane: ~2.5 sigma of the Kinect's noise at 1 m.
    top_plane_threshold: float = 0.005
    top_ransac_iterations: int = 200  # a segment has a few thousand points: 200 hypotheses suffice
    # Planes tried, largest first (a box shows at most 5 faces), before falling back to all points.
    top_max_planes: int = 5
    top_min_points: int = 10  # a top surface needs at least this many points ...
    top_min_fraction: float = 0.05  # ... and this share of the segment (a tall box seen from above: ~9 %)
    min_object_points: int = 100  # smaller segments are dropped (the author's ROS node: th_points = 100)
    # Rule (docs/rules.md): segments thinner than this (m) merge into the neighbour with the most points
    # within merge_sliver_gap (tcf.perception.slivers): each side face LCCP cut off a tall box was an extra
    # object blocking its neighbours. 0: off (the thesis's segments).
    merge_sliver_thickness: float = 0.02
    merge_sliver_gap: float = 0.01
    # Rule: a segment of two colour groups this far apart in CIE a*b* chroma is cut in two
    # (tcf.perception.color_split); the default scene went from 23/30 to 30/30 cleared. 0: off (geometry
    # only, as the thesis; for multi-coloured objects). Parts: connected within split_color_gap (m),
    # min_object_points points and merge_sliver_thickness thick, at most split_color_max_parts.
    split_color_delta: float = 30.0
    split_color_gap: float = 0.01
    split_color_max_parts: int = 4
    # Touching segments less than this far apart in a*b* chroma are merged (tcf.perception.color_merge):
    # real frames cut bowls, cups and printed boxes at seams that are no object boundary. 0: off (the
    # default: tcf's simulated touching objects may share a colour); perception=real sets it.
    merge_color_delta: float = 0.0
    merge_color_gap: float = 0.01  # m: segments with points this close touch
    # Segments of one chroma (within this a*b* distance) on both sides of a nearer segment in the image, at
    # most merge_occluded_gap (m) apart, are one object behind an occluder (tcf.perception.occlusion; organized
    # clouds whose sensor position is known). 0: off (default); perception=real sets it.
    merge_occluded_delta: float = 0.0
    merge_occluded_gap: float = 0.25

    # --- size guards ---
    # Tabletop points above this count are voxel-downsampled (with a logged notice) before the
    # outlier filter, the segmenter and modelling; every input point still gets a label.
    max_points: int = 100_000
    max_points_voxel: float = 0.003  # voxel (m) used then
    # A whole cloud with more finite points than this (a scanner's, not a depth camera's: a
    # Kinect frame is 0.3M) is voxel-downsampled at max_points_voxel before the table search,
    # with a logged notice; every input point still gets its voxel's label. The table search is
    # linear in the points: 2.8M points cost ~2 s and ~0.7 GB. 0: no limit.
    max_input_points: int = 2_000_000
    # Unit check: a median absolute deviation of the points above this (m, any axis), or a
    # plane offset above millimetre_offset (m), means the cloud is in millimetres.
    millimetre_spread: float = 5.0
    millimetre_offset: float = 100.0

    def __post_init__(self) -> None:
        if self.plane_downsample < 0:
            raise ConfigError(
                f"perception.plane_downsample ({self.plane_downsample} m) must be >= 0",
                "give the voxel size of the copy the table RANSAC runs on, e.g. perception.plane_downsample=0.005",
            )
        if not 0.0 < self.table_candidate_probability < 1.0:
            raise ConfigError(
                f"perception.table_candidate_probability ({self.table_candidate_probability}) must be in (0, 1)",
                "give RANSAC's stopping confidence for the later table candidates, e.g. "
                "perception.table_candidate_probability=0.99",
            )
        if self.split_color_delta < 0 or self.split_color_gap <= 0 or self.split_color_max_parts < 1:
            raise ConfigError(
                f"perception.split_color_delta ({self.split_color_delta}) must be >= 0, split_color_gap "
                f"({self.split_color_gap} m) > 0 and split_color_max_parts ({self.split_color_max_parts}) >= 1",
                "e.g. perception.split_color_delta=30 (0: no colour split), perception.split_color_gap=0.01",
            )
