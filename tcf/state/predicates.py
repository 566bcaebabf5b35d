"""The relational predicates of the thesis (Sec. 3.4, 4.4) and the push cost (Sec. 3.4.3).

* ``on``: the projected-point / convex-hull criterion of Eq. 4.4.1, on the table plane,
  pure numpy (no collision checker).
* ``block_grasp`` (Alg. 3): the open gripper at A's grasp pose collides with, or comes
  within ``grasp_clearance`` of, B. A grasp that only lower neighbours block is first raised
  over them when enough of A is left to hold (:func:`raise_blocked_grasps`).
* ``block_push`` (Alg. 4) and the push length: A is translated by ``push_step`` along the
  direction until it is graspable -- ignoring the objects already known to block this push
  (the skip set) -- and every object the moved A collides with blocks the push (A's hull
  eroded by ``push_contact_tolerance`` on its sides, see :func:`eroded_sides`); then the
  closed gripper at the pushing pose blocks it too, and (beyond Alg. 4, ``push_approach_step``)
  an object the closed gripper hits on its way from the pushing pose to A. The push cost comes
  from the closed gripper's clearance at the pushing pose.

All geometry is in ``world`` (m). Objects are convex hulls (``ObjectModel.hull_vertices``),
built once per object with ``checker.convex``; a pushed object is moved by a translation
pose. A separating-axis broad phase (:mod:`tcf.state.broadphase`) decides which pairs need
a narrow-phase query at all; every query is counted.

Consistency choices (the planner's preconditions handle stacks, Sec. 3.4.3): an object's
supports (the objects it is ``on``) never block its own grasp -- they cannot be removed
before it, and its fingertips are kept ``tip_clearance`` above their top instead; otherwise
every predicate is computed for every object.
"""

from __future__ import annotations

import bisect
import math
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from tcf.objects import DIRECTIONS, ObjectModel
from tcf.perception.geometry import plane_basis
from tcf.plane import Plane
from tcf.pose import Pose
from tcf.state.broadphase import CHUNK, project_sets, separation, sweep_interval, unique_axes_index
from tcf.state.config import StateConfig
from tcf.state.gripper_model import GripperModel
from tcf.stats import median, percentile
from tcf.state.poses import PushGeometry, dot3, approach_axes, fast_pose, grasp_pose, grasp_poses, push_geometries

Fact = tuple[str, ...]
_EYE = np.eye(3)
_TIE = 1e-9  # slack (m) on broad-phase intervals: never cull a pair the narrow phase could accept
# Distances within this of a threshold (grasp clearance, safe distance n) count as on it, i.e.
# not below it: scenes built on a grid put faces exactly 2 or 5 cm apart, and coal and fcl
# disagree in the last bits there (0.04999999999999998 vs 0.05).
DIST_TOL = 1e-7
# Gaps below this count as contact for every backend's collide (coal: ~gjk_tolerance, 1e-8 m; fcl: below
# 1e-7 m): a broad-phase bound must exceed it before a collide query can be skipped as surely False.
_CONTACT_SLACK = 1e-6


# --- on (Eq. 4.4.1) ---------------------------------------------------------------------------


@dataclass
class OnResult:
    """The ``on`` facts and what they were decided from.

    Attributes:
        facts: ``("on", top, bottom)`` tuples.
        counts: (N, N) ``counts[i, j]`` = points of P_i deeper than ``on_margin`` inside C_Pj.
        areas: (N, N) the counts as projected areas, ``counts[i, j] / density[i]`` (m^2).
        density: (N,) points per m^2 of each object's projected points.
        supports: per object, the indices of the objects it is on.
    """

    facts: set[Fact]
    counts: np.ndarray
    areas: np.ndarray
    density: np.ndarray
    supports: list[list[int]]


def table_basis(table: Plane) -> np.ndarray:
    """(3, 2) orthonormal in-plane axes (u, v) with u x v = n: ``points @ basis`` gives plane coordinates."""
    return plane_basis(table.normal).T


def convex_hull_2d(points: np.ndarray) -> tuple[np.ndarray, float, np.ndarray] | None:
    """The 2D convex hull of (K, 2) ``points`` (plane coordinates, m): :func:`convex_hulls_2d` of one set."""
    return convex_hulls_2d([points])[0]


def convex_hulls_2d(point_sets: list[np.ndarray]) -> list[tuple[np.ndarray, float, np.ndarray] | None]:
    """The 2D convex hull of each (K_i, 2) point set (plane coordinates, m): its edges' equations
    (H, 3) (``a u + b v + c <= 0`` inside, (a, b) the unit outward normal), its area (m^2) and its
    vertices (H, 2), counter-clockwise; None for a set that spans no area.

    OpenCV's hull of each set in float32 (~6 us; scipy's Qhull costs ~50 us a call, most of it
    fixed), its edges and the check that every point lies inside them to 1e-12 m made in float64
    for all sets at once; a set that fails the check (a vertex float32 rounded away, a degenerate
    set) gets scipy's Qhull. The same polygons as Qhull's to rounding (areas ~1e-13 relative).
    """
    import cv2  # a core dependency; imported here so that importing tcf.state stays light

    out: list[tuple[np.ndarray, float, np.ndarray] | None] = [None] * len(point_sets)
    rows = [i for i, pts in enumerate(point_sets) if len(pts) >= 3]
    good = np.zeros(len(rows), dtype=bool)
    if rows:
        ks = np.array([len(point_sets[i]) for i in rows], dtype=np.int64)
        kst = np.zeros_like(ks)
        np.cumsum(ks[:-1], out=kst[1:])
        flat = np.concatenate([point_sets[i] for i in rows])
        finite = np.isfinite(flat).all()
        # float32 about each set's mean: a footprint's own scale, not the world's, sets the rounding
        local = (flat - np.repeat(np.add.reduceat(flat, kst, axis=0) / ks[:, None], ks, axis=0)).astype(np.float32)
        orders = [cv2.convexHull(local[k0:k0 + k], clockwise=False, returnPoints=False).ravel()
                  for k0, k in zip(kst.tolist(), ks.tolist())] if finite else [np.zeros(0, np.int64)] * len(rows)
        hs = np.array([len(o) for o in orders], dtype=np.int64)
        hst = np.zeros_like(hs)
        np.cumsum(hs[:-1], out=hst[1:])
        if finite and hs.min() >= 3:
            corners = flat[np.concatenate(orders) + np.repeat(kst, hs)]  # (H, 2), each hull counter-clockwise
            nxt = np.arange(len(corners)) + 1
            nxt[hst + hs - 1] = hst  # each hull's last vertex is followed by its first
            following = corners[nxt]
            edges = following - corners
            lengths = np.hypot(edges[:, 0], edges[:, 1])
            twice_area = np.add.reduceat(corners[:, 0] * following[:, 1] - following[:, 0] * corners[:, 1], hst)
            with np.errstate(divide="ignore", invalid="ignore"):
                eq = np.empty((len(corners), 3))
                eq[:, 0] = edges[:, 1] / lengths
                eq[:, 1] = -edges[:, 0] / lengths
                eq[:, 2] = -(eq[:, 0] * corners[:, 0] + eq[:, 1] * corners[:, 1])
                # every point of each set against every edge of its hull, as (sets, K, H) padded
                # with repeats of a set's own points and edges, a few sets at a time (small arrays)
                worst = np.empty(len(rows))
                step = max(1, (1 << 15) // max(int(ks.max() * hs.max()), 1))
                for g in range(0, len(rows), step):
                    gk, gh, gks, ghs = kst[g:g + step], hst[g:g + step], ks[g:g + step], hs[g:g + step]
                    p = flat[gk[:, None] + np.minimum(np.arange(gks.max()), gks[:, None] - 1)]
                    e = eq[gh[:, None] + np.minimum(np.arange(ghs.max()), ghs[:, None] - 1)]
                    worst[g:g + step] = (p @ e[:, :, :2].transpose(0, 2, 1) + e[:, None, :, 2]).max(axis=(1, 2))
            good = (worst <= 1e-12) & (np.minimum.reduceat(lengths, hst) > 1e-12) & (twice_area > 1e-18)
            for j, i in enumerate(rows):
                if good[j]:
                    sl = slice(hst[j], hst[j] + hs[j])
                    out[i] = (eq[sl], 0.5 * float(twice_area[j]), corners[sl])
    done = {i for j, i in enumerate(rows) if good[j]}
    for i, pts in enumerate(point_sets):
        if i not in done:
            try:
                hull = ConvexHull(pts)
            except (QhullError, ValueError):  # collinear, duplicate or too few points: no area
                continue
            out[i] = (hull.equations, float(hull.volume), pts[hull.vertices])  # 2D: volume is the area
    return out


def on_relations(objects: list[ObjectModel], table: Plane, cfg: StateConfig) -> OnResult:
    """Eq. 4.4.1: ``(on i j)`` iff |C_Pi ∩ P_j| < th and |C_Pj ∩ P_i| > th.

    P_i are the object's projected points (``ObjectModel.projected``) in plane coordinates,
    C_Pi the 2D convex hull of P_i. A point is inside a hull when it lies at least
    ``cfg.on_margin`` inside it; counts are compared with the threshold as areas (see
    :class:`StateConfig`), and at least ``cfg.on_min_fraction`` of P_i must be inside C_Pj.
    Beyond Eq. 4.4.1, i can only rest on j when its points do not reach far below j's top: the
    2nd-percentile height of i's points must be at least j's top (median of its top points)
    minus ``cfg.on_height_margin`` (a tall neighbour whose hull bleeds over i is not under it).
    Pairs whose 2D bounding boxes or hulls do not overlap cost no point test.
    """
    n_obj = len(objects)
    basis = table_basis(table)
    # Plane coordinates as separate contiguous columns: numpy reduces (N, 2) arrays along axis 0
    # with a strided loop, ~10x slower than per column, and Kinect segments have 1e3-1e4 points.
    # All objects' points in one product (the same rows as one product per object), each object's
    # u and v then contiguous slices.
    projected = [np.asarray(o.projected, float).reshape(-1, 3) for o in objects]
    sizes = np.array([len(p) for p in projected], dtype=np.int64)
    starts = np.zeros(n_obj, dtype=np.int64)
    np.cumsum(sizes[:-1], out=starts[1:])
    uv = np.ascontiguousarray((np.concatenate(projected) @ basis).T) if n_obj else np.zeros((2, 0))
    cols = [(uv[0, s0:s0 + k], uv[1, s0:s0 + k]) for s0, k in zip(starts.tolist(), sizes.tolist())]
    eqs: list[np.ndarray | None] = []
    corners: list[np.ndarray] = []  # each 2D hull's vertices
    density = np.empty(n_obj)
    lo = np.full((n_obj, 2), np.inf)
    hi = np.full((n_obj, 2), -np.inf)
    # C_Pi from the hull vertices: the projection of hull(points + projections) is the hull of
    # the projections, and it has far fewer points to hull.
    projected_hulls = [np.asarray(obj.hull_vertices, float) @ basis for obj in objects]
    hulls = convex_hulls_2d([hv if len(c[0]) >= 3 else hv[:0] for hv, c in zip(projected_hulls, cols)])
    for i, ((u, v), hv, hull) in enumerate(zip(cols, projected_hulls, hulls)):
        eq, area = None, 0.0
        if hull is not None:  # else collinear or duplicate points: no area, contains nothing
            eq, area, hv = hull
        eqs.append(eq)
        corners.append(hv)
        if cfg.cloud_density is not None:
            density[i] = cfg.cloud_density
        else:
            density[i] = len(u) / area if area > 1e-12 else cfg.on_reference_density
    seen = sizes > 0  # each object's 2D box, for the objects with points (one reduction for all)
    if seen.any():
        lo[seen] = np.minimum.reduceat(uv, starts[seen], axis=1).T
        hi[seen] = np.maximum.reduceat(uv, starts[seen], axis=1).T
    m = cfg.on_margin
    # Broad phase: P_i can only reach margin-deep into C_Pj where their 2D boxes overlap.
    near = ((lo[:, None] < hi[None] - m) & (hi[:, None] > lo[None] + m)).all(axis=2)
    np.fill_diagonal(near, False)
    counts = np.zeros((n_obj, n_obj), dtype=np.int64)
    for i, j in zip(*np.nonzero(near)):
        eq = eqs[j]
        if eq is None:
            continue
        side = corners[i] @ eq[:, :2].T + eq[:, 2]  # (corners of C_Pi, edges of C_Pj)
        # C_Pi wholly outside one edge of C_Pj (shrunk by the margin): no point of P_i counts;
        # wholly inside all of them (a stacked object): every point does (P_i lies in C_Pi).
        if (side.min(axis=0) > -m).any():
            continue
        if (side <= -m).all():
            counts[i, j] = len(cols[i][0])
            continue
        u, v = cols[i]
        box = (u > lo[j, 0] + m) & (u < hi[j, 0] - m) & (v > lo[j, 1] + m) & (v < hi[j, 1] - m)
        qu, qv = u[box], v[box]
        # one half-plane per hull edge, all edges at once ((points, edges)): a u + b v + c <= -margin inside
        inside = (qu[:, None] * eq[:, 0] + qv[:, None] * eq[:, 1] + eq[:, 2] <= -m).all(axis=1)
        counts[i, j] = int(np.count_nonzero(inside))
    areas = counts / density[:, None]
    th = cfg.on_threshold_area
    sizes = np.array([max(len(c[0]), 1) for c in cols], dtype=float)
    share = counts / sizes[:, None]  # share[i, j]: fraction of P_i inside C_Pj
    # on[i, j]: P_j barely in C_Pi, P_i well inside C_Pj (and a fair share of it)
    on = (areas.T < th) & (areas > th) & (share >= cfg.on_min_fraction)
    np.fill_diagonal(on, False)
    if cfg.on_height_margin > 0 and np.any(on):
        # only for the objects of a pair still on (percentiles over thousands of points each)
        low = np.full(n_obj, np.inf)
        tops = np.full(n_obj, -np.inf)
        for i in np.flatnonzero(on.any(axis=1)).tolist():
            h = table.signed_distance(np.asarray(objects[i].points, float).reshape(-1, 3))
            if len(h):
                low[i] = percentile(h, 2.0)
        for j in np.flatnonzero(on.any(axis=0)).tolist():
            if len(objects[j].top_points):
                tops[j] = median(table.signed_distance(np.asarray(objects[j].top_points, float).reshape(-1, 3)))
        on &= low[:, None] >= tops[None, :] - cfg.on_height_margin
    facts = {("on", objects[i].name, objects[j].name) for i, j in zip(*np.nonzero(on))}
    supports = [[int(j) for j in np.nonzero(on[i])[0]] for i in range(n_obj)]
    return OnResult(facts, counts, areas, density, supports)


def push_cost(d_min: float, cfg: StateConfig) -> int:
    """Sec. 3.4.3: ``ceil(exp(k (n - d_min)))``, 1 when ``d_min >= n``.

    ``d_min`` is clamped at 0: backends disagree on penetration depths, so a colliding
    pushing pose costs the maximum ``ceil(exp(k n))`` (149 with the thesis values). Within
    ``DIST_TOL`` of n counts as n (cost 1).
    """
    if d_min >= cfg.cost_n - DIST_TOL:
        return 1
    return int(math.ceil(math.exp(cfg.cost_k * (cfg.cost_n - max(d_min, 0.0)))))


# --- the workspace: shapes, poses and broad-phase bounds ---------------------------------------


@dataclass
class Workspace:
    """Everything the collision predicates share, built once per state.

    Attributes:
        objects, table, cfg, checker: the inputs.
        names: object labels in order.
        obj_shapes: backend convex of each hull, vertices relative to ``origins[i]``.
        obj_poses: identity-rotation poses placing them (translation ``origins[i]``).
        slide_shapes: the hulls with their sides eroded by ``cfg.push_contact_tolerance`` (same
            frames), tested along a push path; ``obj_shapes`` when the tolerance is 0.
        open_shapes / closed_shapes: backend convex of each gripper piece (tool frame).
        supports: per object, indices of the objects it is on.
        grasps: each object's grasp pose (tool in world).
        pushes: ``(i, direction) -> PushGeometry``.
        queries: narrow-phase query counts per family.
    """

    objects: list[ObjectModel]
    table: Plane
    cfg: StateConfig
    checker: Any
    gripper: GripperModel
    supports: list[list[int]]
    names: list[str] = field(default_factory=list)
    origins: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    obj_shapes: list[Any] = field(default_factory=list)
    obj_poses: list[Pose] = field(default_factory=list)
    slide_shapes: list[Any] = field(default_factory=list)
    open_shapes: list[Any] = field(default_factory=list)
    closed_shapes: list[Any] = field(default_factory=list)
    grasps: list[Pose] = field(default_factory=list)
    approaches: list[np.ndarray] = field(default_factory=list)  # each object's grasp approach axis (unit, world)
    clearances: list[float] = field(default_factory=list)  # per open gripper piece: its grasp clearance (m)
    pushes: dict[tuple[int, str], PushGeometry] = field(default_factory=dict)
    queries: dict[str, int] = field(default_factory=lambda: {"block_grasp": 0, "block_push": 0})
    # broad-phase candidates (filled by build_bounds); everything absent needs no query
    grasp_cands: dict = field(default_factory=dict)  # A -> [(B, piece, bound)]: open gripper at A's grasp
    move_cands: dict = field(default_factory=dict)  # (A, d) -> [(B, t_lo, t_hi)]: moved object A vs B
    grip_cands: dict = field(default_factory=dict)  # (A, d) -> [(B, piece, t_lo, t_hi)]: moved open gripper
    pp_cands: dict = field(default_factory=dict)  # (A, d) -> [(B, piece, bound)]: closed gripper, pushing pose
    # the shared broad-phase axes (K, 3) and each object's projections on them (N, K), m; None before
    # prepare_bounds (and in the plain setup, which projects everything in build_bounds)
    axes: np.ndarray | None = None
    axis_of: np.ndarray | None = None  # (N, 2): the index of each object's dir1 and dir3 in axes
    olo: np.ndarray | None = None
    ohi: np.ndarray | None = None
    _resting: dict = field(default_factory=dict, repr=False)  # object -> resting height (m)

    def support_height(self, i: int) -> float:
        """Height (m) above the table of the surface object i stands on (its highest support's resting height)."""
        return max((self.resting_height(j) for j in self.supports[i]), default=0.0)

    def resting_height(self, j: int) -> float:
        """:meth:`ObjectModel.resting_height` of object j (m), computed once per workspace."""
        if j not in self._resting:
            self._resting[j] = self.objects[j].resting_height(self.table)
        return self._resting[j]


_GRIPPER_MODELS: dict[tuple, GripperModel] = {}


def gripper_model(params: Any) -> GripperModel:
    """The :class:`GripperModel` of ``params`` (:class:`tcf.gripper.GripperParams`), built once per
    distinct set of values (~60 us a build; a gripper's values do not change between states)."""
    key = tuple(vars(params).items())
    model = _GRIPPER_MODELS.get(key)
    if model is None:
        if len(_GRIPPER_MODELS) >= 16:  # a sweep over gripper values: keep the last few
            _GRIPPER_MODELS.pop(next(iter(_GRIPPER_MODELS)))
        model = _GRIPPER_MODELS[key] = GripperModel(replace(params))  # a copy: the caller may change its own
    return model


_GRIPPER_SHAPES: "weakref.WeakKeyDictionary[Any, dict]" = weakref.WeakKeyDictionary()


def gripper_shapes(checker: Any, gripper: GripperModel) -> tuple[list[Any], list[Any]]:
    """Backend shapes of the open and closed gripper pieces, built once per checker and gripper."""
    key = tuple(vars(gripper.params).items())
    try:
        cache = _GRIPPER_SHAPES.setdefault(checker, {})
    except TypeError:  # a checker that cannot be weakly referenced: no cache
        cache = {}
    if key not in cache:
        cache[key] = (
            [checker.convex(pc.vertices) for pc in gripper.open],
            [checker.convex(pc.vertices) for pc in gripper.closed],
        )
    return cache[key]


_SHAPE_CACHE_SIZE = 128  # objects whose shapes are kept per checker (two shapes of ~20 KB each: ~5 MB)
_OBJECT_SHAPES: "weakref.WeakKeyDictionary[Any, OrderedDict]" = weakref.WeakKeyDictionary()


def clear_shape_cache(checker: Any | None = None) -> None:
    """Forget the object shapes kept for ``checker`` (every checker's when None): the next
    state generation builds each object's hull anew (what a benchmark of the cold path needs)."""
    if checker is None:
        _OBJECT_SHAPES.clear()
    else:
        _OBJECT_SHAPES.pop(checker, None)


def object_shapes(
    checker: Any, objects: list[ObjectModel], tol: float, fast: bool = True
) -> tuple[list[np.ndarray], np.ndarray, list[Any], list[Any]]:
    """Each object's hull vertices (world, m), shape origin (its mean vertex, world, m), backend
    shape (vertices relative to the origin) and eroded shape (:func:`eroded_sides` by ``tol``).

    ``fast``: no Qhull for an object whose model carries its hull's triangles
    (``ObjectModel.hull_triangles``, perception's own Qhull) and a checker with
    ``convex_mesh``, else one Qhull per object; the eroded copy reuses the triangles through the
    checker's ``convex_like`` when it has one; the checker's batched forms (``convex_meshes``,
    ``convex_like_many``) check every object's mesh in one go, and the origins and erosions are
    computed for all objects at once (the same values); and the shapes of a hull seen before -- the same
    vertices, directions and ``tol``, bit for bit -- are taken from a per-checker cache of the
    last ``_SHAPE_CACHE_SIZE``. Otherwise every shape is built by ``checker.convex`` (the plain setup).
    """
    verts = [np.asarray(o.hull_vertices, float) for o in objects]
    if not fast:
        origins = np.array([v.mean(axis=0) for v in verts]).reshape(-1, 3)
        shapes = [checker.convex(v - c) for v, c in zip(verts, origins)]
        slides = ([checker.convex(eroded_sides(v, o, tol) - c) for v, o, c in zip(verts, objects, origins)]
                  if tol > 0 else shapes)
        return verts, origins, shapes, slides
    if not objects:
        return verts, np.zeros((0, 3)), [], []
    # Every hull at once, as (N, K_max, 3) rows padded with each hull's last vertex (a repeated
    # vertex changes no min, max or hull): the stacked products and reductions below give each
    # hull's values to the bit (the same kernels as one hull at a time), in a few numpy calls.
    sizes = np.array([len(v) for v in verts], dtype=np.int64)
    padded = np.concatenate(verts)[_padded_rows(sizes)]
    inside = np.arange(padded.shape[1]) < sizes[:, None]
    origins = np.where(inside[:, :, None], padded, 0.0).sum(axis=1) / sizes[:, None]  # each hull's mean vertex
    axes = np.stack([np.asarray(o.directions, float)[[0, 2]] for o in objects])  # (N, 2, 3): dir1, dir3
    try:
        cache = _OBJECT_SHAPES.setdefault(checker, OrderedDict())
    except TypeError:  # a checker that cannot be weakly referenced: no cache
        cache = OrderedDict()
    keys = [(v.shape, v.tobytes(), a.tobytes(), float(tol)) for v, a in zip(verts, axes)]
    hits = [cache.get(key) for key in keys]
    for key, hit in zip(keys, hits):
        if hit is not None:
            cache.move_to_end(key)
    missed = [i for i, hit in enumerate(hits) if hit is None]
    if missed:
        rel = padded - origins[:, None]
        eroded = eroded_sides_stacked(padded, axes, tol) - origins[:, None] if tol > 0 else None
        built = _build_shapes(checker, [objects[i] for i in missed], [rel[i, :sizes[i]] for i in missed],
                              None if eroded is None else [eroded[i, :sizes[i]] for i in missed])
        for i, pair in zip(missed, built):
            hits[i] = cache[keys[i]] = pair
            if len(cache) > _SHAPE_CACHE_SIZE:
                cache.popitem(last=False)
    return verts, origins, [h[0] for h in hits], [h[1] for h in hits]


def _padded_rows(sizes: np.ndarray) -> np.ndarray:
    """(N, max size) row indices into the concatenation of N blocks of ``sizes`` rows: block i's
    rows, its last one repeated past its end."""
    starts = np.zeros(len(sizes), dtype=np.int64)
    np.cumsum(sizes[:-1], out=starts[1:])
    return starts[:, None] + np.minimum(np.arange(int(sizes.max())), sizes[:, None] - 1)


def _build_shapes(checker: Any, objects: list[ObjectModel], rel: list[np.ndarray],
                  eroded: list[np.ndarray] | None) -> list[tuple[Any, Any]]:
    """(shape, eroded shape) of each object from its hull vertices and eroded vertices (relative to
    its origin, m): perception's triangles when the model has them and the checker can use them
    (``convex_meshes`` / ``convex_mesh``, checked), the eroded copy on the shape's triangles
    (``convex_like_many`` / ``convex_like``); otherwise a hull per shape (``convex``)."""
    tris = [getattr(o, "hull_triangles", None) for o in objects]  # duck-typed models may not have the field
    many, one = getattr(checker, "convex_meshes", None), getattr(checker, "convex_mesh", None)
    if many is not None:
        shapes = many(rel, tris)
    else:
        shapes = [checker.convex(v) if t is None or one is None else one(v, t) for v, t in zip(rel, tris)]
    if eroded is None:
        return [(shape, shape) for shape in shapes]
    like_many, like = getattr(checker, "convex_like_many", None), getattr(checker, "convex_like", None)
    if like_many is not None:
        slides = like_many(shapes, eroded)
    else:
        slides = [like(sh, e) if like is not None else checker.convex(e) for sh, e in zip(shapes, eroded)]
    return list(zip(shapes, slides))


def build_workspace(
    objects: list[ObjectModel], table: Plane, checker: Any, cfg: StateConfig, supports: list[list[int]]
) -> Workspace:
    """Backend shapes (one convex per object hull and per gripper piece), poses and broad-phase bounds."""
    gripper = gripper_model(cfg.gripper)
    ws = Workspace(list(objects), table, cfg, checker, gripper, supports)
    ws.names = [o.name for o in objects]
    # Shapes in a frame at the hull's mean vertex: small coordinates keep GJK accurate.
    verts, ws.origins, ws.obj_shapes, ws.slide_shapes = object_shapes(
        checker, objects, cfg.push_contact_tolerance, cfg.fast_setup)
    ws.obj_poses = [Pose(_EYE, c) for c in ws.origins]
    ws.open_shapes, ws.closed_shapes = gripper_shapes(checker, gripper)
    ws.clearances = piece_clearances(gripper, cfg)
    supports = [ws.support_height(i) for i in range(len(objects))]
    approaches = approach_axes(objects, table.normal, cfg)  # a PCA of each top: once per object
    ws.approaches = list(approaches)
    ws.grasps = grasp_poses(objects, table, cfg, supports, approaches)
    for i, geoms in enumerate(push_geometries(objects, table, cfg, gripper, supports)):
        for d, geom in geoms.items():
            ws.pushes[(i, d)] = geom
    if cfg.fast_setup:
        prepare_bounds(ws, verts)  # open_gripper_blockers (raising grasps) uses them
    raise_blocked_grasps(ws)
    build_bounds(ws, verts)
    return ws


def piece_clearances(gripper: GripperModel, cfg: StateConfig) -> list[float]:
    """Per open gripper piece, the distance (m) under which an object blocks the grasp: the palm's
    ``palm_clearance``, the fingers' ``grasp_clearance`` (less the distance tolerance)."""
    return [(cfg.palm_clearance if pc.name == "palm" else cfg.grasp_clearance) - DIST_TOL for pc in gripper.open]


def open_gripper_blockers(ws: Workspace, a: int, pose: Pose, bounded: bool = False) -> list[int]:
    """Every object (A's supports aside) closer than its piece's clearance to the open gripper at ``pose``.

    ``bounded`` and the broad phase prepared (:func:`prepare_bounds`): a piece whose
    separating-axis bound to B exceeds its clearance costs no query; the answer is the same.
    """
    distance = ws.checker.distance
    skip = set(ws.supports[a]) | {a}
    found = []
    if not bounded or ws.axes is None:  # every piece against every object
        for b in range(len(ws.objects)):
            if b in skip:
                continue
            for p, c in zip(ws.open_shapes, ws.clearances):
                ws.queries["block_grasp"] += 1  # the queries made (one piece too close is enough)
                if distance(p, pose, ws.obj_shapes[b], ws.obj_poses[b]) < c:
                    found.append(b)
                    break
        return found
    corners = np.stack([pc.vertices for pc in ws.gripper.open]) @ pose.rotation.T + pose.translation  # (P, 8, 3)
    proj = corners @ ws.axes.T  # (P, 8, K)
    sep = separation(proj.min(axis=1)[None], proj.max(axis=1)[None], ws.olo[:, None], ws.ohi[:, None])  # (N, P)
    near = sep <= np.asarray(ws.clearances) + _TIE
    queries = 0
    for b in np.flatnonzero(near.any(axis=1)).tolist():
        if b in skip:
            continue
        for p in np.flatnonzero(near[b]).tolist():
            queries += 1
            if distance(ws.open_shapes[p], pose, ws.obj_shapes[b], ws.obj_poses[b]) < ws.clearances[p]:
                found.append(b)
                break
    ws.queries["block_grasp"] += queries
    return found


def raise_blocked_grasps(ws: Workspace) -> list[int]:
    """Raise the grasps that only lower neighbours block (beyond Alg. 3); returns the raised objects.

    A box stacked on another, beside a third as tall as its support, has the open fingers of
    its grasp (tips ``tip_clearance`` above the support) next to that third box's top: blocked,
    though fingers a little higher pass over it. When the fingertips can clear the tops of
    every blocker by ``grasp_clearance`` and still hold ``raised_grasp_min_hold`` of the
    object (its :meth:`~tcf.objects.ObjectModel.top_level` minus the tips' height, as the
    loop's grip-depth check measures it), and nothing blocks the raised grasp, the
    object's grasp is the raised one (for Alg. 3, Alg. 4's graspability and the grasp action).
    """
    cfg = ws.cfg
    if not cfg.raised_grasp_min_hold > 0 or not cfg.tip_clearance > 0:
        return []
    raised = []
    first = _grasp_blockers_now(ws) if ws.axes is not None else None
    if first is not None and ws.approaches:  # the raised poses of every blocked object in one batch
        blocked = [a for a in range(len(ws.objects)) if first[a]]
        supports = [max(ws.support_height(a), max(float(ws.objects[b].top_height) for b in first[a])
                        + cfg.grasp_clearance - cfg.tip_clearance) for a in blocked]
        poses = grasp_poses([ws.objects[a] for a in blocked], ws.table, cfg, supports,
                            np.array([ws.approaches[a] for a in blocked]).reshape(-1, 3))
        if poses:
            tips = (np.array([p.translation for p in poses])
                    + cfg.gripper.closing_point_to_tip * np.array([p.rotation[:, 2] for p in poses]))
            tip_heights = (dot3(tips, ws.table.normal) + ws.table.offset).tolist()
        for a, pose, tip_h in zip(blocked, poses, tip_heights if poses else []):
            hold = ws.objects[a].top_level(ws.table) - tip_h
            if hold >= cfg.raised_grasp_min_hold and not open_gripper_blockers(ws, a, pose, bounded=True):
                ws.grasps[a] = pose
                raised.append(a)
        return raised
    for a, obj in enumerate(ws.objects):
        blockers = first[a] if first is not None else open_gripper_blockers(ws, a, ws.grasps[a])
        if not blockers:
            continue
        floor = max(float(ws.objects[b].top_height) for b in blockers) + cfg.grasp_clearance
        support = max(ws.support_height(a), floor - cfg.tip_clearance)
        pose = grasp_pose(obj, ws.table, cfg, support, ws.approaches[a] if ws.approaches else None)
        tip = pose.translation + cfg.gripper.closing_point_to_tip * pose.rotation[:, 2]
        hold = obj.top_level(ws.table) - float(ws.table.signed_distance(tip[None])[0])
        if hold >= cfg.raised_grasp_min_hold and not open_gripper_blockers(ws, a, pose, bounded=True):
            ws.grasps[a] = pose
            raised.append(a)
    return raised


def _grasp_blockers_now(ws: Workspace) -> list[list[int]]:
    """:func:`open_gripper_blockers` of every object at its current grasp, from one batched
    broad phase (the grasp family of :func:`build_bounds`): the same lists, in the same order."""
    n_obj, n_p = len(ws.objects), len(ws.gripper.open)
    g_rot = np.array([g.rotation for g in ws.grasps])
    g_pos = np.array([g.translation for g in ws.grasps])
    local = np.stack([pc.vertices for pc in ws.gripper.open])  # (P, 8, 3)
    proj = (np.einsum("nij,pkj->npki", g_rot, local) + g_pos[:, None, None]) @ ws.axes.T  # (N, P, 8, K)
    glo, ghi = proj.min(axis=2), proj.max(axis=2)  # (N, P, K)
    not_support = ~np.eye(n_obj, dtype=bool)
    for a, sup in enumerate(ws.supports):
        not_support[a, sup] = False
    clear = np.asarray(ws.clearances) + _TIE  # (P,)
    sel = np.concatenate([np.zeros((n_obj, n_obj, 1), dtype=np.int64),
                          np.broadcast_to(ws.axis_of[:, None, :], (n_obj, n_obj, 2)),
                          np.broadcast_to(ws.axis_of[None, :, :], (n_obj, n_obj, 2))], axis=2)  # (A, B, 5)
    n_idx, p_idx = np.arange(n_obj), np.arange(n_p)
    k = ws.axes.shape[0]
    at_g = (n_idx[:, None, None, None] * n_p + p_idx[None, None, :, None]) * k + sel[:, :, None]
    g_lo, g_hi = np.take(glo, at_g), np.take(ghi, at_g)  # (A, B, p, 5), as build_bounds gathers them
    at_b = n_idx[None, :, None] * k + sel
    pre = separation(g_lo, g_hi, np.take(ws.olo, at_b)[:, :, None], np.take(ws.ohi, at_b)[:, :, None])  # (A, B, p)
    a_, b_, p_ = np.nonzero((pre <= clear) & not_support[:, :, None])
    near = _gathered(separation, [(glo, (a_, p_)), (ghi, (a_, p_)), (ws.olo, (b_,)), (ws.ohi, (b_,))])[0] <= clear[p_]
    distance = ws.checker.distance
    found: list[list[int]] = [[] for _ in range(n_obj)]
    queries = 0
    for a, b, p in zip(a_[near].tolist(), b_[near].tolist(), p_[near].tolist()):  # (A, B, p) order
        if found[a] and found[a][-1] == b:
            continue  # one piece too close is enough
        queries += 1
        if distance(ws.open_shapes[p], ws.grasps[a], ws.obj_shapes[b], ws.obj_poses[b]) < ws.clearances[p]:
            found[a].append(b)
    ws.queries["block_grasp"] += queries
    return found


def eroded_sides(vertices: np.ndarray, obj: ObjectModel, tol: float) -> np.ndarray:
    """Hull ``vertices`` (world, m) with the sides pulled in by ``tol`` along dir1 and dir3.

    Each vertex is scaled about the oriented box centre along the two table-plane axes so the
    box extents shrink by ``2 tol`` (at most to half); heights are kept. Exact for the boxes
    and a close inner bound for the cylinders of the clutter scenes.
    """
    axes = np.asarray(obj.directions, float)[[0, 2]]  # (2, 3): dir1, dir3
    v = np.asarray(vertices, float)
    s = v @ axes.T  # (K, 2)
    lo, hi = s.min(axis=0), s.max(axis=0)
    extent = np.maximum(hi - lo, 1e-9)
    scale = np.maximum(1.0 - 2.0 * tol / extent, 0.5)
    centre = 0.5 * (lo + hi)
    return v + ((s - centre) * (scale - 1.0)) @ axes


def eroded_sides_stacked(vertices: np.ndarray, axes: np.ndarray, tol: float) -> np.ndarray:
    """:func:`eroded_sides` of N hulls at once: ``vertices`` (N, K, 3) (world, m; a hull shorter
    than K padded with copies of one of its vertices), ``axes`` (N, 2, 3) each object's dir1 and
    dir3. The same vertices to the bit (stacked products run the same kernel per hull)."""
    s = vertices @ axes.transpose(0, 2, 1)  # (N, K, 2)
    lo, hi = s.min(axis=1), s.max(axis=1)
    extent = np.maximum(hi - lo, 1e-9)
    scale = np.maximum(1.0 - 2.0 * tol / extent, 0.5)
    centre = 0.5 * (lo + hi)
    return vertices + ((s - centre[:, None]) * (scale - 1.0)[:, None]) @ axes


def _bound_axes(ws: Workspace) -> tuple[np.ndarray, np.ndarray]:
    """The shared unit axes (K, 3): the table normal, every object's dir1 and dir3, every grasp
    pose's tool axes, duplicates removed; and (N, 2) the index of each object's dir1, dir3 among them."""
    axes = [ws.table.normal[None]]
    for i, obj in enumerate(ws.objects):
        axes.append(np.asarray(obj.directions, float)[[0, 2]])
        axes.append(ws.grasps[i].rotation.T)  # the grasp tool axes (rows)
    unique, index = unique_axes_index(np.concatenate(axes))
    rows = 1 + 5 * np.arange(len(ws.objects))
    return unique, np.stack([index[rows], index[rows + 1]], axis=1).reshape(-1, 2)


def prepare_bounds(ws: Workspace, verts: list[np.ndarray]) -> None:
    """Fill ``ws.axes`` and the objects' projections ``ws.olo``, ``ws.ohi`` (N, K) on them (m).

    The axes depend on the grasp rotations only, which raising a grasp keeps (it moves the
    grasp along the approach), so they hold before and after :func:`raise_blocked_grasps`.
    """
    if not ws.objects:
        return
    ws.axes, ws.axis_of = _bound_axes(ws)
    ws.olo, ws.ohi = project_sets(verts, ws.axes)


def build_bounds(ws: Workspace, verts: list[np.ndarray]) -> None:
    """Project every placed shape on the shared axes and list the pairs the narrow phase needs.

    Axes: the table normal, every object's dir1 and dir3 and every grasp pose's tool axes
    (duplicates removed). Candidates are kept per family (``grasp_cands``, ``move_cands``,
    ``grip_cands``, ``pp_cands``) in (A, direction, B, piece) order; an absent pair is proven
    farther than the family's margin (0, the grasp clearance, or n) over all push lengths.

    With ``cfg.fast_setup`` every (A, direction, B, piece) entry is first bounded on five of
    the axes (the table normal, A's and B's dir1 and dir3), and only the entries that
    survive get the bound on all K axes (K grows with the objects: the all-pairs bound costs
    N^2 K ~ N^3). A bound on a subset of the axes is never larger, so the candidates and their
    values are exactly those of the all-pairs bound; the plain setup computes that directly.
    """
    n_obj = len(ws.objects)
    if n_obj == 0:
        return
    fast = ws.cfg.fast_setup and ws.axes is not None
    if fast:
        axes_arr, olo, ohi = ws.axes, ws.olo, ws.ohi
    else:
        axes_arr = _bound_axes(ws)[0]
    n_p = len(ws.gripper.open)
    k = axes_arr.shape[0]
    # Every gripper piece at every pose in two batched transforms (poses x corners x 3).
    open_local = np.concatenate([pc.vertices for pc in ws.gripper.open])  # (n_p * 8, 3)
    closed_local = np.concatenate([pc.vertices for pc in ws.gripper.closed])
    g_rot = np.array([g.rotation for g in ws.grasps])
    g_pos = np.array([g.translation for g in ws.grasps])
    pp = [ws.pushes[(i, d)].pushing_pose for i in range(n_obj) for d in DIRECTIONS]
    c_rot, c_pos = np.array([q.rotation for q in pp]), np.array([q.translation for q in pp])
    open_w = np.einsum("nij,kj->nki", g_rot, open_local) + g_pos[:, None]
    closed_w = np.einsum("nij,kj->nki", c_rot, closed_local) + c_pos[:, None]
    corners = len(ws.gripper.open[0].vertices)
    if fast:
        # the same reduction as project_sets, per piece (every piece has `corners` vertices)
        glo, ghi = _piece_intervals(open_w.reshape(n_obj * n_p, corners, 3), axes_arr)
        clo, chi = _piece_intervals(closed_w.reshape(n_obj * 4 * n_p, corners, 3), axes_arr)
        glo, ghi = glo.reshape(n_obj, n_p, k), ghi.reshape(n_obj, n_p, k)
        clo, chi = clo.reshape(n_obj, 4, n_p, k), chi.reshape(n_obj, 4, n_p, k)
    else:
        open_v = list(open_w.reshape(n_obj * n_p, corners, 3))
        closed_v = list(closed_w.reshape(n_obj * 4 * n_p, corners, 3))
        lo, hi = project_sets(verts + open_v + closed_v, axes_arr)
        olo, ohi = lo[:n_obj], hi[:n_obj]  # (N, K)
        glo = lo[n_obj : n_obj + n_obj * n_p].reshape(n_obj, n_p, k)
        ghi = hi[n_obj : n_obj + n_obj * n_p].reshape(n_obj, n_p, k)
        clo = lo[n_obj + n_obj * n_p :].reshape(n_obj, 4, n_p, k)
        chi = hi[n_obj + n_obj * n_p :].reshape(n_obj, 4, n_p, k)
    vec = np.array([[ws.pushes[(i, d)].vector for d in DIRECTIONS] for i in range(n_obj)])  # (N, 4, 3)
    s = vec @ axes_arr.T  # (N, 4, K): projection speed of a pushed shape on each axis
    c = ws.cfg
    t_first = max(c.min_push_steps, 0) * c.push_step
    t_last = c.max_push_steps * c.push_step
    other = ~np.eye(n_obj, dtype=bool)  # (A, B): B != A
    not_support = other.copy()
    for a, sup in enumerate(ws.supports):
        not_support[a, sup] = False  # A's supports never count for A's grasp
    grip_margin = max(c.grasp_clearance, c.palm_clearance)
    if not fast:
        # open gripper at the grasp pose vs objects, as (A, B, p)
        sep = separation(glo[:, None], ghi[:, None], olo[None, :, None], ohi[None, :, None])
        _group(ws.grasp_cands, (sep <= grip_margin + _TIE) & not_support[:, :, None], 1, sep)
        # moved object vs objects, as (A, d, B)
        mlo, mhi = sweep_interval(
            olo[:, None, None], ohi[:, None, None], s[:, :, None], olo[None, None], ohi[None, None], _TIE
        )
        live = (mhi >= max(t_first, c.push_step) - _TIE) & (mlo <= t_last + _TIE) & (mlo <= mhi) & other[:, None, :]
        _group(ws.move_cands, live, 2, mlo, mhi)
        # moved open gripper vs objects, as (A, d, B, p)
        tlo, thi = sweep_interval(
            glo[:, None, None],
            ghi[:, None, None],
            s[:, :, None, None],
            olo[None, None, :, None],
            ohi[None, None, :, None],
            grip_margin + _TIE,
        )
        live = (thi >= t_first - _TIE) & (tlo <= t_last + _TIE) & (tlo <= thi) & not_support[:, None, :, None]
        _group(ws.grip_cands, live, 2, tlo, thi)
        # closed gripper at each pushing pose vs objects, as (A, d, B, p)
        sep = separation(clo[:, :, None], chi[:, :, None], olo[None, None, :, None], ohi[None, None, :, None])
        _group(ws.pp_cands, (sep < c.cost_n + _TIE) & other[:, None, :, None], 2, sep)
        return
    # The prefilter: each (A, B) pair on five of the shared axes, the table normal and A's and B's
    # dir1 and dir3 (the sides of box-like objects, and of A's pushing corridor).
    n_idx = np.arange(n_obj)
    sel = np.concatenate([np.zeros((n_obj, n_obj, 1), dtype=np.int64),
                          np.broadcast_to(ws.axis_of[:, None, :], (n_obj, n_obj, 2)),
                          np.broadcast_to(ws.axis_of[None, :, :], (n_obj, n_obj, 2))], axis=2)  # (A, B, 5)
    # The gathers as flat indices into the C-contiguous arrays (np.take): numpy's multi-index
    # gathers cost ~1.5-2x more at these sizes, for the same values.
    at_b = n_idx[None, :, None] * k + sel
    ob_lo, ob_hi = np.take(olo, at_b), np.take(ohi, at_b)  # B on the pair's axes (A, B, 5)
    at_a = n_idx[:, None, None] * k + sel
    oa_lo, oa_hi = np.take(olo, at_a), np.take(ohi, at_a)  # A
    s_sel = np.take(s, (n_idx[:, None, None, None] * 4 + np.arange(4)[None, :, None, None]) * k + sel[:, None])  # (A, d, B, 5)
    p_idx = np.arange(n_p)
    at_g = (n_idx[:, None, None, None] * n_p + p_idx[None, None, :, None]) * k + sel[:, :, None]
    g_lo, g_hi = np.take(glo, at_g), np.take(ghi, at_g)  # (A, B, p, 5)
    # open gripper at the grasp pose vs objects, as (A, B, p)
    pre = separation(g_lo, g_hi, ob_lo[:, :, None], ob_hi[:, :, None])
    a_, b_, p_ = np.nonzero((pre <= grip_margin + _TIE) & not_support[:, :, None])
    sep = _gathered(separation, [(glo, (a_, p_)), (ghi, (a_, p_)), (olo, (b_,)), (ohi, (b_,))])[0]
    keep = sep <= grip_margin + _TIE
    _group_rows(ws.grasp_cands, 1, [a_[keep], b_[keep], p_[keep]], [sep[keep]])
    # moved object vs objects, as (A, d, B)
    first = max(t_first, c.push_step)
    mlo, mhi = sweep_interval(oa_lo[:, None], oa_hi[:, None], s_sel, ob_lo[:, None], ob_hi[:, None], _TIE)
    a_, d_, b_ = np.nonzero((mhi >= first - _TIE) & (mlo <= t_last + _TIE) & (mlo <= mhi) & other[:, None, :])
    mlo, mhi = _gathered(sweep_interval, [(olo, (a_,)), (ohi, (a_,)), (s, (a_, d_)), (olo, (b_,)), (ohi, (b_,))], _TIE)
    keep = (mhi >= first - _TIE) & (mlo <= t_last + _TIE) & (mlo <= mhi)
    _group_rows(ws.move_cands, 2, [a_[keep], d_[keep], b_[keep]], [mlo[keep], mhi[keep]])
    # moved open gripper vs objects, as (A, d, B, p)
    margin = grip_margin + _TIE
    tlo, thi = sweep_interval(g_lo[:, None], g_hi[:, None], s_sel[:, :, :, None], ob_lo[:, None, :, None],
                              ob_hi[:, None, :, None], margin)
    a_, d_, b_, p_ = np.nonzero((thi >= t_first - _TIE) & (tlo <= t_last + _TIE) & (tlo <= thi)
                                & not_support[:, None, :, None])
    tlo, thi = _gathered(sweep_interval, [(glo, (a_, p_)), (ghi, (a_, p_)), (s, (a_, d_)), (olo, (b_,)), (ohi, (b_,))],
                         margin)
    keep = (thi >= t_first - _TIE) & (tlo <= t_last + _TIE) & (tlo <= thi)
    _group_rows(ws.grip_cands, 2, [a_[keep], d_[keep], b_[keep], p_[keep]], [tlo[keep], thi[keep]])
    # closed gripper at each pushing pose vs objects, as (A, d, B, p)
    sel_c = sel[:, None, :, None, :]  # (A, 1, B, 1, 5)
    at_c = ((n_idx[:, None, None, None, None] * 4 + np.arange(4)[None, :, None, None, None]) * n_p
            + p_idx[None, None, None, :, None]) * k + sel_c
    c_lo, c_hi = np.take(clo, at_c), np.take(chi, at_c)  # (A, d, B, p, 5)
    pre = separation(c_lo, c_hi, ob_lo[:, None, :, None], ob_hi[:, None, :, None])
    a_, d_, b_, p_ = np.nonzero((pre < c.cost_n + _TIE) & other[:, None, :, None])
    sep = _gathered(separation, [(clo, (a_, d_, p_)), (chi, (a_, d_, p_)), (olo, (b_,)), (ohi, (b_,))])[0]
    keep = sep < c.cost_n + _TIE
    _group_rows(ws.pp_cands, 2, [a_[keep], d_[keep], b_[keep], p_[keep]], [sep[keep]])




def _piece_intervals(pieces: np.ndarray, axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(M, K) min and max projections (m) of M placed pieces' corners ((M, C, 3), world) on the
    (K, 3) axes, a slice of pieces at a time (the (M, C, K) products are never one large array)."""
    step = max(1, CHUNK // max(pieces.shape[1] * len(axes), 1))
    lo, hi = [], []
    for start in range(0, len(pieces), step):
        proj = pieces[start:start + step] @ axes.T
        lo.append(proj.min(axis=1))
        hi.append(proj.max(axis=1))
    return np.concatenate(lo), np.concatenate(hi)


def _gathered(
    fn: Any, sources: list[tuple[np.ndarray, tuple[np.ndarray, ...]]], *scalars: float
) -> tuple[np.ndarray, ...]:
    """``fn(*(array[index] for array, index in sources), *scalars)`` for (R,) candidate rows, made
    about ``broadphase.CHUNK`` elements at a time: the (R, K) gathers are then never whole arrays
    (fresh memory is the cost of large temporaries here). ``fn`` is elementwise over rows; the
    same values."""
    rows = len(sources[0][1][0])
    step = max(1, CHUNK // max(sources[0][0].shape[-1], 1))
    parts = []
    for start in range(0, max(rows, 1), step):
        sl = slice(start, start + step)
        out = fn(*(array[tuple(i[sl] for i in index)] for array, index in sources), *scalars)
        parts.append(out if isinstance(out, tuple) else (out,))
    return tuple(np.concatenate(p) for p in zip(*parts))


def _group_rows(out: dict, key_dims: int, index: list[np.ndarray], values: list[np.ndarray]) -> None:
    """:func:`_group` of entries given as index and value columns (in index order).

    The rows come sorted by key, so each key's rows are one slice: one list per key, not one
    dict lookup per row (a few thousand rows at 8 objects).
    """
    if not len(index[0]):
        return
    keys = index[:key_dims]
    change = np.zeros(len(keys[0]), dtype=bool)
    change[0] = True
    for k in keys:
        change[1:] |= k[1:] != k[:-1]
    first = np.flatnonzero(change)
    starts = first.tolist() + [len(change)]
    rows = list(zip(*[c.tolist() for c in index[key_dims:]], *[v.tolist() for v in values]))
    heads = keys[0][first].tolist() if key_dims == 1 else list(zip(*[k[first].tolist() for k in keys]))
    for key, lo, hi in zip(heads, starts[:-1], starts[1:]):
        got = out.get(key)
        if got is None:
            out[key] = rows[lo:hi]
        else:
            got.extend(rows[lo:hi])


def _group(out: dict, mask: np.ndarray, key_dims: int, *values: np.ndarray) -> None:
    """``out[key] = [(*rest_of_index, *values at index), ...]`` for the True entries of ``mask``,
    keyed by the first ``key_dims`` indices (one int, or a tuple of them), in index order."""
    idx = np.nonzero(mask)
    cols = [i.tolist() for i in idx] + [v[idx].tolist() for v in values]
    for row in zip(*cols):
        key = row[0] if key_dims == 1 else row[:key_dims]
        out.setdefault(key, []).append(row[key_dims:])


# --- block_grasp (Alg. 3) ----------------------------------------------------------------------


def block_grasp(ws: Workspace) -> set[Fact]:
    """``(block_grasp B A)`` for every B the open gripper at A's grasp pose is closer than its piece's clearance to."""
    facts: set[Fact] = set()
    distance = ws.checker.distance
    queries = 0
    for a, cands in ws.grasp_cands.items():
        pose = ws.grasps[a]
        done: set[int] = set()
        for b, p, _ in sorted(cands, key=lambda c: (c[0], c[2])):  # per B, nearest piece first
            if b in done:
                continue
            queries += 1
            if distance(ws.open_shapes[p], pose, ws.obj_shapes[b], ws.obj_poses[b]) < ws.clearances[p]:
                facts.add(("block_grasp", ws.names[b], ws.names[a]))
                done.add(b)  # a block ends the pair
    ws.queries["block_grasp"] += queries
    return facts


# --- block_push (Alg. 4), push lengths and costs -----------------------------------------------


@dataclass
class PushResult:
    """One (object, direction) push as Alg. 4 evaluates it.

    Attributes:
        length: the push length (m), a multiple of ``push_step``; ``max_push_length`` rounded
            down to a step when the object never became graspable (``exhausted``).
        blockers: indices of the objects that block this push (the skip set BO at the end).
        cost: the symbolic cost from ``d_min``.
        d_min: the closed gripper's clearance at the pushing pose to the other objects (m),
            ``inf`` when every object is farther than the broad-phase bound ``cost_n``.
        exhausted: no graspable place within ``max_push_length``; the objects blocking the
            grasp there are added to the blockers.
        shoved: the blockers found only on the gripper's approach from the pushing pose to A
            (``push_approach_step``, beyond Alg. 4): the push would shove them along with A.
            Alg. 4's state is the one without their facts (the loop's last resort).
        pushed_into: the blockers A itself runs into on its way (Alg. 4's moved-object test),
            with ``clear_until`` the push offset (m) up to which A is clear of each (the step
            before it is hit): the push would shove them along too (``shove`` last resort),
            each by up to ``length - clear_until``.
    """

    length: float
    blockers: list[int]
    cost: int
    d_min: float
    exhausted: bool = False
    shoved: list[int] = field(default_factory=list)
    pushed_into: list[int] = field(default_factory=list)
    clear_until: list[float] = field(default_factory=list)

    def shoves(self) -> dict[int, float]:
        """Every object this push would shove along -> how far (m, along the push): the gripper's
        (``shoved``, the whole length) and A's (``pushed_into``, from where A reaches it)."""
        out = {b: self.length for b in self.shoved}
        for b, t in zip(self.pushed_into, self.clear_until):
            out[b] = max(out.get(b, 0.0), self.length - t)
        return out


def _grasp_blockers(
    ws: Workspace, cands: list, t: float, grasp_t: Pose | tuple[Pose, np.ndarray], skip: set[int], first_only: bool,
    ahead: dict
) -> list[int]:
    """Objects (not in ``skip``) that block the open gripper at A's grasp pose moved by ``t``.

    ``grasp_t``: that pose, or ``(grasp, direction)`` to have it made (``grasp`` translated by
    ``t * direction``) only when a candidate needs a query.

    ``cands`` are the broad-phase candidates ``(B, piece, t_lo, t_hi)``, grouped by B.
    ``ahead[(b, p)]`` is a translation up to which (b, p) is known to stay clear: a distance
    D measured at t0 cannot drop below the clearance before t0 + D - clearance, because a
    translation by dt changes the distance by at most dt.
    """
    distance = ws.checker.distance
    found: list[int] = []
    queries = 0
    for b, p, lo, hi in cands:
        if b in skip or t < lo or t > hi or (found and found[-1] == b) or t <= ahead.get((b, p), -1.0):
            continue
        queries += 1
        if type(grasp_t) is tuple:
            grasp_t = fast_pose(grasp_t[0].rotation, grasp_t[0].translation + t * grasp_t[1])
        dist = distance(ws.open_shapes[p], grasp_t, ws.obj_shapes[b], ws.obj_poses[b])
        clearance = ws.clearances[p]
        if dist < clearance:
            found.append(b)
            if first_only:
                break
        else:
            ahead[(b, p)] = t + (dist - clearance) - _TIE
    ws.queries["block_push"] += queries
    return found


def evaluate_push(ws: Workspace, a: int, direction: str) -> PushResult:
    """Alg. 4 for object ``a`` along ``direction``: blockers, length, cost."""
    cfg = ws.cfg
    di = DIRECTIONS.index(direction)
    geom = ws.pushes[(a, direction)]
    vec = geom.vector
    collide = ws.checker.collide
    shape_a = ws.slide_shapes[a]
    origin_a = ws.origins[a]
    grasp = ws.grasps[a]
    move_cands = ws.move_cands.get((a, di), [])
    grip_cands = ws.grip_cands.get((a, di), [])
    blockers: list[int] = []  # BO, in the order found
    clear_until: list[float] = []  # per moved-object blocker (the first ones in BO), the last offset clear of it
    skip = set(ws.supports[a])  # BO plus A's supports (never part of A's graspability)
    ahead: dict = {}
    queries = 0
    length, exhausted = None, False
    k = max(cfg.min_push_steps, 0)
    max_steps = cfg.max_push_steps
    while k <= max_steps:
        t = k * cfg.push_step
        if k > 0:
            pose_t = None
            for b, lo, hi in move_cands:
                if t < lo or t > hi or b in blockers:
                    continue
                if pose_t is None:
                    pose_t = fast_pose(_EYE, origin_a + t * vec)
                queries += 1
                if collide(shape_a, pose_t, ws.obj_shapes[b], ws.obj_poses[b]):
                    blockers.append(b)
                    clear_until.append(t - cfg.push_step)
                    skip.add(b)
        grasp_t = grasp if k == 0 else (grasp, vec)  # the moved pose made only if a query needs it
        if not _grasp_blockers(ws, grip_cands, t, grasp_t, skip, True, ahead):
            length = t
            break
        k += 1
    if length is None:  # never graspable: whatever blocks the grasp at the last place blocks the push
        exhausted = True
        t = max_steps * cfg.push_step
        grasp_t = fast_pose(grasp.rotation, grasp.translation + t * vec)
        for b in _grasp_blockers(ws, grip_cands, t, grasp_t, skip, False, {}):
            blockers.append(b)
            skip.add(b)
        length = t
    # The closed gripper at the pushing pose: collisions block, the clearance sets the cost.
    d_min = math.inf
    pp = geom.pushing_pose
    distance = ws.checker.distance
    hit: list[int] = []
    for b, p, bound in ws.pp_cands.get((a, di), []):
        if (hit and hit[-1] == b) or (bound > _TIE and d_min <= 0.0):
            continue  # B already hits, or this piece cannot collide and the cost is already maximal
        if bound <= _TIE:
            queries += 1
            if collide(ws.closed_shapes[p], pp, ws.obj_shapes[b], ws.obj_poses[b]):
                hit.append(b)
                d_min = min(d_min, 0.0)
                continue
        if d_min > 0.0:
            queries += 1
            d_min = min(d_min, distance(ws.closed_shapes[p], pp, ws.obj_shapes[b], ws.obj_poses[b]))
    blockers.extend(b for b in hit if b not in blockers)
    shoved, approach_queries = _approach_blockers(ws, a, geom, blockers)
    ws.queries["block_push"] += queries + approach_queries
    # A runs into these; the ones the gripper at its pushing pose also hits cannot be shoved (it cannot be placed).
    into = [(b, round(t, 9)) for b, t in zip(blockers, clear_until) if b not in hit]
    return PushResult(round(length, 9), blockers + shoved, push_cost(d_min, cfg), d_min, exhausted, shoved,
                      [b for b, _ in into], [t for _, t in into])


_OFFSETS: dict[tuple[float, float], list[float]] = {}


def _approach_offsets(step: float, gap: float) -> list[float]:
    """The offsets (m) at which the closed gripper is tested on its approach: every ``step`` up to
    ``gap`` (or ``gap`` alone when shorter), as floats; a pure function of the two, memoised (a
    gripper has two front extents, so a state asks for the same two lists ~4N times)."""
    key = (step, gap)
    got = _OFFSETS.get(key)
    if got is None:
        if len(_OFFSETS) > 64:
            _OFFSETS.clear()
        got = _OFFSETS[key] = (np.arange(step, gap + 1e-9, step) if gap >= step else np.array([gap])).tolist()
    return got


def _approach_blockers(ws: Workspace, a: int, geom: PushGeometry, blockers: list[int]) -> tuple[list[int], int]:
    """(objects not in ``blockers`` that the closed gripper hits on its way from the pushing pose to ``a``, queries).

    The gripper is tested every ``state.push_approach_step`` (m) over the gap it closes before
    touching ``a`` (``pushing_distance`` minus the fingers' front extent), against the objects
    near its pushing pose (the pushing-pose candidates); ``a``'s supports are skipped.

    With ``cfg.fast_setup`` a candidate is tested only from the first offset that reaches its
    broad-phase bound: a translation by ``o`` (m) brings two shapes at most ``o`` closer, so
    a piece farther than ``o`` (less the solvers' contact tolerance) cannot touch B there.
    """
    step = ws.cfg.push_approach_step
    gap = ws.cfg.pushing_distance - geom.front_extent
    cands = ws.pp_cands.get((a, DIRECTIONS.index(geom.direction)), [])
    if step <= 0 or gap <= 0 or not cands:
        return [], 0
    pp = geom.pushing_pose
    offsets = _approach_offsets(step, gap)
    poses: list[Pose | None] = [None] * len(offsets)  # made when first needed
    places = None  # every offset's closing point ((offsets, 3), world), made at the first query
    collide = ws.checker.collide
    skip = set(ws.supports[a]) | set(blockers)
    shoved: list[int] = []
    queries = 0
    fast = ws.cfg.fast_setup
    for b, p, bound in cands:
        if b in skip or b in shoved:
            continue
        for i in range(bisect.bisect_left(offsets, bound - _CONTACT_SLACK) if fast else 0, len(offsets)):
            pose = poses[i]
            if pose is None:
                if places is None:  # pp.translation + offset * vector, for all offsets at once (the same values)
                    places = pp.translation + np.array(offsets)[:, None] * geom.vector
                pose = poses[i] = fast_pose(pp.rotation, places[i])
            queries += 1
            if collide(ws.closed_shapes[p], pose, ws.obj_shapes[b], ws.obj_poses[b]):
                shoved.append(b)
                break
    return shoved, queries


def block_push(ws: Workspace) -> tuple[set[Fact], dict[tuple[str, str], PushResult]]:
    """Alg. 4 for every object and direction: the ``block_push`` facts and each push's result."""
    facts: set[Fact] = set()
    results: dict[tuple[str, str], PushResult] = {}
    for a, name in enumerate(ws.names):
        for d in DIRECTIONS:
            res = evaluate_push(ws, a, d)
            results[(name, d)] = res
            facts.update(("block_push", ws.names[b], name, d) for b in res.blockers)
    return facts, results
