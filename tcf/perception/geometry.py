"""Small vectorised geometry helpers shared by tabletop extraction and modelling.

All functions work on numpy arrays in one (unnamed) frame, metres; none of them knows a
backend. 2D coordinates are in a plane's own basis (:func:`plane_basis`).
"""

from __future__ import annotations

import numpy as np

# Two measured traps on tall (N, 3) arrays, and the forms used instead:
# - numpy reduces along axis 0 with a strided inner loop, ~10x slower than one reduction per
#   column (column_min / column_max / column_mean);
# - OpenBLAS threads its products of 10^5-row arrays, and next to open3d's spinning OpenMP
#   threads on 2 cores that oversubscription took the tabletop step from 50 to 180 ms
#   (median). Elementwise multiply-adds run in the calling thread: 0.6 ms for 250k points, steady
#   (einsum, also BLAS-free, took 1.6 ms: its (N, 3) loops are short and strided).
def dot_rows(points: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """``points @ vectors.T`` without BLAS: (N,) for one (3,) vector, (N, K) for (K, 3) vectors (stored column by
    column)."""
    pts = np.asarray(points)
    vectors = np.asarray(vectors, dtype=pts.dtype)
    if vectors.ndim == 1:
        out = pts[:, 0] * vectors[0]
        for j in range(1, pts.shape[1]):
            out += pts[:, j] * vectors[j]
        return out
    # Column-major storage (the (N, K) view of a (K, N) array): each product is written, and later read per
    # column (the table's 2D coordinates), as contiguous memory.
    out = np.empty((len(vectors), len(pts)), dtype=np.result_type(pts, vectors)).T
    for k, v in enumerate(vectors):
        out[:, k] = dot_rows(pts, v)
    return out


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.cross`` of 3-vectors (the last axis; (3,) or (N, 3) each, broadcast): the same products and differences,
    without ``np.cross``'s axis bookkeeping (~10 us a call: RANSAC takes one per batch of hypotheses)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(np.shape(a), np.shape(b)), dtype=np.result_type(a, b))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def column_mean(a: np.ndarray) -> np.ndarray:
    """Mean of the rows of a 2D float array."""
    return np.array([a[:, j].mean() for j in range(a.shape[1])])


def column_min(a: np.ndarray) -> np.ndarray:
    """Per-column minimum of a 2D array."""
    return np.array([a[:, j].min() for j in range(a.shape[1])])


def column_max(a: np.ndarray) -> np.ndarray:
    """Per-column maximum of a 2D array."""
    return np.array([a[:, j].max() for j in range(a.shape[1])])


def plane_basis(normal: np.ndarray) -> np.ndarray:
    """(2, 3) orthonormal in-plane axes ``u, v`` with ``u x v = normal``.

    ``u`` is the frame's x axis projected onto the plane (the y axis when the plane is nearly
    perpendicular to x), so the basis depends only on the normal: for a z-up table in ``world``
    ``u`` = +x (away from the robot base) and ``v`` = +y.
    """
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = ref - (ref @ n) * n
    u /= np.linalg.norm(u)
    return np.stack([u, cross3(n, u)])


def fit_plane_lsq(points: np.ndarray) -> np.ndarray:
    """Total-least-squares plane ``(a, b, c, d)`` (unit normal, any sign) of (N, 3) points, N >= 3."""
    centroid = column_mean(points)
    # Covariance as E[p p^T] - c c^T: no (N, 3) centred copy; float64 keeps mm noise exact at
    # metre coordinates. The smallest eigenvalue's vector is the normal.
    _, vecs = np.linalg.eigh(np.einsum("ij,ik->jk", points, points) / len(points) - np.outer(centroid, centroid))
    n = vecs[:, 0]
    return np.append(n, -n @ centroid)


def principal_axes(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """PCA of (N, 3) points: (3,) variances (descending) and (3, 3) axes as rows, first = largest."""
    x = points - column_mean(points)
    vals, vecs = np.linalg.eigh(x.T @ x / max(len(points), 1))
    return vals[::-1], vecs[:, ::-1].T


def ransac_plane(
    points: np.ndarray,
    threshold: float,
    iterations: int = 1000,
    sample_size: int = 3,
    seed: int = 0,
    probability: float = 0.99999999,
) -> tuple[np.ndarray, np.ndarray]:
    """RANSAC plane of (N, 3) points: coefficients ``(a, b, c, d)`` (unit normal) and the inlier mask.

    The algorithm of open3d's ``segment_plane`` / PCL's ``SACSegmentation`` (hypotheses from
    ``sample_size`` random points, score = inliers within ``threshold``, at most ``iterations``
    hypotheses, stop early once ``probability`` says a better plane is unlikely), but
    deterministic: the hypotheses come from ``numpy.random.default_rng(seed)`` and are scored
    in fixed batches, one matrix product per batch. open3d's version, even after
    ``open3d.utility.random.seed``, races on the early stop between its OpenMP threads (3 % of
    runs on a 2.4k-point segment gave another plane), and without the early stop it needs
    290 ms for a 45k-point table; this one needs ~5 ms.

    Returns zeros and an all-False mask when no hypothesis spans a plane.
    """
    pts = np.asarray(points, dtype=np.float64)
    n = len(pts)
    best = np.zeros(4)
    best_mask = np.zeros(n, dtype=bool)
    if n < max(sample_size, 3):
        return best, best_mask
    rng = np.random.default_rng(np.random.SeedSequence(int(seed) % 2**63))
    # Scoring only: float32 halves the memory traffic (1e-7 m at 1 m), and the (3, N) layout makes every
    # hypothesis one contiguous row of a (batch, N) distance array: three broadcast multiply-adds in the
    # calling thread (no BLAS threads) and a count along rows, ~3x faster than einsum's (N, batch) + sum(axis=0).
    scored = np.ascontiguousarray(pts.T, dtype=np.float32)
    max_batch = int(np.clip(4_000_000 // n, 8, 64))  # bounds the (N, batch) distance matrix
    batch = min(16, max_batch)  # a dominant plane stops after ~20 hypotheses: start small
    best_count, done, bound = 0, 0, iterations
    while done < min(iterations, bound):
        size = min(batch, iterations - done)
        batch = min(2 * batch, max_batch)
        sample = pts[rng.integers(0, n, size=(size, sample_size))]  # (size, k, 3)
        if sample_size == 3:
            normals = cross3(sample[:, 1] - sample[:, 0], sample[:, 2] - sample[:, 0])
        else:  # least-squares plane of each sample: smallest eigenvector of its covariance
            centred = sample - sample.mean(axis=1, keepdims=True)
            normals = np.linalg.eigh(np.einsum("bki,bkj->bij", centred, centred))[1][:, :, 0]
        norms = np.linalg.norm(normals, axis=1)
        ok = norms > 1e-12  # repeated or collinear samples span no plane
        done += size
        if not ok.any():
            continue
        normals = normals[ok] / norms[ok, None]
        offsets = -np.einsum("bi,bi->b", normals, sample[ok].mean(axis=1))
        counts = _inlier_counts(scored, normals.astype(np.float32), offsets.astype(np.float32), threshold)
        k = int(np.argmax(counts))  # first maximum: ties go to the earlier hypothesis
        if counts[k] > best_count:
            best_count = int(counts[k])
            best = np.append(normals[k], offsets[k])
            ratio = best_count / n
            # Hypotheses needed to draw one all-inlier sample with `probability` (as open3d).
            miss = 1.0 - ratio**sample_size
            bound = done if miss <= 0.0 else int(np.ceil(np.log(1.0 - probability) / np.log(miss)))
    if best_count:
        best_mask = np.abs(dot_rows(pts, best[:3]) + best[3]) <= threshold
    return best, best_mask


# _inlier_counts works on this many float32 distances at a time: its three (rows, N) buffers stay in the cache
# (a (64, 40k) batch as one array went to main memory and back for each of its six passes: ~3x slower).
_INLIER_BLOCK = 1 << 18


def _inlier_counts(coords: np.ndarray, normals: np.ndarray, offsets: np.ndarray, threshold: float) -> np.ndarray:
    """(B,) points within ``threshold`` (m) of each plane ``normals[b] . x + offsets[b] = 0``; ``coords`` (3, N).

    The distances are the same float32 products and sums whatever the block size (one row per hypothesis).
    """
    n, count = coords.shape[1], len(normals)
    rows = int(np.clip(_INLIER_BLOCK // max(n, 1), 1, max(count, 1)))
    dist = np.empty((rows, n), dtype=np.float32)
    term = np.empty((rows, n), dtype=np.float32)
    near = np.empty((rows, n), dtype=bool)
    out = np.empty(count, dtype=np.intp)
    for a in range(0, count, rows):
        b = min(a + rows, count)
        d, t, m = dist[: b - a], term[: b - a], near[: b - a]
        np.multiply(normals[a:b, 0:1], coords[0], out=d)
        np.multiply(normals[a:b, 1:2], coords[1], out=t)
        d += t
        np.multiply(normals[a:b, 2:3], coords[2], out=t)
        d += t
        d += offsets[a:b, None]
        np.abs(d, out=d)
        np.less_equal(d, threshold, out=m)
        out[a:b] = np.count_nonzero(m, axis=1)
    return out


def points_in_convex_polygon(points2d: np.ndarray, vertices: np.ndarray, tol: float = 0.0) -> np.ndarray:
    """(N,) bool: points inside (or within ``tol`` of) the convex polygon with CCW ``vertices`` (K, 2).

    A point is inside when it is on the left of every edge (the polygon's half-planes); one
    vectorised pass per edge keeps memory at O(N).
    """
    inside = np.ones(len(points2d), dtype=bool)
    x, y = points2d[:, 0], points2d[:, 1]
    nxt = np.roll(vertices, -1, axis=0)
    for (ax, ay), (bx, by) in zip(vertices, nxt):
        ex, ey = bx - ax, by - ay
        length = np.hypot(ex, ey)
        if length == 0.0:
            continue
        # cross(edge, p - a) / |edge| is the signed distance to the edge's line (left > 0).
        inside &= (ex * (y - ay) - ey * (x - ax)) >= -tol * length
    return inside


def convex_hull_2d(points2d: np.ndarray) -> np.ndarray:
    """(K, 2) vertices of the 2D convex hull of (N, 2) points, counter-clockwise.

    Raises:
        QhullError, ValueError: fewer than 3 points, or all points collinear.
    """
    pts = np.asarray(points2d, float)
    if len(pts) < 3:
        raise ValueError(f"a 2D convex hull needs 3 points, got {len(pts)}")
    from scipy.spatial import ConvexHull  # SciPy on first use: plane_basis is on every command's start-up path

    return pts[ConvexHull(pts).vertices]  # scipy orders 2D hull vertices counter-clockwise


def convex_hull_3d(points: np.ndarray, triangles: bool = False) -> np.ndarray | tuple[np.ndarray, np.ndarray | None]:
    """(K, 3) vertices of the 3D convex hull of (N, 3) points, N >= 4.

    Flat inputs (all points coplanar) are joggled (Qhull ``QJ``) rather than rejected: the
    vertices are then the input points on the flat hull's border.

    With ``triangles``: the vertices and the hull's (F, 3) int64 triangles indexing them,
    counter-clockwise seen from outside (:func:`tcf.convex.outward_triangles`), from the same
    Qhull; None for a joggled input (its triangles are those of the perturbed points).
    """
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points)
    except QhullError:
        vertices = points[ConvexHull(points, qhull_options="QJ").vertices]
        return (vertices, None) if triangles else vertices
    if not triangles:
        return points[hull.vertices]
    from tcf.convex import outward_triangles

    return points[hull.vertices], outward_triangles(hull)


def largest_patch_hull(
    points2d: np.ndarray, cell: float, max_cells: int = 4_000_000, join_fraction: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The largest connected patch of 2D points and its convex hull.

    Points are binned on a grid of ``cell`` (m; grown when the grid would exceed ``max_cells``);
    the patch is the largest 8-connected set of occupied cells, "largest" counting points,
    ties to the lowest component id (deterministic). With ``join_fraction`` > 0 every other
    patch of at least that share of the largest one's points joins it (a table cut in pieces
    by a pile of objects and their shadows is one table; a robot base or a bin rim at table
    height is a small patch and stays out).

    Returns:
        (N,) bool: the points of the patch; (K, 2) their convex hull, counter-clockwise.

    The hull is exact but Qhull sees only the points near the patch's border: a point whose
    cell has its four diagonal neighbour cells occupied lies in the quadrilateral of any four
    points taken one from each of those cells (a separating line would have to miss the
    neighbour in its quadrant), so it is not a hull vertex. A 230k-point table: 6 ms instead of 30.

    Raises:
        QhullError, ValueError: the patch has fewer than 3 points or they are collinear.
    """
    from scipy import ndimage

    lo = column_min(points2d)
    span = column_max(points2d) - lo
    cell = max(float(cell), float(np.sqrt(np.prod(span + cell) / max_cells)))
    shape = (int(span[0] / cell) + 1, int(span[1] / cell) + 1)
    # Flat cell index per point; truncation is floor here (offsets are >= 0). Flat indexing
    # (np.take) is several times faster than 2D fancy indexing on 10^5 points.
    cell_of = (((points2d[:, 0] - lo[0]) / cell).astype(np.intp) * shape[1]
               + ((points2d[:, 1] - lo[1]) / cell).astype(np.intp))
    # Per cell: its point count, then patch and border flags, each read back per point by one gather (the per-point
    # passes are the cost on 10^5 table points; the grid has a few thousand cells).
    per_cell = np.bincount(cell_of, minlength=shape[0] * shape[1])
    occupied = per_cell > 0
    components, count = ndimage.label(occupied.reshape(shape), structure=np.ones((3, 3), dtype=bool))
    if count > 1:
        sizes = np.bincount(components.ravel(), weights=per_cell, minlength=count + 1)  # points per component
        sizes[0] = 0
        best = int(np.argmax(sizes))
        keep = np.flatnonzero(sizes >= max(join_fraction, 1e-12) * sizes[best]) if join_fraction > 0 else [best]
        keep_mask = np.zeros(count + 1, dtype=bool)
        keep_mask[keep] = True
        keep_mask[0] = False
        patch = keep_mask[components]
        in_patch = np.take(patch.ravel(), cell_of)
    else:
        in_patch = np.ones(len(points2d), dtype=bool)
        patch = occupied.reshape(shape)
    pad = np.pad(patch, 1)
    interior = pad[:-2, :-2] & pad[2:, 2:] & pad[:-2, 2:] & pad[2:, :-2]
    border = np.take((patch & ~interior).ravel(), cell_of)
    # Column by column: the points may be held column-major (the (N, 2) view of a (2, N) array).
    candidates = np.column_stack([np.compress(border, points2d[:, j]) for j in range(2)])
    return in_patch, convex_hull_2d(candidates[_maybe_hull_vertices(candidates)])


# A point this far (m) inside the extreme points' octagon is dropped before Qhull; nearer ones go on (rounding).
_OCTAGON_MARGIN = 1e-9


def _maybe_hull_vertices(points2d: np.ndarray) -> np.ndarray:
    """(N,) bool: the points that can be vertices of the 2D convex hull (m, any 2D frame).

    Akl-Toussaint: the extreme points along x, y, x + y and x - y (both ways) are hull vertices in
    counter-clockwise order; a point strictly inside their octagon is inside the hull, so not a vertex.
    The octagon's corners stay, so the hull of what is kept is the hull of all points (a table's border
    cells: ~5x fewer points for Qhull).
    """
    keep = np.ones(len(points2d), dtype=bool)
    if len(points2d) < 9:
        return keep
    x, y = points2d[:, 0], points2d[:, 1]
    plus, minus = x + y, x - y
    corners = points2d[[int(np.argmin(y)), int(np.argmax(minus)), int(np.argmax(x)), int(np.argmax(plus)),
                        int(np.argmax(y)), int(np.argmin(minus)), int(np.argmin(x)), int(np.argmin(plus))]]
    inside = np.ones(len(points2d), dtype=bool)
    edges = 0
    for (ax, ay), (bx, by) in zip(corners, np.roll(corners, -1, axis=0)):
        ex, ey = bx - ax, by - ay
        length = np.hypot(ex, ey)
        if length == 0.0:  # two directions share an extreme point
            continue
        edges += 1
        inside &= (ex * (y - ay) - ey * (x - ax)) > _OCTAGON_MARGIN * length
    return keep if edges < 3 else ~inside


# voxel_centroids' cube -> slot table (int32) is used up to this many cubes in the points' bounding box: a
# 640x480 tabletop frame at 5 mm spans ~2.5 M (10 MB of table); beyond it np.unique sorts the keys.
_DENSE_VOXEL_CELLS = 16_000_000


def voxel_centroids(points: np.ndarray, voxel: float) -> np.ndarray:
    """(M, 3) centroids of the (N, 3) points (m) in each occupied ``voxel``-sized cube, cubes anchored at the
    points' minimum corner, in the order of their linear cube index (deterministic)."""
    pts = np.asarray(points, dtype=np.float64)
    lo = column_min(pts)
    # One column at a time (no (N, 3) temporaries), each floored in place: the same keys.
    floored = []
    for j in range(3):
        column = np.subtract(pts[:, j], lo[j])
        column /= voxel
        floored.append(np.floor(column, out=column))
    dims = [int(c.max()) + 1 for c in floored]
    cells = dims[0] * dims[1] * dims[2]
    # int32 keys when the grid fits the dense table below (fewer bytes per pass), int64 otherwise.
    kind = np.int32 if cells <= _DENSE_VOXEL_CELLS else np.int64
    keys = [c.astype(kind) for c in floored]
    linear = keys[0] * kind(dims[1])
    linear += keys[1]
    linear *= kind(dims[2])
    linear += keys[2]
    if cells <= _DENSE_VOXEL_CELLS:
        # np.unique's argsort of 250k int64 keys was most of this step: sorted int32 keys give the occupied cubes
        # in the same (ascending) order, and a cube -> slot table (allocated, only the occupied cells written)
        # gives every point's slot. The same slots, so the same centroids: 10 -> 6.5 ms on a frame's 250k
        # points (5.5 ms when they are held column by column, as the tabletop holds them).
        ordered = np.sort(linear)
        occupied = ordered[np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])]
        slot = np.empty(cells, dtype=np.int32)
        slot[occupied] = np.arange(len(occupied))
        inverse = slot[linear]
        counts = np.bincount(inverse, minlength=len(occupied))
    else:
        _, inverse, counts = np.unique(linear, return_inverse=True, return_counts=True)
        inverse = inverse.reshape(-1)
    sums = np.stack([np.bincount(inverse, pts[:, j], len(counts)) for j in range(3)], axis=1)
    return sums / counts[:, None]


def voxel_representatives(points: np.ndarray, voxel: float) -> tuple[np.ndarray, np.ndarray]:
    """One representative per ``voxel``-sized cube: (R,) indices of the representatives (the
    first point of each voxel in input order) and (N,) the representative slot of every point."""
    keys = np.floor((points - column_min(points)) / voxel).astype(np.int64)
    dims = column_max(keys) + 1
    linear = (keys[:, 0] * dims[1] + keys[:, 1]) * dims[2] + keys[:, 2]
    _, first, inverse = np.unique(linear, return_index=True, return_inverse=True)
    return first, inverse.reshape(-1)
