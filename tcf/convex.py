"""Convex hull preparation shared by the collision checkers: validation, padding of degenerate sets, hull.

Pure numpy/scipy (no engine). Input and output vertices are in the shape's own frame (m).

Degenerate vertex sets get a tiny thickness instead of an error, because perception makes
them (a flat top surface, a segment of 1-3 points): the set is expressed in its principal
axes (eigenvectors of its scatter matrix) and, along every axis on which its extent is
below ``min_thickness``, replaced by two copies offset by +-``min_thickness``/2. A flat set
becomes a slab of thickness ``min_thickness`` centred on its plane, a segment a thin
square prism, a single point a cube of side ``min_thickness``. Distances to such a shape
are therefore at most ``min_thickness``/2 shorter than to the ideal flat set.

The hull is scipy's Qhull (triangulated facets); triangles are oriented counter-clockwise
seen from outside (outward normals), and only the hull's own vertices are kept. A caller that
already has the hull's triangles (perception keeps those of its own Qhull on the object model)
skips the Qhull: :func:`mesh_from_triangles` checks that they are the closed convex hull of the
vertices and :func:`hull_from_triangles` builds the hull anew when they are not.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from tcf.errors import CollisionError

log = logging.getLogger(__name__)


class InvalidShapeError(CollisionError):
    """The vertices given for a convex shape are unusable (not (N, 3), empty, NaN or inf)."""


@dataclass(frozen=True)
class HullMesh:
    """A closed convex triangle mesh in the shape's frame.

    Attributes:
        vertices: (K, 3) float64 hull vertices (m), C-contiguous.
        triangles: (F, 3) int64 indices into ``vertices``, counter-clockwise seen from outside.
        padded_axes: how many principal axes were padded to ``min_thickness`` (0 for a
            proper 3D set, 1 for a flat set, 2 for a segment, 3 for a point).
        source: (K,) int64 input row of each hull vertex; None when the set was padded (or unknown).
    """

    vertices: np.ndarray
    triangles: np.ndarray
    padded_axes: int = 0
    source: np.ndarray | None = None


def validate_vertices(vertices: object) -> np.ndarray:
    """``vertices`` as an (N, 3) float64 array of finite points, or an :class:`InvalidShapeError`."""
    try:
        v = np.asarray(vertices, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidShapeError(
            f"convex shape: vertices are not numeric ({exc})", "pass an (N, 3) array of points in metres"
        ) from None
    if v.ndim != 2 or v.shape[1] != 3:
        raise InvalidShapeError(
            f"convex shape: vertices must be an (N, 3) array, got shape {v.shape}",
            "pass an (N, 3) array of points in metres, in the shape's frame",
        )
    if v.shape[0] == 0:
        raise InvalidShapeError("convex shape: no vertices (an empty (0, 3) array)", "pass at least one point")
    if not np.isfinite(v).all():  # one reduction on the common path; the rows only for the message
        bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
        kinds = " and ".join(k for k, m in (("NaN", np.isnan(v).any()), ("inf", np.isinf(v).any())) if m)
        raise InvalidShapeError(
            f"convex shape: {len(bad)} of {len(v)} vertices contain {kinds} (rows {bad[:5].tolist()}"
            f"{', ...' if len(bad) > 5 else ''})",
            "drop non-finite points before building the hull (e.g. the NaN pixels of an organized cloud)",
        )
    return v


def pad_degenerate(v: np.ndarray, min_thickness: float) -> tuple[np.ndarray, int]:
    """Pad the principal axes of (N, 3) ``v`` whose extent is below ``min_thickness`` (m).

    Returns the (possibly larger) point set and the number of padded axes.
    """
    centred = v - v.mean(axis=0)
    # eigh of the 3x3 scatter matrix gives a full orthonormal basis even for 1 or 2 points.
    _, axes = np.linalg.eigh(centred.T @ centred)
    proj = centred @ axes
    extent = proj.max(axis=0) - proj.min(axis=0)
    padded = 0
    for k in range(3):
        if extent[k] < min_thickness:
            offset = (0.5 * min_thickness) * axes[:, k]
            v = np.concatenate([v + offset, v - offset])
            padded += 1
    return v, padded


def _qhull(v: np.ndarray) -> ConvexHull:
    try:
        return ConvexHull(v)
    except QhullError:
        # A nearly degenerate set that survived padding (extreme aspect ratio): joggling
        # perturbs the input by about 1e-11 relative and always gives a simplicial hull.
        try:
            return ConvexHull(v, qhull_options="QJ")
        except QhullError as exc:
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else "Qhull failed"
            raise InvalidShapeError(
                f"convex shape: Qhull cannot build the hull of {len(v)} points ({first})",
                "check the vertices' scale (metres) and that they are not all (nearly) identical",
            ) from None


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products of two (F, 3) arrays (np.cross costs ~5x more on arrays this small)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def outward_triangles(hull: ConvexHull) -> np.ndarray:
    """(F, 3) int64 triangles of a 3D scipy ``hull``, indexing ``hull.vertices`` (row k of the
    result's vertices is input point ``hull.vertices[k]``), counter-clockwise seen from outside.

    Qhull's simplices have arbitrary winding: those whose normal opposes their facet's outward
    normal (``hull.equations[:, :3]``) are flipped; the facet's normal, not the triangle's own,
    also orients the zero-area triangles Qhull's triangulation (``Qt``) can emit.
    """
    keep = hull.vertices
    simplices = hull.simplices
    points = hull.points
    remap = np.empty(len(points), dtype=np.int64)
    remap[keep] = np.arange(len(keep))
    tris = remap[simplices]
    a = points[simplices[:, 0]]
    inward = np.einsum("ij,ij->i", _cross_rows(points[simplices[:, 1]] - a, points[simplices[:, 2]] - a),
                       hull.equations[:, :3]) < 0.0
    tris[inward] = tris[inward][:, ::-1]
    return tris


def build_hull(vertices: object, min_thickness: float) -> HullMesh:
    """Validate ``vertices`` ((N, 3), m), pad degenerate sets and triangulate their convex hull."""
    v = validate_vertices(vertices)
    v, padded = pad_degenerate(v, min_thickness)
    if padded:
        log.debug("convex shape: padded %d degenerate axis/axes to %.3g m", padded, min_thickness)
    hull = _qhull(v)
    keep = hull.vertices
    return HullMesh(np.ascontiguousarray(v[keep]), outward_triangles(hull), padded,
                    None if padded else np.asarray(keep, dtype=np.int64))


def mesh_from_triangles(
    vertices: object, triangles: object, min_thickness: float, tol: float = 1e-9
) -> HullMesh | None:
    """``vertices`` ((K, 3), m, own frame) with known hull ``triangles`` ((F, 3) indices) as a
    :class:`HullMesh` without a Qhull, or None when they are not exactly a hull mesh.

    Accepted only when the triangles are the closed convex hull of all the vertices: every
    vertex is used, every directed edge appears once and its reverse once (a closed, consistently
    oriented surface), F = 2K - 4 (a sphere), no vertex lies more than ``tol`` (m) outside any
    triangle's plane (convex, outward), and :func:`pad_degenerate` would pad no axis. That is
    what :func:`build_hull` would return for these vertices up to the triangulation of coplanar
    facets. Triangles that no longer fit their vertices (a model whose vertices were moved, a
    stale mesh) give None, and the caller builds the hull anew. Non-finite or mis-shaped
    vertices raise :class:`InvalidShapeError`.
    """
    v = validate_vertices(vertices)
    tris = np.asarray(triangles)
    k = len(v)
    if k < 4 or tris.ndim != 2 or tris.shape[1] != 3 or len(tris) != 2 * k - 4:
        return None
    if not np.issubdtype(tris.dtype, np.integer):
        return None
    tris = np.ascontiguousarray(tris, dtype=np.int64)
    flat = tris.ravel()
    if flat.min() < 0 or flat.max() >= k or not np.bincount(flat, minlength=k).all():
        return None
    end = tris[:, [1, 2, 0]].ravel()
    forward, backward = np.sort(flat * k + end), np.sort(end * k + flat)
    if (forward[1:] == forward[:-1]).any() or not (forward == backward).all():
        return None
    # Corners as rows of coordinates, c[coordinate, corner, triangle] ((3, 3, F)): the products
    # below are then operations on contiguous rows, not on strided columns (~2x cheaper at F ~ 150).
    c = np.take(np.ascontiguousarray(v.T), tris.T, axis=1)
    e1, e2 = c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]  # (3, F)
    normals = e1[[1, 2, 0]] * e2[[2, 0, 1]] - e1[[2, 0, 1]] * e2[[1, 2, 0]]  # (3, F), |n| = twice the area
    offsets = (normals * c[:, 0]).sum(axis=0)
    # every vertex's height over every triangle's plane, times |n| ((K, F)), at its highest per
    # triangle; zero-area triangles pass
    if ((v @ normals).max(axis=0) > offsets + tol * np.sqrt((normals * normals).sum(axis=0))).any():
        return None
    # No padding: surely not, when the volume V and the bounding box's diagonal D give a width of at
    # least 4 V / (pi D^2) along every direction (V <= width x shadow area <= width x pi D^2 / 4);
    # otherwise pad_degenerate decides. 6 V = sum of a . (b - a) x (c - a) over outward triangles.
    # Every vertex is a corner (checked above): the box of the corners is the box of the vertices.
    rows = c.reshape(3, -1)
    span = rows.max(axis=1) - rows.min(axis=1)
    if 4.0 * offsets.sum() / 6.0 < np.pi * float(span @ span) * min_thickness and pad_degenerate(v, min_thickness)[1]:
        return None
    return HullMesh(np.ascontiguousarray(v), tris, 0, np.arange(k, dtype=np.int64))


def hull_from_triangles(vertices: object, triangles: object | None, min_thickness: float) -> HullMesh:
    """The hull of ``vertices`` ((N, 3), m, own frame), from ``triangles`` when they are its hull
    mesh (:func:`mesh_from_triangles`), else (or for None) built anew (:func:`build_hull`)."""
    if triangles is not None:
        mesh = mesh_from_triangles(vertices, triangles, min_thickness)
        if mesh is not None:
            return mesh
        log.debug("convex shape: the given triangles are not the hull of the %d vertices: hull rebuilt",
                  len(np.asarray(vertices)))
    return build_hull(vertices, min_thickness)


def remap_hull(mesh: HullMesh, vertices: object, min_thickness: float) -> HullMesh | None:
    """The hull of ``vertices`` from ``mesh``'s triangles, without a new Qhull, or None.

    ``vertices`` ((N, 3), m, in the new shape's frame) must be the image, row for row, of the
    input ``mesh`` was built from under an affine map with a positive determinant (a
    translation, a rotation, a positive scaling along some axes: the sides of an object
    eroded about its centre): such a map keeps which points are hull vertices and how the
    facets connect, and an outward triangle stays outward. None, when the caller must build
    the hull anew: ``mesh`` was padded or does not know its source rows, or the new set is
    degenerate (it would be padded) or has another number of rows than the mesh's source.
    """
    if mesh.padded_axes or mesh.source is None:
        return None
    v = validate_vertices(vertices)
    if len(v) <= int(mesh.source.max(initial=-1)):
        return None
    _, padded = pad_degenerate(v, min_thickness)
    if padded:
        return None
    return HullMesh(np.ascontiguousarray(v[mesh.source]), mesh.triangles, 0, mesh.source)


def hull_like(shape: object, vertices: object, min_thickness: float) -> HullMesh:
    """The hull of ``vertices`` ((N, 3), m, own frame), reusing ``shape``'s triangles where it can.

    ``shape`` is a checker's shape built from a :class:`HullMesh` (``vertices``, ``triangles``,
    ``source`` attributes) or None; ``vertices`` the rows it was built from under an affine map
    with a positive determinant (:func:`remap_hull`). Otherwise, or for a padded or degenerate
    set, the hull is built anew (:func:`build_hull`).
    """
    source = getattr(shape, "source", None)
    if source is not None:
        mesh = remap_hull(HullMesh(shape.vertices, shape.triangles, 0, source), vertices,  # type: ignore[attr-defined]
                          min_thickness)
        if mesh is not None:
            return mesh
    return build_hull(vertices, min_thickness)


# --- the same, many hulls at once -------------------------------------------------------------
# State generation builds two shapes per perceived object; one numpy call costs ~1-2 us whatever
# its size, and the checks above are ~30 of them per hull. The batched forms below make each
# check once over every hull (rows concatenated, a hull's blocks found again by reduceat) and
# give exactly the per-hull answers.


def _starts(sizes: np.ndarray) -> np.ndarray:
    """Start row of each block of a concatenation of blocks of ``sizes`` rows (int64)."""
    out = np.zeros(len(sizes), dtype=np.int64)
    np.cumsum(sizes[:-1], out=out[1:])
    return out


def _padded_index(starts: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """(N, max size) rows of block i of a concatenation, its last row repeated past its end."""
    return starts[:, None] + np.minimum(np.arange(int(sizes.max())), sizes[:, None] - 1)


_BLOCK_ELEMENTS = 1 << 15  # elements of one (hulls, vertices, triangles) height array: 256 KB (1 MB: ~30 % slower, fresh pages)


def _fits_planes(v: np.ndarray, normals: np.ndarray, thresholds: np.ndarray, kst: np.ndarray,
                 ks: np.ndarray, fst: np.ndarray, fs: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(len(rows),) bool: no vertex of hull ``rows[i]`` above any of its triangles' planes by more
    than the triangle's threshold (``normals`` (3, F) and ``thresholds`` (F,) of every triangle)."""
    ok = np.empty(len(rows), dtype=bool)
    start = 0
    while start < len(rows):  # a few hulls at a time: the (hulls, K, F) heights stay small
        stop = start + 1
        while stop < len(rows) and (stop + 1 - start) * ks[rows[start:stop + 1]].max() * fs[
                rows[start:stop + 1]].max() <= _BLOCK_ELEMENTS:
            stop += 1
        sel = rows[start:stop]
        kidx = _padded_index(kst[sel], ks[sel])  # a repeated vertex or triangle tests nothing new
        fidx = _padded_index(fst[sel], fs[sel])
        heights = v[kidx] @ normals[:, fidx].transpose(1, 0, 2)  # (hulls, K, F)
        ok[start:stop] = ~(heights.max(axis=1) > thresholds[fidx]).any(axis=1)
        start = stop
    return ok


def _thin_hulls(v: np.ndarray, offsets: np.ndarray, kst: np.ndarray, fst: np.ndarray,
                min_thickness: float) -> np.ndarray:
    """(N,) bool: the hulls :func:`pad_degenerate` must decide on (the volume bound of
    :func:`mesh_from_triangles` does not prove them at least ``min_thickness`` wide)."""
    span = np.maximum.reduceat(v, kst, axis=0) - np.minimum.reduceat(v, kst, axis=0)
    return 4.0 * np.add.reduceat(offsets, fst) / 6.0 < np.pi * (span * span).sum(axis=1) * min_thickness


def _triangle_planes(v: np.ndarray, tris: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normals (3, F) (length twice the area), offsets (F,) and thresholds ``offset + tol |n|``
    (F,) of the triangles (F, 3) (global row indices into the (R, 3) ``v``)."""
    c = np.take(np.ascontiguousarray(v.T), tris.T, axis=1)  # c[coordinate, corner, triangle]
    e1, e2 = c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]
    normals = e1[[1, 2, 0]] * e2[[2, 0, 1]] - e1[[2, 0, 1]] * e2[[1, 2, 0]]
    offsets = (normals * c[:, 0]).sum(axis=0)
    return normals, offsets, offsets + tol * np.sqrt((normals * normals).sum(axis=0))


def meshes_from_triangles(
    vertices: list, triangles: list, min_thickness: float, tol: float = 1e-9
) -> list[HullMesh | None]:
    """:func:`mesh_from_triangles` of every ``(vertices[i], triangles[i])`` pair (``triangles[i]``
    may be None: no mesh), the checks made for all pairs at once: the same meshes and Nones.

    Vertices (K_i, 3) in metres, each in its own frame; raises :class:`InvalidShapeError` for
    mis-shaped or non-finite vertices, as the single form does.
    """
    out: list[HullMesh | None] = [None] * len(vertices)
    vs, ts, idx = [], [], []
    for i, (vv, tt) in enumerate(zip(vertices, triangles)):
        v = np.asarray(vv, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 3 or not len(v):
            validate_vertices(v)  # raises the single form's error
        if tt is None:
            continue
        t = np.asarray(tt)
        if len(v) < 4 or t.ndim != 2 or t.shape[1] != 3 or len(t) != 2 * len(v) - 4 or not np.issubdtype(
                t.dtype, np.integer):
            continue
        vs.append(v)
        ts.append(np.ascontiguousarray(t, dtype=np.int64))
        idx.append(i)
    if not idx:
        for v in vertices:
            validate_vertices(v)
        return out
    v = np.concatenate(vs)
    if not np.isfinite(v).all():
        for vv in vertices:
            validate_vertices(vv)  # raises for the first bad one
    ks = np.array([len(x) for x in vs], dtype=np.int64)
    fs = np.array([len(x) for x in ts], dtype=np.int64)
    kst, fst = _starts(ks), _starts(fs)
    local = np.concatenate(ts)
    ok = (np.minimum.reduceat(local.min(axis=1), fst) >= 0) & (np.maximum.reduceat(local.max(axis=1), fst) < ks)
    if not ok.all():  # indices out of range: no mesh; the others are checked without them
        keep = np.flatnonzero(ok).tolist()
        sub = meshes_from_triangles([vs[j] for j in keep], [ts[j] for j in keep], min_thickness, tol)
        for j, mesh in zip(keep, sub):
            out[idx[j]] = mesh
        return out
    tris = local + np.repeat(kst, fs)[:, None]  # global rows
    flat = tris.ravel()
    r = len(v)
    ok &= np.minimum.reduceat(np.bincount(flat, minlength=r), kst) > 0  # every vertex used
    # Directed edges as keys start * R + end: a hull's keys form one block of the sorted keys
    # (its rows are consecutive), in hull order, 3 F_i long, forward and backward alike.
    end = tris[:, [1, 2, 0]].ravel()
    forward, backward = np.sort(flat * r + end), np.sort(end * r + flat)
    bad = forward != backward
    bad[1:] |= forward[1:] == forward[:-1]  # equal neighbours lie in one block: a repeated edge
    ok &= ~np.logical_or.reduceat(bad, 3 * fst)
    normals, offsets, thresholds = _triangle_planes(v, tris, tol)
    rows = np.flatnonzero(ok)
    ok[rows] = _fits_planes(v, normals, thresholds, kst, ks, fst, fs, rows)
    thin = _thin_hulls(v, offsets, kst, fst, min_thickness)
    for j in np.flatnonzero(ok).tolist():
        if thin[j] and pad_degenerate(vs[j], min_thickness)[1]:
            continue
        out[idx[j]] = HullMesh(np.ascontiguousarray(vs[j]), ts[j], 0, np.arange(ks[j], dtype=np.int64))
    return out


def hulls_from_triangles(vertices: list, triangles: list, min_thickness: float) -> list[HullMesh]:
    """:func:`hull_from_triangles` of every pair: the triangles' meshes checked at once
    (:func:`meshes_from_triangles`), a hull built anew where they are refused or None."""
    meshes = meshes_from_triangles(vertices, triangles, min_thickness)
    return [m if m is not None else build_hull(v, min_thickness) for m, v in zip(meshes, vertices)]


def hulls_like(shapes: list, vertices: list, min_thickness: float) -> list[HullMesh]:
    """:func:`hull_like` of every ``(shapes[i], vertices[i])`` pair, the checks made at once.

    The degenerate-set test of :func:`remap_hull` goes first through the volume bound of
    :func:`mesh_from_triangles`, on the shape's triangles over the new vertices (still a closed
    outward mesh under the positive-determinant map :func:`remap_hull` requires): a hull it
    proves wide enough is surely not padded; :func:`pad_degenerate` decides the others. The
    same meshes as one :func:`hull_like` per pair.
    """
    out: list[HullMesh | None] = [None] * len(vertices)
    full, vs, srcs, ts, idx = [], [], [], [], []
    for i, (shape, vv) in enumerate(zip(shapes, vertices)):
        v = np.asarray(vv, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 3 or not len(v):
            validate_vertices(v)
        source = getattr(shape, "source", None)
        if source is None or len(v) <= int(source.max(initial=-1)):
            continue
        full.append(v)
        vs.append(v[source])
        srcs.append(source)
        ts.append(shape.triangles)  # type: ignore[attr-defined]
        idx.append(i)
    if idx:
        v = np.concatenate(vs)
        if not np.isfinite(v).all():
            for vv in vertices:
                validate_vertices(vv)
        ks = np.array([len(x) for x in vs], dtype=np.int64)
        fs = np.array([len(x) for x in ts], dtype=np.int64)
        kst, fst = _starts(ks), _starts(fs)
        _, offsets, _ = _triangle_planes(v, np.concatenate(ts) + np.repeat(kst, fs)[:, None], 0.0)
        thin = _thin_hulls(v, offsets, kst, fst, min_thickness)
        for j, i in enumerate(idx):
            if thin[j] and pad_degenerate(full[j], min_thickness)[1]:  # remap_hull tests every input row
                continue
            out[i] = HullMesh(np.ascontiguousarray(vs[j]), ts[j], 0, srcs[j])
    return [m if m is not None else build_hull(v, min_thickness) for m, v in zip(out, vertices)]


# --- the checkers' shape constructors -------------------------------------------------------------


class HullShapes:
    """The shape constructors of a collision checker whose shapes are built from a :class:`HullMesh`.

    A checker mixes this in and names its shape class ``shape_type`` (called as
    ``shape_type(vertices, triangles, source)``) and has ``cfg.min_thickness`` (m). Every method
    takes vertices in the shape's own frame (m); the coal and fcl plugins differ only in the
    engine object their shape class wraps around the same mesh.
    """

    shape_type: type
    cfg: object

    def _shape(self, mesh: HullMesh) -> object:
        return self.shape_type(mesh.vertices, mesh.triangles, mesh.source)

    def convex(self, vertices: np.ndarray) -> object:
        """The convex hull of (N, 3) ``vertices`` (m, own frame) as a collision object.

        Fewer than 4 points and flat or collinear sets are padded to ``cfg.min_thickness``
        (:func:`pad_degenerate`); non-finite or mis-shaped input raises InvalidShapeError.
        """
        return self._shape(build_hull(vertices, self.cfg.min_thickness))  # type: ignore[attr-defined]

    def convex_mesh(self, vertices: np.ndarray, triangles: np.ndarray | None) -> object:
        """The convex hull of (N, 3) ``vertices`` (m, own frame) whose (F, 3) outward ``triangles``
        are already known (perception's own Qhull, ``ObjectModel.hull_triangles``).

        The same polytope as :meth:`convex` without its Qhull when the triangles are the closed
        convex hull of all the vertices (:func:`mesh_from_triangles`); otherwise, or for None,
        the hull is built anew by :meth:`convex`.
        """
        return self._shape(hull_from_triangles(vertices, triangles, self.cfg.min_thickness))  # type: ignore[attr-defined]

    def convex_like(self, shape: object, vertices: np.ndarray) -> object:
        """The convex hull of (N, 3) ``vertices`` (m, own frame), reusing ``shape``'s triangles.

        ``vertices`` must be the rows ``shape`` was built from (by :meth:`convex`) moved by one
        affine map with a positive determinant (e.g. sides eroded about the centre); the hull
        is then the same polytope as ``convex(vertices)`` would triangulate anew, without its
        Qhull (:func:`remap_hull`). Falls back to :meth:`convex` when the mesh cannot be reused
        (a padded or degenerate set, or a shape of another checker): :func:`hull_like`.
        """
        own = shape if isinstance(shape, self.shape_type) else None
        return self._shape(hull_like(own, vertices, self.cfg.min_thickness))  # type: ignore[attr-defined]

    def convex_meshes(self, vertices: list[np.ndarray], triangles: list[np.ndarray | None]) -> list[object]:
        """:meth:`convex_mesh` of every ``(vertices[i], triangles[i])`` pair (m, own frames), the
        meshes checked all at once (:func:`hulls_from_triangles`): the same shapes."""
        return [self._shape(m) for m in hulls_from_triangles(vertices, triangles, self.cfg.min_thickness)]  # type: ignore[attr-defined]

    def convex_like_many(self, shapes: list[object], vertices: list[np.ndarray]) -> list[object]:
        """:meth:`convex_like` of every ``(shapes[i], vertices[i])`` pair (m, own frames), checked
        all at once (:func:`hulls_like`): the same shapes."""
        own = [s if isinstance(s, self.shape_type) else None for s in shapes]
        return [self._shape(m) for m in hulls_like(own, vertices, self.cfg.min_thickness)]  # type: ignore[attr-defined]
