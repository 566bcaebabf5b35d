"""Object models straight from scene geometry: what perception would build, without a sensor.

A straight-down orthographic view of the scene: each object's convex shape (box corners,
a cylinder as a ``segments``-gon prism, a mesh's convex hull) is sampled on a world-aligned
grid of ``points_per_m2`` plus points along its footprint outline (so hulls reach the true
edges), each sample lifted to the shape's highest point above it, and kept only where no
other object is higher (occlusion). The visible points go through perception's own
modelling (:func:`tcf.perception.modelling.model_object`, top refinement off: every point
is on the visible top), so the :class:`ObjectModel` is the one perception would build:

* ``points`` = ``top_points`` = the visible samples; ``projected`` their projections onto
  the table; ``hull_vertices`` the hull of both; ``centroid`` the mean of both,
  ``top_centroid`` the points' mean;
* ``directions``: PCA of the top points projected onto the table, with perception's sign
  rule: dir1 points along the positive side of the world axis (+x or +y) it is closer to;
  dir2 = -dir1, dir3 with the sign of ``n x dir1``, dir4 = -dir3 (DESIGN.md);
* ``box_dims`` along dir1, dir3, n; ``top_height`` the highest point above the table.

World frame, metres; the table is the plane z = ``table_height`` with normal +z.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

from tcf.objects import ObjectModel
from tcf.plane import Plane
from tcf.scenes.geometry import box_corners, convex_hull_2d, mesh_vertices, rpy_matrix
from tcf.scenes.spec import ObjectSpec

_EPS = 1e-7  # m: boundary tolerance of the ray / half-space tests


def table_plane(table_height: float = 0.0) -> Plane:
    """The horizontal table plane z = ``table_height`` in ``world``, normal +z."""
    return Plane(np.array([0.0, 0.0, 1.0, -float(table_height)]))


def shape_vertices(spec: ObjectSpec, segments: int = 48, base_dir: str | Path | None = None) -> np.ndarray:
    """World vertices (N, 3) of the convex shape of ``spec`` (box, cylinder as a prism, mesh hull)."""
    size = np.asarray(spec.size, float)
    pos = np.asarray(spec.position, float)
    if spec.shape == "box":
        return box_corners(size, pos, np.asarray(spec.rpy, float))
    rot = rpy_matrix(spec.rpy)
    if spec.shape == "cylinder":
        ang = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
        ring = np.stack([size[0] / 2 * np.cos(ang), size[1] / 2 * np.sin(ang)], axis=1)
        bottom = np.column_stack([ring, np.full(segments, -size[2] / 2)])
        local = np.concatenate([bottom, bottom + [0.0, 0.0, size[2]]])
        return pos + local @ rot.T
    if spec.shape == "mesh":
        path = Path(spec.mesh or "")
        if base_dir is not None and not path.is_absolute():
            path = Path(base_dir) / path
        v = mesh_vertices(path) * size
        v = v - (v.max(axis=0) + v.min(axis=0)) / 2.0  # position is the bounding box's centre
        return pos + v @ rot.T
    raise ValueError(f"object {spec.name}: unknown shape {spec.shape!r}")


def _top_z(eq: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """Highest z (M,) of the convex polytope ``eq`` (F, 4: a.p + b <= 0 inside) above each (x, y); -inf outside."""
    a_xy, a_z, b = eq[:, :2], eq[:, 2], eq[:, 3]
    rhs = -(xy @ a_xy.T + b)  # a_z * z <= rhs
    up, down, flat = a_z > 1e-12, a_z < -1e-12, np.abs(a_z) <= 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        bounds = rhs / np.where(flat, 1.0, a_z)
    z_hi = np.min(np.where(up, bounds, np.inf), axis=1)
    z_lo = np.max(np.where(down, bounds, -np.inf), axis=1)
    ok = (z_hi >= z_lo - _EPS) & np.all(np.where(flat, rhs >= -_EPS, True), axis=1)
    return np.where(ok, z_hi, -np.inf)


def _outline(polygon: np.ndarray, spacing: float) -> np.ndarray:
    """Points every ``spacing`` (or closer) along a closed polygon (K, 2), its vertices included."""
    out = []
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
        m = max(int(np.ceil(np.linalg.norm(b - a) / spacing)), 1)
        out.append(a + (b - a) * (np.arange(m)[:, None] / m))
    return np.concatenate(out)


def _inset(polygon: np.ndarray, eps: float) -> np.ndarray:
    """The polygon's vertices moved ``eps`` towards its centroid (so boundary samples hit the shape)."""
    c = polygon.mean(axis=0)
    d = polygon - c
    return polygon - eps * d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)


def model_from_points(name: str, points: np.ndarray, table: Plane, extra: dict | None = None) -> ObjectModel:
    """The :class:`ObjectModel` perception builds from an object's visible points (N, 3), world, m.

    This is :func:`tcf.perception.modelling.model_object` with the top-surface refinement off
    (every point given is already on the visible top), so directions, their sign rule,
    hull, centroids and dims are perception's own.
    """
    from tcf.perception.config import PerceptionConfig  # imported here: tcf.state stays light
    from tcf.perception.modelling import model_object

    model = model_object(np.asarray(points, float), table, name, PerceptionConfig(refine_top=False))
    model.extra.update(extra or {})
    return model


def visible_top_points(
    specs: list[ObjectSpec],
    points_per_m2: float = 40_000.0,
    segments: int = 48,
    base_dir: str | Path | None = None,
) -> list[np.ndarray]:
    """Per object, the points (M, 3) of its surface visible from straight above (world, m)."""
    spacing = 1.0 / np.sqrt(points_per_m2)
    verts = [shape_vertices(s, segments, base_dir) for s in specs]
    eqs = [ConvexHull(v).equations for v in verts]
    out = []
    for i, v in enumerate(verts):
        poly = convex_hull_2d(v[:, :2])
        lo, hi = poly.min(axis=0), poly.max(axis=0)
        gx = np.arange(np.ceil(lo[0] / spacing), np.floor(hi[0] / spacing) + 1) * spacing
        gy = np.arange(np.ceil(lo[1] / spacing), np.floor(hi[1] / spacing) + 1) * spacing
        grid = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1).reshape(-1, 2)
        xy = np.concatenate([grid, _outline(_inset(poly, 10 * _EPS), spacing)])
        z = _top_z(eqs[i], xy)
        keep = np.isfinite(z)
        xy, z = xy[keep], z[keep]
        for j, eq in enumerate(eqs):
            if j == i or len(z) == 0:
                continue
            vj = verts[j]
            near = np.all((xy >= vj[:, :2].min(axis=0) - _EPS) & (xy <= vj[:, :2].max(axis=0) + _EPS), axis=1)
            if not near.any():
                continue
            above = np.zeros(len(z), bool)
            above[near] = _top_z(eq, xy[near]) > z[near] + 1e-6
            xy, z = xy[~above], z[~above]
        out.append(np.column_stack([xy, z]))
    return out


def object_models_from_specs(
    specs: list[ObjectSpec],
    table_height: float = 0.0,
    points_per_m2: float = 40_000.0,
    names: list[str] | None = None,
    segments: int = 48,
    base_dir: str | Path | None = None,
    min_points: int = 10,
) -> list[ObjectModel]:
    """Object models of ``specs`` as a top-down sensor and perception would build them.

    Args:
        specs: the scene's objects (world frame, metres).
        table_height: z of the table top (m).
        points_per_m2: sampling density of the visible surfaces (40000 = the 5 mm voxel grid
            the perception downsamples to; 250000 = a raw Kinect frame at ~1 m).
        names: labels, default ``o0``, ``o1``, ... in spec order.
        segments: sides of the prism approximating a cylinder.
        base_dir: folder relative mesh paths are resolved against.
        min_points: objects with fewer visible points are not seen (dropped, as perception would).

    Returns:
        The models of the objects seen, in spec order; ``extra["spec"]`` holds the spec name.
    """
    table = table_plane(table_height)
    names = names or [f"o{i}" for i in range(len(specs))]
    clouds = visible_top_points(specs, points_per_m2, segments, base_dir)
    return [
        model_from_points(name, pts, table, {"spec": spec.name, "shape": spec.shape})
        for name, spec, pts in zip(names, specs, clouds)
        if len(pts) >= min_points
    ]
