"""Tabletop extraction (thesis Sec. 4.3.1): table plane, its 2D convex hull, the polygonal prism.

Input: (N, 3) points in metres in one frame (``world``, z up, or a camera frame with the
sensor at the origin); NaN/inf rows allowed. Output: a :class:`Tabletop` whose masks are over
the *input* rows, so every point is classified (NaN rows are neither table nor object).

Order of the work, so that the expensive steps run on few points:

1. RANSAC (:func:`tcf.perception.geometry.ransac_plane`: open3d's ``segment_plane`` algorithm,
   vectorised and deterministic for a seed, which open3d's is not) on a voxel-downsampled copy
   (open3d, 5 mm: a 250k-point Kinect frame becomes ~45k points);
2. the plane is refitted to the RANSAC inliers by least squares (as PCL's
   ``setOptimizeCoefficients``), its normal oriented (up, +z, in ``world``; towards the sensor,
   the origin, in any other frame), and the inliers are recomputed on the full cloud by
   distance (one vectorised product), so every input point is classified;
3. the table is the largest connected patch of inliers (a coarse 2D grid): inliers at the
   table's height elsewhere (the robot's base, a bin rim far away) must not widen the hull;
4. 2D convex hull of the table points in the plane's own basis (:func:`plane_basis`);
5. polygonal prism: points whose height above the plane is in the band and whose projection
   is inside the hull (half-plane tests, only on the points of the height band).

The thesis filters outliers (Sec. 4.3 step 1) before this; tcf runs the statistical filter
afterwards and only on the prism points (:func:`tcf.perception.pipeline.perceive`): RANSAC is
robust to outliers by construction, outliers only matter for the object points, and the
filter's k-NN search costs O(N log N) in the points it sees (0.15-0.8 s on a whole 250k-point
frame, 10-30 ms on the ~9k prism points). The result is close, not identical: the filter's
mean and std become statistics of the tabletop points instead of the whole (table-dominated)
frame. Measured on a 3-box Kinect frame: filtering first keeps 7124 of the 8975 prism
points, filtering the prism keeps 7882 (91 % of the points get the same verdict); of the 775
points only the prism filter keeps, 760 are object pixels in the renderer's ground truth and
15 table pixels (edge pixels that took an object's depth). The plane moved by 1 mm. An
outlier within 1 cm of the plane could widen the hull (step 3 drops isolated ones).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import QhullError

from tcf.perception.config import PerceptionConfig
from tcf.perception.errors import (
    CloudUnitsError,
    EmptyCloudError,
    NoPlaneError,
    NoValidPointsError,
    TableNotDominantError,
)
from tcf.perception.geometry import (
    column_mean,
    dot_rows,
    fit_plane_lsq,
    largest_patch_hull,
    plane_basis,
    points_in_convex_polygon,
    ransac_plane,
)
from tcf.plane import Plane

log = logging.getLogger("tcf.perception")

_SCALE_FIX = "the coordinates look like millimetres: scale the cloud by 0.001 to metres"


@dataclass
class Tabletop:
    """The table and the points above it.

    Attributes:
        plane: the table plane in the cloud's frame, unit normal pointing up / to the sensor.
        table_mask: (N,) bool over the input rows: points of the table.
        object_mask: (N,) bool over the input rows: points in the polygonal prism (tabletop objects).
        hull_2d: (K, 2) the table's convex hull, counter-clockwise, in the plane basis (m).
        origin: (3,) the basis' origin on the plane: the table points' centroid, projected (m).
        basis: (2, 3) orthonormal in-plane axes u, v (u x v = plane normal).
        finite_mask: (N,) bool: rows with finite coordinates.
        timings: seconds per step (``validate``, ``downsample``, ``ransac``, ``refit``,
            ``hull``, ``prism``, ``total``).
    """

    plane: Plane
    table_mask: np.ndarray
    object_mask: np.ndarray
    hull_2d: np.ndarray
    origin: np.ndarray
    basis: np.ndarray
    finite_mask: np.ndarray
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def frame(self) -> str:
        """The frame of the plane and of every array."""
        return self.plane.frame

    def to_plane_2d(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) coordinates of the points' projections in the plane basis (m)."""
        return (np.asarray(points, float) - self.origin) @ self.basis.T

    @property
    def hull_3d(self) -> np.ndarray:
        """(K, 3) the hull's vertices on the plane, in the cloud's frame (m)."""
        return self.origin + self.hull_2d @ self.basis

    def contains(self, points: np.ndarray, tol: float = 0.0) -> np.ndarray:
        """(N,) bool: the points' projections are inside the table hull (within ``tol`` m)."""
        return points_in_convex_polygon(self.to_plane_2d(points), self.hull_2d, tol)

    def to_dict(self) -> dict:
        """JSON-friendly summary."""
        return {
            "plane": self.plane.to_dict(),
            "table_points": int(self.table_mask.sum()),
            "object_points": int(self.object_mask.sum()),
            "hull_3d": self.hull_3d.round(5).tolist(),
            "timings": dict(self.timings),
        }


def orient_plane(
    coefficients: np.ndarray,
    frame: str,
    up: np.ndarray | None = None,
    viewpoint: np.ndarray | None = None,
) -> np.ndarray:
    """Plane coefficients with the normal's sign chosen consistently.

    The first rule that applies: ``up`` given -> ``n . up > 0``; ``viewpoint`` given -> the
    viewpoint on the positive side; ``frame == "world"`` -> ``n_z > 0`` (world is z up);
    otherwise a camera frame -> the origin (the sensor) on the positive side, i.e. ``d > 0``.
    """
    c = np.asarray(coefficients, float).copy()
    if up is not None:
        flip = c[:3] @ np.asarray(up, float) < 0
    elif viewpoint is not None:
        flip = c[:3] @ np.asarray(viewpoint, float) + c[3] < 0
    elif frame == "world":
        flip = c[2] < 0
    else:
        flip = c[3] < 0
    return -c if flip else c


def _check_spread(points: np.ndarray, cfg: PerceptionConfig) -> None:
    """Raise :class:`CloudUnitsError` when the cloud's spread is ~1000x what a tabletop has in metres."""
    sample = points[:: max(1, len(points) // 20_000)]  # the median of a strided sample is plenty
    spread = np.median(np.abs(sample - np.median(sample, axis=0)), axis=0).max()
    if spread > cfg.millimetre_spread:
        raise CloudUnitsError(
            f"the point cloud spreads {spread:.1f} units around its median (median absolute deviation); "
            f"a tabletop scene in metres spreads well under {cfg.millimetre_spread} m: looks like millimetres",
            _SCALE_FIX + " (or raise perception.millimetre_spread for a scene this large)",
        )


def _no_plane(found: int, valid: int, cfg: PerceptionConfig, why: str = "") -> NoPlaneError:
    need = max(cfg.min_plane_points, int(np.ceil(cfg.min_plane_fraction * valid)))
    # Without a more specific reason the plane exists but is small: say the table must dominate.
    why = why or (
        f" (perception.min_plane_fraction={cfg.min_plane_fraction:g}): the table is not the dominant surface in view"
    )
    return NoPlaneError(
        f"no table plane: the best plane has {found} inliers within {cfg.plane_threshold} m "
        f"({100.0 * found / max(valid, 1):.1f}% of {valid} valid points), at least {need} are needed{why}",
        "check that the table is in the sensor's view and the cloud is in metres; or lower "
        "perception.min_plane_fraction / perception.min_plane_points, or raise perception.plane_threshold",
    )


def _check_tilt(
    plane: Plane, frame: str, up: np.ndarray | None, found: int, valid: int, cfg: PerceptionConfig
) -> None:
    """Raise :class:`TableNotDominantError` when the largest plane is tilted beyond ``max_table_tilt_deg``.

    Only where "up" is known: an explicit ``up``, or the ``world`` frame (z up). RANSAC returns
    the plane with the most inliers; when that is a wall or the side of a large object the
    table is not the dominant surface, and taking the wall for the table would put every
    "object" in the wrong place without a word.
    """
    if up is None and frame != "world":
        return
    axis = np.asarray(up, float) / np.linalg.norm(up) if up is not None else np.array([0.0, 0.0, 1.0])
    tilt = float(np.degrees(np.arccos(np.clip(abs(plane.normal @ axis), 0.0, 1.0))))
    if tilt <= cfg.max_table_tilt_deg:
        return
    what = "world +z" if up is None else f"up {np.round(axis, 3).tolist()}"
    raise TableNotDominantError(
        f"the largest plane ({found} of {valid} valid points) is tilted {tilt:.0f} deg from {what}, more than "
        f"perception.max_table_tilt_deg={cfg.max_table_tilt_deg:g}: it is not a table (a wall? a large object's "
        "side?) and the table is not the dominant surface in view",
        "crop the cloud to the table and what stands on it, and check the frame (input.frame=world needs z up; "
        "give input.frame=camera with input.extrinsics otherwise); for a tilted table raise perception.max_table_tilt_deg",
    )


def extract_tabletop(
    points: np.ndarray,
    cfg: PerceptionConfig | None = None,
    seed: int = 0,
    frame: str = "world",
    up: np.ndarray | None = None,
    viewpoint: np.ndarray | None = None,
) -> Tabletop:
    """Find the table plane, its hull and the points above it (see the module docstring).

    Args:
        points: (N, 3) coordinates in metres in ``frame``; NaN/inf rows allowed.
        cfg: parameters (defaults: :class:`PerceptionConfig`).
        seed: RANSAC seed: the same seed and points give the same result.
        frame: the points' frame; decides the normal's orientation (:func:`orient_plane`).
        up, viewpoint: optional overrides of the orientation rule.

    Raises:
        EmptyCloudError: no points. NoValidPointsError: no finite point.
        CloudUnitsError: the cloud looks like millimetres. NoPlaneError: no plane with enough inliers.
        TableNotDominantError: the largest plane is tilted from up (``world`` frame or ``up`` given).
    """
    import open3d as o3d

    cfg = cfg or PerceptionConfig()
    timings: dict[str, float] = {}
    t_start = t = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal t
        now = time.perf_counter()
        timings[name] = now - t
        t = now

    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(pts) == 0:
        raise EmptyCloudError(
            "the point cloud is empty (0 points)", "check the sensor capture or the cloud file that was loaded"
        )
    # One finite test on the row sums (NaN and inf propagate, inf - inf is NaN): 5x faster
    # than isfinite(...).all(axis=1) on a (N, 3) array.
    finite = np.isfinite(pts[:, 0] + pts[:, 1] + pts[:, 2])
    index = np.flatnonzero(finite)
    if len(index) == 0:
        raise NoValidPointsError(
            f"all {len(pts)} points of the cloud are NaN or infinite",
            "check that the sensor sees something within its working range (depth image all invalid?)",
        )
    p = np.compress(finite, pts, axis=0)  # finite points; `index` maps them back to input rows
    valid = len(p)
    _check_spread(p, cfg)
    if valid < max(cfg.ransac_points, 3):
        raise _no_plane(0, valid, cfg, ": too few valid points")
    lap("validate")

    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(p))
    sample = cloud.voxel_down_sample(cfg.plane_downsample) if cfg.plane_downsample > 0 else cloud
    if len(sample.points) < max(cfg.ransac_points, 3):
        sample = cloud  # tiny cloud: RANSAC on every point
    lap("downsample")

    sampled = np.asarray(sample.points)
    coeffs, sample_inliers = ransac_plane(
        sampled, cfg.plane_threshold, cfg.ransac_iterations, cfg.ransac_points, seed
    )
    lap("ransac")

    if np.linalg.norm(coeffs[:3]) < 1e-12:
        raise _no_plane(0, valid, cfg, ": no sample of points spans a plane")
    if np.count_nonzero(sample_inliers) >= 3:
        # Least-squares refit on the RANSAC inliers (PCL's setOptimizeCoefficients); the voxel
        # centroids already average the noise, and 45k points cost 1 ms where 230k cost 6.
        coeffs = fit_plane_lsq(sampled[sample_inliers])
    coeffs = orient_plane(coeffs, frame, up, viewpoint)
    height = dot_rows(p, coeffs[:3]) + coeffs[3]  # signed, positive above the table / towards the sensor
    inliers = np.abs(height) <= cfg.plane_threshold
    if abs(coeffs[3]) > cfg.millimetre_offset:
        raise CloudUnitsError(
            f"the table plane is {abs(coeffs[3]):.1f} units from the frame origin; a sensor in metres "
            f"is within {cfg.millimetre_offset} m of it: looks like millimetres",
            _SCALE_FIX,
        )
    plane = Plane(coeffs, frame)
    lap("refit")

    inlier_rows = np.flatnonzero(inliers)
    if len(inlier_rows) < max(cfg.min_plane_points, cfg.min_plane_fraction * valid, 3):
        raise _no_plane(len(inlier_rows), valid, cfg)
    _check_tilt(plane, frame, up, len(inlier_rows), valid, cfg)
    basis = plane_basis(plane.normal)
    q = np.take(p, inlier_rows, axis=0)
    origin = plane.project(column_mean(q)[None])[0]
    uv = dot_rows(q, basis) - basis @ origin  # no centred (N, 3) copy
    try:
        on_table, hull = largest_patch_hull(uv, cfg.table_component_cell)
    except (QhullError, ValueError) as exc:
        raise _no_plane(len(inlier_rows), valid, cfg, ": the table points are collinear") from exc
    found = int(on_table.sum())
    if found < max(cfg.min_plane_points, cfg.min_plane_fraction * valid, 3):
        raise _no_plane(found, valid, cfg, " in one connected patch")
    # Inliers outside the largest patch but inside its hull (a patch boxed in by objects) are table too.
    other = ~on_table
    on_table[other] = points_in_convex_polygon(uv[other], hull)
    lap("hull")

    if cfg.prism_excludes_table:  # a point is table or object, never both
        band = (height > cfg.plane_threshold) & (height >= cfg.min_height) & (height <= cfg.max_height)
    else:
        band = (height >= cfg.min_height) & (height <= cfg.max_height)
    band_rows = np.flatnonzero(band)
    in_prism = points_in_convex_polygon(dot_rows(p[band_rows], basis) - basis @ origin, hull)

    table_mask = np.zeros(len(pts), dtype=bool)
    table_mask[index[inlier_rows[on_table]]] = True
    object_mask = np.zeros(len(pts), dtype=bool)
    object_mask[index[band_rows[in_prism]]] = True
    table_mask &= ~object_mask  # only when prism_excludes_table is False: objects win, as PCL's prism
    lap("prism")
    timings["total"] = time.perf_counter() - t_start
    log.debug(
        "tabletop: plane %s, %d table and %d object points of %d valid (%.1f ms)",
        np.round(plane.coefficients, 4).tolist(),
        int(table_mask.sum()),
        int(object_mask.sum()),
        valid,
        1e3 * timings["total"],
    )
    return Tabletop(plane, table_mask, object_mask, hull, origin, basis, finite, timings)
