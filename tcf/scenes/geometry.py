"""Footprint geometry of scene objects: what the validator and the clutter generator test.

Every object is approximated by a vertical prism: its *footprint* (the projection of the
shape onto the table plane, in ``world`` x, y, metres) extruded over ``[z_min, z_max]``
(world z, metres). A box or a mesh standing upright is exactly such a prism, an upright
cylinder is a circular one; a tilted shape is bounded by the prism over the convex hull
of its rotated bounding box, which over-approximates it (conservative for overlap tests).

Two prisms interpenetrate when their z intervals overlap *and* their footprints overlap:
an object stacked on another (z intervals only touching) is fine. Footprint pairs are
compared with a signed distance: positive is the gap between them, negative minus the
penetration depth (the length of the smallest translation that separates them).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tcf.errors import SceneError

# Cylinders are upright when roll and pitch are below this (rad): then their footprint is a circle.
_UPRIGHT_TOL = 1e-9


def rpy_matrix(rpy: np.ndarray | list[float]) -> np.ndarray:
    """Rotation matrix of roll, pitch, yaw (rad) about the fixed world x, y, z axes: Rz @ Ry @ Rx."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


@dataclass(frozen=True)
class Footprint:
    """A vertical prism in ``world``: a convex polygon or a circle in x, y, over [z_min, z_max].

    Attributes:
        center: (2,) x, y of the shape's centre (m).
        vertices: (K, 2) counter-clockwise polygon vertices (m); empty for a circle.
        radius: the circle's radius, or for a polygon the radius of the bounding circle about
            ``center`` (used to skip far pairs cheaply).
        z_min, z_max: bottom and top of the prism (m).
    """

    center: np.ndarray
    vertices: np.ndarray
    radius: float
    z_min: float
    z_max: float

    @property
    def is_circle(self) -> bool:
        return len(self.vertices) == 0

    def support(self, direction: np.ndarray) -> float:
        """How far the footprint reaches from ``center`` along the unit vector ``direction`` (m)."""
        if self.is_circle:
            return self.radius
        return float(np.max((self.vertices - self.center) @ direction))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned (x, y) lower and upper corners of the footprint (m)."""
        if self.is_circle:
            return self.center - self.radius, self.center + self.radius
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    def contains(self, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Whether each (x, y) of ``points`` (N, 2) lies inside the footprint shrunk by ``margin`` (m)."""
        return _signed_distance_points(self, np.atleast_2d(points)) <= -margin


def convex_hull_2d(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (K, 2) of (N, 2) points (Andrew's monotone chain)."""
    pts = np.unique(np.round(np.asarray(points, dtype=float), 12), axis=0)
    if len(pts) <= 2:
        return pts

    def half(seq: np.ndarray) -> list[np.ndarray]:
        chain: list[np.ndarray] = []
        for p in seq:
            while len(chain) >= 2:
                a, b = chain[-2], chain[-1]
                if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 1e-15:
                    break
                chain.pop()
            chain.append(p)
        return chain

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def box_corners(size: np.ndarray, position: np.ndarray, rpy: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) in ``world`` of a box of full edges ``size`` centred at ``position``."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return position + (signs * (np.asarray(size) / 2.0)) @ rpy_matrix(rpy).T


def footprint(shape: str, extent: np.ndarray, position: np.ndarray, rpy: np.ndarray) -> Footprint:
    """The prism of a shape with bounding-box ``extent`` (full x, y, z edges in its own frame, m).

    ``position`` is the bounding box's centre and ``rpy`` its orientation in ``world``.
    """
    extent, position, rpy = (np.asarray(v, dtype=float) for v in (extent, position, rpy))
    center = position[:2].copy()
    if shape == "cylinder" and abs(rpy[0]) < _UPRIGHT_TOL and abs(rpy[1]) < _UPRIGHT_TOL:
        r = 0.5 * float(max(extent[0], extent[1]))
        h = 0.5 * float(extent[2])
        return Footprint(center, np.zeros((0, 2)), r, float(position[2] - h), float(position[2] + h))
    if abs(rpy[0]) < _UPRIGHT_TOL and abs(rpy[1]) < _UPRIGHT_TOL:
        # Upright: the footprint is the rotated rectangle itself (the common, fast case).
        c, s = np.cos(rpy[2]), np.sin(rpy[2])
        half = extent[:2] / 2.0
        local = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]) * half  # counter-clockwise
        hull = center + local @ np.array([[c, s], [-s, c]])
        radius = float(np.hypot(*half))
        h = 0.5 * float(extent[2])
        return Footprint(center, hull, radius, float(position[2] - h), float(position[2] + h))
    corners = box_corners(extent, position, rpy)
    hull = convex_hull_2d(corners[:, :2])
    radius = float(np.max(np.linalg.norm(hull - center, axis=1)))
    return Footprint(center, hull, radius, float(corners[:, 2].min()), float(corners[:, 2].max()))


def _next(polygon: np.ndarray) -> np.ndarray:
    """Each vertex's successor around the polygon (cheaper than np.roll for tiny arrays)."""
    return np.concatenate([polygon[1:], polygon[:1]])


def _segment_distances(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Distance (N,) from each point (N, 2) to the boundary of a closed polygon (K, 2)."""
    a = polygon
    ab = _next(polygon) - a  # (K, 2) edge vectors
    ap = points[:, None, :] - a[None, :, :]  # (N, K, 2)
    t = np.clip(np.einsum("nkj,kj->nk", ap, ab) / np.maximum(np.einsum("kj,kj->k", ab, ab), 1e-300), 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - closest, axis=2).min(axis=1)


def _inside_convex(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Whether each point (N, 2) is inside (or on) a counter-clockwise convex polygon (K, 2)."""
    a = polygon
    ab = _next(polygon) - a
    ap = points[:, None, :] - a[None]
    cross = ab[None, :, 0] * ap[..., 1] - ab[None, :, 1] * ap[..., 0]
    return np.all(cross >= -1e-12, axis=1)


def _signed_distance_points(fp: Footprint, points: np.ndarray) -> np.ndarray:
    """Signed distance (N,) of points to the footprint's boundary: negative inside (m)."""
    if fp.is_circle:
        return np.linalg.norm(points - fp.center, axis=1) - fp.radius
    d = _segment_distances(points, fp.vertices)
    return np.where(_inside_convex(points, fp.vertices), -d, d)


def _sat_overlap(pa: np.ndarray, pb: np.ndarray) -> float:
    """Smallest projection overlap (m) of two convex polygons over their edge normals (<= 0: separated)."""
    edges = np.concatenate([_next(pa) - pa, _next(pb) - pb])
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    proj_a, proj_b = pa @ normals.T, pb @ normals.T  # (Ka, M), (Kb, M)
    overlap = np.minimum(proj_a.max(0), proj_b.max(0)) - np.maximum(proj_a.min(0), proj_b.min(0))
    return float(overlap.min())


def signed_distance_2d(a: Footprint, b: Footprint) -> float:
    """Signed distance between two footprints in the table plane (m).

    Positive: the Euclidean gap between them. Negative: minus the penetration depth (for
    two polygons the separating-axis overlap, exact for convex shapes; for a circle the
    depth of its centre plus its radius). Zero: touching.
    """
    if a.is_circle and b.is_circle:
        return float(np.linalg.norm(a.center - b.center) - a.radius - b.radius)
    if a.is_circle or b.is_circle:
        circle, poly = (a, b) if a.is_circle else (b, a)
        return float(_signed_distance_points(poly, circle.center[None])[0] - circle.radius)
    overlap = _sat_overlap(a.vertices, b.vertices)
    if overlap > 0.0:
        return -overlap
    # Separated convex polygons: the gap is the closest vertex-to-edge distance either way.
    return float(
        min(_segment_distances(a.vertices, b.vertices).min(), _segment_distances(b.vertices, a.vertices).min())
    )


def z_overlap(a: Footprint, b: Footprint) -> float:
    """Length (m) of the overlap of the two prisms' z intervals (negative: the vertical gap)."""
    return min(a.z_max, b.z_max) - max(a.z_min, b.z_min)


def penetration(a: Footprint, b: Footprint) -> float:
    """How deep (m) two prisms interpenetrate in 3D: min of the z overlap and the 2D penetration.

    Zero or negative means they do not interpenetrate (stacked, touching or apart).
    """
    dz = z_overlap(a, b)
    if dz <= 0.0:
        return dz
    circle_gap = float(np.linalg.norm(a.center - b.center)) - a.radius - b.radius
    if circle_gap > 0.0:
        return -circle_gap  # bounding circles apart: cheap early out (a lower bound of the gap)
    return min(dz, -signed_distance_2d(a, b))


def margin_inside_rect(fp: Footprint, lo: np.ndarray, hi: np.ndarray) -> float:
    """How far (m) the footprint stays inside the axis-aligned rectangle [lo, hi]; negative: sticks out."""
    fmin, fmax = fp.bounds()
    return float(min(np.min(fmin - lo), np.min(hi - fmax)))


# --- meshes -------------------------------------------------------------------------------------

_MESH_CACHE: dict[tuple[str, float], np.ndarray] = {}


def mesh_vertices(path: Path) -> np.ndarray:
    """The vertices (N, 3) of an ``.obj`` or ``.stl`` (ASCII or binary) mesh file, in its own units.

    A tiny reader on purpose: the validator needs only the bounding box, and importing a
    mesh library (open3d) would make every scene resolution pay its import time.
    """
    path = Path(path)
    key = (str(path), path.stat().st_mtime)
    if key in _MESH_CACHE:
        return _MESH_CACHE[key]
    suffix = path.suffix.lower()
    try:
        if suffix == ".obj":
            lines = path.read_text(errors="replace").splitlines()
            verts = np.array([line.split()[1:4] for line in lines if line.startswith("v ")], dtype=float)
        elif suffix == ".stl":
            data = path.read_bytes()
            n = int.from_bytes(data[80:84], "little") if len(data) >= 84 else -1
            if n >= 0 and len(data) == 84 + 50 * n:  # binary STL: 50-byte records after an 84-byte header
                record = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
                verts = np.frombuffer(data, dtype=record, offset=84)["v"].reshape(-1, 3).astype(float)
            else:
                lines = data.decode(errors="replace").splitlines()
                verts = np.array([ln.split()[1:4] for ln in lines if ln.strip().startswith("vertex")], dtype=float)
        else:
            raise SceneError(
                f"mesh file {path} has an unsupported type '{suffix}'", fix="use a .obj or .stl mesh file"
            )
    except ValueError as exc:
        raise SceneError(f"mesh file {path} is malformed: {exc}", fix="re-export it as .obj or .stl") from exc
    if verts.ndim != 2 or len(verts) < 4:
        raise SceneError(f"mesh file {path} has no usable vertices", fix="re-export it as a closed .obj or .stl mesh")
    _MESH_CACHE[key] = verts
    return verts


def mesh_extent(path: Path, scale: np.ndarray) -> np.ndarray:
    """Full x, y, z edges (m) of a mesh's bounding box after scaling by ``scale`` (the object's size)."""
    verts = mesh_vertices(path) * np.asarray(scale, dtype=float)
    return verts.max(axis=0) - verts.min(axis=0)
