"""Tabletop extraction (thesis Sec. 4.3.1): table plane, its 2D convex hull, the polygonal prism.

Input: (N, 3) points in metres in one frame (``world``, z up, or a camera frame with the
sensor at the origin); NaN/inf rows allowed. Output: a :class:`Tabletop` whose masks are over
the *input* rows, so every point is classified (NaN rows are neither table nor object).

Order of the work, so that the expensive steps run on few points:

1. RANSAC (:func:`tcf.perception.geometry.ransac_plane`: open3d's ``segment_plane`` algorithm,
   vectorised and deterministic for a seed, which open3d's is not) on a downsampled copy: the
   5 mm voxel centroids of the finite points (``plane_downsample``, numpy; a 250k-point Kinect
   frame becomes ~40k points), repeated on
   what the earlier planes left for up to ``table_candidates`` large planes (the candidates);
2. each plane is refitted to its RANSAC inliers by least squares (as PCL's
   ``setOptimizeCoefficients``), its normal oriented (up, +z, in ``world``; towards the sensor,
   the origin, in any other frame), and the inliers are recomputed on the full cloud by
   distance (one vectorised product), so every input point is classified;
3. a candidate's table is its largest connected patch of inliers (a coarse 2D grid) joined by
   the patches of at least ``table_join_fraction`` of its points (a table cut in two by a pile is
   one table; inliers at the table's height elsewhere, the robot's base or a bin rim, are small
   patches and must not widen the hull); 2D convex hull in the plane's basis (:func:`plane_basis`);
4. the table is a plausible candidate, not the largest (:func:`_choose_table`): enough inliers,
   tilted at most ``max_table_tilt_deg`` when up is known, one surface (a later plane's patches
   cover ``table_min_coverage`` of its hull, not box tops at several heights); a candidate with a
   parallel one at least ``table_floor_gap`` nearer the sensor with objects on it is the floor;
   then the one with the most points above it in its prism (other candidates' inliers not
   counted), ties to the larger. Doubts are :data:`WARNINGS` (logged, ``Tabletop.warnings``);
5. polygonal prism: points whose height above the plane is in the band and whose projection
   is inside the hull (half-plane tests, only on the points of the height band).

Why hand-written: open3d and PCL give single planes (``segment_plane``) and PCL's prism, not a
choice among planes; the rule is ours (issue 17: a floor taken for the table, a table found as
one strip of a real cluttered frame).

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
from dataclasses import dataclass, field
from typing import Any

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
    voxel_centroids,
)
from tcf.perception.timing import StageClock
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
        timings: seconds per step (``validate``, ``downsample``, ``ransac``: the candidate planes with
            their least-squares refits and inlier counts, ``hull``, ``prism``, ``total``).
        warnings: ``{"code", "message"}`` per doubt about the table (:data:`WARNINGS`), also logged.
        candidates: per large plane found: coefficients, inliers, tilt, table points, coverage, prism points
            (``points_above``; None for a plane that neither competes nor is parallel to one that does), ``chosen``.
        cpu_timings: process CPU seconds of the same steps (:mod:`tcf.perception.timing`).
    """

    plane: Plane
    table_mask: np.ndarray
    object_mask: np.ndarray
    hull_2d: np.ndarray
    origin: np.ndarray
    basis: np.ndarray
    finite_mask: np.ndarray
    timings: dict[str, float] = field(default_factory=dict)
    warnings: list[dict[str, str]] = field(default_factory=list)
    candidates: list[dict[str, Any]] = field(default_factory=list)
    cpu_timings: dict[str, float] = field(default_factory=dict)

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
            "warnings": list(self.warnings),
            "candidates": list(self.candidates),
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
        "check that the table is in the sensor's view and the cloud is in metres; crop the cloud to the table "
        "and what stands on it (input.crop=[xmin,ymin,zmin,xmax,ymax,zmax] in the input frame, or "
        "input.max_depth=METRES for a camera-frame input); a lower perception.min_plane_fraction can pick the "
        "floor or a wall instead",
    )


@dataclass
class _Candidate:
    """One large plane of the cloud and, once :func:`_fit_extent` ran, its table patch and prism count."""

    coefficients: np.ndarray  # oriented (up / towards the sensor)
    plane: Plane
    height: np.ndarray  # (valid,) signed distance of every finite point (m)
    inliers: np.ndarray  # (valid,) bool, within plane_threshold
    count: int
    tilt: float = 0.0
    on_table: np.ndarray | None = None  # (inliers,) bool: in the table's patches
    hull: np.ndarray | None = None
    origin: np.ndarray | None = None
    basis: np.ndarray | None = None
    found: int = 0  # points of the table patches
    coverage: float = 0.0  # share of the hull's grid cells holding table points
    above: int = 0  # prism points that are no other large plane's inliers (when ``counted``)
    counted: bool = False  # ``above`` was counted: the candidate competes, or is parallel to one that does
    band_rows: np.ndarray | None = None  # rows (of the finite points) in the prism's height band
    uv_band: np.ndarray | None = None  # (band, 2) their plane coordinates (m)
    in_prism: np.ndarray | None = None  # (band,) bool: inside the hull

    def to_dict(self, chosen: bool) -> dict[str, Any]:
        return {"coefficients": [round(float(v), 6) for v in self.coefficients], "inliers": self.count,
                "table_points": self.found, "points_above": self.above if self.counted else None,
                "tilt_deg": round(self.tilt, 1),
                "coverage": round(self.coverage, 3),
                "chosen": chosen}


def _tilt(plane: Plane, frame: str, up: np.ndarray | None) -> float:
    """Degrees between the plane's normal and up (0 when up is unknown: a camera frame without ``up``)."""
    if up is None and frame != "world":
        return 0.0
    axis = np.asarray(up, float) / np.linalg.norm(up) if up is not None else np.array([0.0, 0.0, 1.0])
    return float(np.degrees(np.arccos(np.clip(abs(plane.normal @ axis), 0.0, 1.0))))


def _candidate_planes(
    sampled: np.ndarray, p: np.ndarray, cfg: PerceptionConfig, seed: int, frame: str,
    up: np.ndarray | None, viewpoint: np.ndarray | None,
) -> list[_Candidate]:
    """Up to ``cfg.table_candidates`` planes, largest first: RANSAC on the sample, the plane's sample
    inliers (within 2 thresholds) removed, again; a plane after the first needs ``table_candidate_fraction``
    of the valid points, and its RANSAC stops at ``table_candidate_probability``. Each is refitted by least squares (PCL's setOptimizeCoefficients), oriented and
    its inliers counted on every finite point."""
    out: list[_Candidate] = []
    rest = sampled
    for k in range(max(1, cfg.table_candidates)):
        if len(rest) < max(cfg.ransac_points, 3):
            break
        # A later plane is only compared with the first: RANSAC's usual confidence (the first keeps the default).
        probability = {"probability": cfg.table_candidate_probability} if k else {}
        coeffs, sample_inliers = ransac_plane(rest, cfg.plane_threshold, cfg.ransac_iterations, cfg.ransac_points,
                                              seed + k, **probability)
        if np.linalg.norm(coeffs[:3]) < 1e-12:
            break
        if np.count_nonzero(sample_inliers) >= 3:
            # the voxel centroids already average the noise, and 45k points cost 1 ms where 230k cost 6
            coeffs = fit_plane_lsq(rest[sample_inliers])
        coeffs = orient_plane(coeffs, frame, up, viewpoint)
        height = dot_rows(p, coeffs[:3]) + coeffs[3]  # signed, positive above the table / towards the sensor
        inliers = np.abs(height) <= cfg.plane_threshold
        count = int(inliers.sum())
        if k and count < cfg.table_candidate_fraction * len(p):
            break
        plane = Plane(coeffs, frame)
        out.append(_Candidate(coeffs, plane, height, inliers, count, _tilt(plane, frame, up)))
        rest = rest[np.abs(dot_rows(rest, coeffs[:3]) + coeffs[3]) > 2.0 * cfg.plane_threshold]
    return out


def _band(height: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """(N,) bool: the prism's height band (m above the table)."""
    if cfg.prism_excludes_table:  # a point is table or object, never both
        return (height > cfg.plane_threshold) & (height >= cfg.min_height) & (height <= cfg.max_height)
    return (height >= cfg.min_height) & (height <= cfg.max_height)


def _take_rows(p: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``p[rows]`` keeping the column layout of ``p`` (the (N, 3) view of a (3, N) array)."""
    return np.take(p.T, rows, axis=1).T


def _fit_extent(c: _Candidate, p: np.ndarray, cfg: PerceptionConfig) -> None:
    """The candidate's table patches (:func:`largest_patch_hull`), hull and coverage."""
    rows = np.flatnonzero(c.inliers)
    c.basis = plane_basis(c.plane.normal)
    q = _take_rows(p, rows)
    c.origin = c.plane.project(column_mean(q)[None])[0]
    uv = dot_rows(q, c.basis) - c.basis @ c.origin  # no centred (N, 3) copy
    try:
        on_table, hull = largest_patch_hull(uv, cfg.table_component_cell, join_fraction=cfg.table_join_fraction)
    except (QhullError, ValueError):
        return
    # Inliers outside the patches but inside their hull (a patch boxed in by objects) are table too.
    other = ~on_table
    on_table[other] = points_in_convex_polygon(uv[other], hull)
    c.on_table, c.hull, c.found = on_table, hull, int(on_table.sum())
    c.coverage = _coverage(uv, hull, cfg.table_component_cell, on_table)


def _count_above(c: _Candidate, p: np.ndarray, cfg: PerceptionConfig, others: list[_Candidate]) -> None:
    """The points above the candidate's hull that are no other candidate's inliers (a table's points are not
    objects standing on the floor); the candidate needs its hull (:func:`_fit_extent`)."""
    # The prism of this candidate (kept: the chosen one's is the result, not computed twice), then its points
    # that are no other candidate's inliers. The hull test is per point: the same verdicts on the whole band.
    c.counted = True
    c.band_rows = np.flatnonzero(_band(c.height, cfg))
    c.uv_band = dot_rows(_take_rows(p, c.band_rows), c.basis) - c.basis @ c.origin
    c.in_prism = points_in_convex_polygon(c.uv_band, c.hull)
    counted = c.in_prism.copy()
    for o in others:
        if o is not c:
            counted &= ~o.inliers[c.band_rows]
    c.above = int(counted.sum())


def _coverage(uv: np.ndarray, hull: np.ndarray, cell: float, mask: np.ndarray | None = None) -> float:
    """Share of the ``cell``-sized squares centred inside ``hull`` (m, plane basis) that hold a point of ``uv``:
    a table is one surface (0.7-1 with objects' shadows), a plane through box tops at several heights is fragments (0.3 in one test scene).
    ``mask`` (N,) bool: only those rows of ``uv`` count (None: all)."""
    lo, hi = hull.min(axis=0), hull.max(axis=0)
    n = np.maximum(np.ceil((hi - lo) / cell).astype(int), 1)
    if n[0] * n[1] > 4_000_000:  # a huge plane: coarser cells, the share barely changes
        cell *= float(np.sqrt(n[0] * n[1] / 4_000_000)) + 1e-9
        n = np.maximum(np.ceil((hi - lo) / cell).astype(int), 1)
    gi, gj = np.meshgrid(np.arange(n[0]), np.arange(n[1]), indexing="ij")
    centres = lo + (np.column_stack([gi.ravel(), gj.ravel()]) + 0.5) * cell
    inside = points_in_convex_polygon(centres, hull)
    # One column at a time (a (N, 2) array's axis-wise passes are several times slower), on 10^5 table points.
    i = ((uv[:, 0] - lo[0]) / cell).astype(np.intp)
    j = ((uv[:, 1] - lo[1]) / cell).astype(np.intp)
    np.clip(i, 0, n[0] - 1, out=i)
    np.clip(j, 0, n[1] - 1, out=j)
    i *= n[1]
    i += j
    occupied = np.zeros(n[0] * n[1], dtype=bool)
    occupied[i if mask is None else np.compress(mask, i)] = True
    return float((occupied & inside).sum() / max(int(inside.sum()), 1))


def _parallel(a: _Candidate, b: _Candidate, cfg: PerceptionConfig) -> bool:
    """True when the two planes' normals are within ``table_parallel_deg``."""
    return bool(abs(a.plane.normal @ b.plane.normal) >= np.cos(np.radians(cfg.table_parallel_deg)))


def _nearer(a: _Candidate, b: _Candidate, cfg: PerceptionConfig) -> bool:
    """True when ``a`` is parallel to ``b`` and at least ``table_floor_gap`` on the sensor's side of it: a table
    over the floor, not the tops of objects standing on ``b`` (they form planes too, 0.1-0.2 m up on mOSD)."""
    return _parallel(a, b, cfg) and bool(np.median(b.height[a.inliers]) >= cfg.table_floor_gap)


def _choose_table(qualified: list[_Candidate], cfg: PerceptionConfig) -> _Candidate:
    """The plausible table among qualified planes: no parallel qualified plane nearer the sensor with objects
    on it (a box top at one height has none), then the most points above it (ties: the larger plane)."""
    front = [c for c in qualified
             if not any(_nearer(o, c, cfg) and o.above >= cfg.min_object_points for o in qualified if o is not c)]
    def objects_above(c: _Candidate) -> int:  # a few stray points above a box top or a wall are no objects
        return c.above if c.above >= cfg.min_object_points else 0

    pool = front or qualified
    best = max(objects_above(c) for c in pool)
    return next(c for c in pool if objects_above(c) == best)  # ties: the larger plane (candidates come largest first)


def _cut_off(band_xyz: np.ndarray, band_height: np.ndarray, uv_band: np.ndarray, in_prism: np.ndarray,
             hull: np.ndarray, cfg: PerceptionConfig) -> int:
    """Points above the table but outside its hull (within ``warn_discard_margin``, m) of objects standing on
    the table across the hull's edge: clusters (open3d DBSCAN, 1.5 cm) that reach inside the hull, or that
    touch it (within 2 cm) less than 5 cm above the table. A robot or a person beside the table does neither.
    Returns 0 without clustering when fewer points are near the hull outside it than inside (the warning
    compares the two), so the common frame pays no DBSCAN."""
    outside = ~in_prism
    near = np.zeros(len(uv_band), dtype=bool)
    near[outside] = points_in_convex_polygon(uv_band[outside], hull, cfg.warn_discard_margin)
    if near.sum() < cfg.min_object_points:
        return 0
    if near.sum() <= in_prism.sum():  # the warning needs more cut-off points than kept ones: it cannot fire
        return 0
    edge = in_prism & ~points_in_convex_polygon(uv_band, hull, -cfg.warn_discard_margin)  # inside, near the edge
    touching = near & (band_height < 0.05)
    touching[touching] = points_in_convex_polygon(uv_band[touching], hull, 0.02)
    pool = near | edge
    import open3d as o3d  # only here: most frames never cluster

    pts = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.ascontiguousarray(band_xyz[pool])))
    ids = np.asarray(pts.cluster_dbscan(eps=0.015, min_points=1))
    anchored = np.unique(ids[(edge | touching)[pool]])
    return int(np.isin(ids[near[pool]], anchored).sum())


#: The codes of :attr:`Tabletop.warnings`.
WARNINGS = ("small_table", "discarded_above", "farthest_plane")


def _warnings(
    chosen: _Candidate, candidates: list[_Candidate], cfg: PerceptionConfig, valid: int, table_points: int,
    band_xyz: np.ndarray, band_height: np.ndarray, uv_band: np.ndarray, in_prism: np.ndarray, hull: np.ndarray,
) -> list[dict[str, str]]:
    """The doubts about the chosen table (:data:`WARNINGS`), one line each."""
    fix = "crop the cloud to the table (input.crop=[...], input.max_depth=M)"
    out = []
    share = table_points / max(valid, 1)
    if share < cfg.warn_table_fraction:
        out.append({"code": "small_table", "message": (
            f"the table covers {100 * share:.1f}% of the {valid} valid points (< perception.warn_table_fraction="
            f"{cfg.warn_table_fraction:g}): is it the table? {fix}")})
    kept = int(in_prism.sum())
    discarded = _cut_off(band_xyz, band_height, uv_band, in_prism, hull, cfg)
    if discarded > kept and discarded >= cfg.min_object_points:
        out.append({"code": "discarded_above", "message": (
            f"{discarded} points of objects standing across the table's edge lie outside its hull, more than the "
            f"{kept} kept above it: the table may have been found only in part; {fix}")})
    nearer = [c for c in candidates if c is not chosen and _nearer(c, chosen, cfg) and c.above >= cfg.min_object_points]
    if nearer:
        out.append({"code": "farthest_plane", "message": (
            f"the table is the farthest of {len(nearer) + 1} large parallel planes with objects on them (the nearer "
            f"one has {nearer[0].count} inliers, too few for perception.min_plane_fraction={cfg.min_plane_fraction:g}): "
            f"it may be the floor; {fix}")})
    return out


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
    tilt = _tilt(plane, frame, up)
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
    cfg = cfg or PerceptionConfig()
    clock = StageClock()
    timings, lap = clock.wall, clock.mark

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
    # The finite points (`index` maps them back to input rows), stored column by column: p is the (N, 3) view
    # of a (3, N) array, so every per-column pass of the steps below (plane distances, voxel keys, minima) reads
    # contiguous memory instead of every third double (the same values; plane distances ~1.6x, minima ~3.5x faster).
    p = np.ascontiguousarray(np.compress(finite, pts, axis=0).T).T  # rows, then one transposed copy: the fastest
    valid = len(p)
    _check_spread(p, cfg)
    if valid < max(cfg.ransac_points, 3):
        raise _no_plane(0, valid, cfg, ": too few valid points")
    lap("validate")

    # The voxel centroids (numpy: no open3d, no OpenMP threads) of the finite points. Sampling every k-th
    # point first saved ~15 ms a frame but moved segments (docs/results.md "Perception"): not done.
    sample = p
    if cfg.plane_downsample > 0:
        sample = voxel_centroids(sample, cfg.plane_downsample)
    if len(sample) < max(cfg.ransac_points, 3):
        sample = p  # tiny cloud: RANSAC on every point
    lap("downsample")

    candidates = _candidate_planes(sample, p, cfg, seed, frame, up, viewpoint)
    lap("ransac")
    if not candidates:
        raise _no_plane(0, valid, cfg, ": no sample of points spans a plane")
    first = candidates[0]
    if abs(first.coefficients[3]) > cfg.millimetre_offset:
        raise CloudUnitsError(
            f"the table plane is {abs(first.coefficients[3]):.1f} units from the frame origin; a sensor in metres "
            f"is within {cfg.millimetre_offset} m of it: looks like millimetres",
            _SCALE_FIX,
        )
    need = max(cfg.min_plane_points, cfg.min_plane_fraction * valid, 3)
    large = [c for c in candidates if c.count >= need]
    if not large:
        raise _no_plane(first.count, valid, cfg)
    qualified = [c for c in large if _tilt(c.plane, frame, up) <= cfg.max_table_tilt_deg]
    if not qualified:
        _check_tilt(large[0].plane, frame, up, large[0].count, valid, cfg)
    for c in candidates:
        _fit_extent(c, p, cfg)
    # The largest plane always competes; a later one must be one surface, not a plane through box tops.
    qualified = [c for c in qualified if c.hull is not None and c.found >= need
                 and (c is first or c.coverage >= cfg.table_min_coverage)]
    if not qualified:
        best = max((c for c in large if c.hull is not None), key=lambda c: c.found, default=large[0])
        raise _no_plane(best.found, valid, cfg, " in one connected patch" if best.hull is not None
                        else ": the table points are collinear")
    # The points above decide among the qualified planes and the floor warning (a plane parallel to the chosen
    # one); a wall's or a small plane's would only be reported (its band: half the frame, ~4 ms), so not counted.
    for c in candidates:
        if c.hull is not None and any(c is q or _parallel(c, q, cfg) for q in qualified):
            _count_above(c, p, cfg, candidates)
    chosen = _choose_table(qualified, cfg)
    plane, height, inliers, on_table, hull, origin, basis = (
        chosen.plane, chosen.height, chosen.inliers, chosen.on_table, chosen.hull, chosen.origin, chosen.basis)
    inlier_rows = np.flatnonzero(inliers)
    lap("hull")

    band_rows, uv_band, in_prism = chosen.band_rows, chosen.uv_band, chosen.in_prism
    warnings = _warnings(chosen, candidates, cfg, valid, int(on_table.sum()), p[band_rows], height[band_rows],
                         uv_band, in_prism, hull)

    table_mask = np.zeros(len(pts), dtype=bool)
    table_mask[index[inlier_rows[on_table]]] = True
    object_mask = np.zeros(len(pts), dtype=bool)
    object_mask[index[band_rows[in_prism]]] = True
    table_mask &= ~object_mask  # only when prism_excludes_table is False: objects win, as PCL's prism
    lap("prism")
    for w in warnings:
        log.warning("perception: %s", w["message"])
    clock.record("total", clock.start)
    log.debug(
        "tabletop: plane %s, %d table and %d object points of %d valid (%.1f ms)",
        np.round(plane.coefficients, 4).tolist(),
        int(table_mask.sum()),
        int(object_mask.sum()),
        valid,
        1e3 * timings["total"],
    )
    summary = [c.to_dict(c is chosen) for c in candidates]
    return Tabletop(plane, table_mask, object_mask, hull, origin, basis, finite, timings, warnings, summary,
                    clock.cpu)
