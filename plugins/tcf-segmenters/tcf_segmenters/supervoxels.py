"""VCCS supervoxels (Papon et al., CVPR 2013), vectorised on numpy/scipy (open3d optional).

Why hand-written: the thesis (Sec. 4.3.2) takes VCCS and LCCP from PCL; no library
available here provides them (open3d has no supervoxels, python-pcl is unmaintained and
does not build for Python 3.11), so they are written on numpy arrays, with scipy's sparse
matrices and k-d tree. Every step is a handful of array passes over voxels or adjacency
edges, no Python loop over points or voxels.

Frames and units: metres in the cloud's frame (``world``); ``up`` is the table's unit
normal pointing to the objects.

1. Voxelize at ``voxel_resolution``; a voxel is the centroid and mean colour of its points.
   The voxel adjacency graph is the 26-neighbourhood of occupied voxels.
2. Voxel normals. PCL fits a plane to the centroids of the voxel, its neighbours and their
   neighbours. Here (``normal_method="moments"``) the plane is fitted to the *raw points*
   of the voxel's 3x3x3 block: per-voxel point moments summed over the block by one sparse
   product, then a batched 3x3 eigen-decomposition -- a tighter support (+-1.5 voxels) that
   keeps the 1-2 cm strips of a stack's lower box, at the cost of one voxel of smoothing.
   ``normal_method="open3d"`` uses open3d's ``estimate_normals`` (hybrid radius/max-nn) on
   the voxel centroids instead. Normals are flipped towards ``up``; the clustering uses
   ``|n1 . n2|``, so the sign does not matter there.
3. Seeds: one per occupied cell of a ``seed_resolution`` grid, the voxel nearest the cell
   centre; seeds with too few voxels within half a seed cell are dropped (PCL's rule: more
   than 1/20 of the voxels that fit in a planar slice of that ball).
4. Flow-constrained clustering with the distance
   ``D = sqrt(w_c Dc^2 + w_s Ds^2 / (3 R_seed^2) + w_n Dn^2)`` (Ds spatial, Dn = 1 - |cos|
   of the normals, Dc the RGB distance with channels in [0, 1]). PCL expands every
   supervoxel breadth-first, one ring of adjacent voxels per step, a voxel going to the
   supervoxel of smallest D, centres updated after each step, for ``1.8 R_seed / R_voxel``
   steps. Here each step is one vectorised sweep: every voxel takes, among its current
   supervoxel and those of its 26 neighbours, the one of smallest D -- labels flow only
   through adjacent voxels, as in PCL -- then the centres (mean xyz, sign-aligned mean
   normal, mean colour) are recomputed. Departures from PCL: all supervoxels move at once
   (PCL grows them one after the other within a step, so earlier ones win ties; here ties
   go to the lower supervoxel id), and a voxel may be re-assigned among the supervoxels
   around it at every step (a k-means refinement restricted to adjacent labels) instead of
   keeping the distance stored when it was taken.
5. Supervoxel adjacency: two supervoxels are adjacent when two of their voxels are.
   Supervoxel centroid and normal: the mean of its voxel centroids and the normalised,
   sign-aligned mean of its voxel normals (PCL's ``updateCentroid``).
6. Normal orientation towards the sensor (:func:`orient_supervoxel_normals`): PCL flips
   normals towards the camera-frame origin; our cloud is in ``world`` with no sensor
   origin, so it is the configured ``viewpoint`` or, by default, estimated from the scene.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.spatial import cKDTree

from tcf_segmenters.voxelgrid import VoxelGrid, column_max, column_min, voxelize

#: Near-vertical normals (|n . up| below this, i.e. within 30 deg of the table) need the sensor side.
_VERTICAL_COS = 0.5
#: Column test: offsets (m) behind / in front of a face voxel, and how much higher (m) a cover must be.
_COLUMN_OFFSETS = (0.01, 0.015)
_COLUMN_MIN_HEIGHT = 0.01
#: A supervoxel's summed column votes (voxels x offsets) of this size give it full weight in the sensor fit.
_VOTE_FULL = 6.0
#: Candidate horizontal sensor distances from the scene centre (m) and directions (deg step).
_SENSOR_DISTANCES = (0.25, 0.4, 0.6, 0.9, 1.4, 2.2, 4.0)
_SENSOR_ANGLE_STEP = 5.0
#: Faces seen this edge-on (|cos| of the angle to the fitted sensor) keep their own vote.
_EDGE_ON_COS = 0.05

NORMAL_METHODS = ("moments", "open3d")


@dataclass
class Supervoxels:
    """The VCCS result.

    Attributes:
        grid: the voxel grid (``grid.point_voxel`` maps input points to voxels).
        voxel_normal: (V, 3) unit voxel normals, flipped towards ``up``.
        voxel_label: (V,) int64 supervoxel of each voxel, -1 if no seed reached it.
        centroid: (S, 3) supervoxel centroids (mean of their voxel centroids, m).
        normal: (S, 3) unit supervoxel normals, flipped towards the sensor's side.
        color: (S, 3) mean colour, channels in [0, 1].
        size: (S,) number of voxels.
        edges: (A, 2) int64 adjacent supervoxel pairs, ``edges[:, 0] < edges[:, 1]``, unique, sorted.
        sensor: (3,) the sensor position the normals were flipped towards: the configured
            viewpoint, or the fitted horizontal position on the plane of the scene centroid (m).
    """

    grid: VoxelGrid
    voxel_normal: np.ndarray
    voxel_label: np.ndarray
    centroid: np.ndarray
    normal: np.ndarray
    color: np.ndarray
    size: np.ndarray
    edges: np.ndarray
    sensor: np.ndarray

    def __len__(self) -> int:
        return len(self.size)

    @property
    def point_label(self) -> np.ndarray:
        """(N,) supervoxel of every input point (-1: unassigned)."""
        return self.voxel_label[self.grid.point_voxel]


# --- voxel graph and normals -----------------------------------------------------------------------


def neighbour_table(neighbours: np.ndarray) -> np.ndarray:
    """(V, 27) int64: column 0 the voxel itself, then its 26 neighbours (-1: unoccupied)."""
    return np.hstack([np.arange(len(neighbours), dtype=np.int64)[:, None], neighbours])


def block_matrix(num: int, edges: np.ndarray) -> csr_matrix:
    """Sparse (num, num) 0/1 matrix of the 26-neighbourhood plus the diagonal (the 3x3x3 block)."""
    rows = np.concatenate([edges[:, 0], edges[:, 1], np.arange(num)])
    cols = np.concatenate([edges[:, 1], edges[:, 0], np.arange(num)])
    return coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(num, num)).tocsr()


def _orient_up(n: np.ndarray, up: np.ndarray) -> np.ndarray:
    return n * np.where(n @ up < 0.0, -1.0, 1.0)[:, None]


def moment_normals(grid: VoxelGrid, xyz: np.ndarray, block: csr_matrix, up: np.ndarray) -> np.ndarray:
    """(V, 3) unit normals: plane fit (PCA) to the raw points of each voxel's 3x3x3 block.

    The count, sum and second moments of every voxel's points are summed over the block by
    one sparse product; float64 moments about the cloud's corner are exact enough here
    (coordinates < 1 m, point spreads > 0.1 mm). Flipped to ``n . up >= 0``.
    """
    num, pv = len(grid), grid.point_voxel
    p = xyz - column_min(xyz)
    cols = [np.ones(len(p)), p[:, 0], p[:, 1], p[:, 2]]
    pairs = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]
    cols += [p[:, a] * p[:, b] for a, b in pairs]
    moments = np.stack([np.bincount(pv, c, num) for c in cols], axis=1)  # (V, 10)
    summed = block @ moments
    count = summed[:, 0]
    mean = summed[:, 1:4] / count[:, None]
    cov = np.empty((num, 3, 3))
    for k, (a, b) in enumerate(pairs):
        cov[:, a, b] = cov[:, b, a] = summed[:, 4 + k] / count - mean[:, a] * mean[:, b]
    _, vec = np.linalg.eigh(cov)
    n = np.where((count >= 3)[:, None], vec[:, :, 0], up)
    return _orient_up(n, up)


def open3d_normals(centroid: np.ndarray, up: np.ndarray, radius: float, max_nn: int) -> np.ndarray:
    """(V, 3) unit normals of the voxel centroids (m) from open3d's hybrid-search PCA, flipped to ``n . up >= 0``."""
    import open3d as o3d

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.ascontiguousarray(centroid)))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=radius, max_nn=max_nn))
    n = np.asarray(pcd.normals).copy()
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return _orient_up(n, up)


# --- seeds and clustering --------------------------------------------------------------------------


def select_seeds(grid: VoxelGrid, origin: np.ndarray, seed_resolution: float) -> np.ndarray:
    """Sorted indices of the seed voxels: per occupied seed cell the voxel nearest the cell centre."""
    cell = np.floor((grid.centroid - origin) / seed_resolution).astype(np.int64)
    centre = origin + (cell + 0.5) * seed_resolution
    d2 = np.sum((grid.centroid - centre) ** 2, axis=1)
    dims = column_max(cell) + 1
    key = (cell[:, 0] * dims[1] + cell[:, 1]) * dims[2] + cell[:, 2]
    order = np.lexsort((np.arange(len(d2)), d2, key))  # per cell: nearest first, ties by index
    first = np.r_[True, key[order][1:] != key[order][:-1]]
    seeds = np.sort(order[first])
    # PCL drops seeds with no more than 1/20 of the voxels of a planar slice through the
    # search ball (isolated noise); at the default resolutions this keeps any seed with a neighbour.
    radius = 0.5 * seed_resolution
    min_voxels = 0.05 * np.pi * radius**2 / grid.size**2
    counts = cKDTree(grid.centroid).query_ball_point(grid.centroid[seeds], radius, return_length=True)
    return seeds[np.asarray(counts) > min_voxels]


def _squared_norms(v: np.ndarray) -> np.ndarray:
    """(N,) squared lengths of (N, 3) vectors: ``np.sum(v ** 2, axis=1)``'s values (the same sums, left to right),
    column by column (numpy reduces a (N, 3) array along axis 1 row by row, ~10x slower)."""
    out = v[:, 0] ** 2
    out += v[:, 1] ** 2
    out += v[:, 2] ** 2
    return out


def _aligned_mean(vectors: np.ndarray, reference: np.ndarray, label: np.ndarray, num: int) -> np.ndarray:
    """Per-label unit mean of ``vectors`` after flipping each to agree with its label's ``reference``."""
    ok = label >= 0
    v, lab = vectors[ok], label[ok]
    sign = np.where(np.einsum("ij,ij->i", v, reference[lab]) < 0.0, -1.0, 1.0)
    out = np.stack([np.bincount(lab, v[:, k] * sign, num) for k in range(3)], axis=1)
    norm = np.linalg.norm(out, axis=1, keepdims=True)
    return np.where(norm > 1e-12, out / np.maximum(norm, 1e-12), reference)


def flow_constrained_clustering(
    table: np.ndarray,
    xyz: np.ndarray,
    normal: np.ndarray,
    color: np.ndarray,
    seeds: np.ndarray,
    iterations: int,
    weights: tuple[float, float, float],
    seed_resolution: float,
) -> np.ndarray:
    """Voxel -> supervoxel labels (V,) (-1: not reached) by ``iterations`` sweeps of adjacent-only assignment.

    Args:
        table: (V, 27) neighbour table (:func:`neighbour_table`).
        xyz, normal, color: (V, 3) voxel centroids (m), unit normals, colours in [0, 1].
        seeds: (S,) seed voxel indices; supervoxel ``k`` starts at ``seeds[k]``.
        iterations: number of sweeps (PCL: 1.8 R_seed / R_voxel expansion steps).
        weights: (w_spatial, w_normal, w_color).
        seed_resolution: R_seed (m), normalises the spatial distance.
    """
    num, num_sv = len(xyz), len(seeds)
    w_s, w_n, w_c = weights
    # int32 labels (sorted faster) with one more slot, always -1, that empty table slots point to: one gather.
    label = np.full(num + 1, -1, dtype=np.int32)
    label[seeds] = np.arange(num_sv)
    c_xyz, c_n, c_col = xyz[seeds].copy(), normal[seeds].copy(), color[seeds].copy()
    nb = np.where(table >= 0, table, num)
    spatial_scale = w_s / (3.0 * seed_resolution**2)
    for _ in range(iterations):
        # Candidate supervoxels of each voxel: its own and its neighbours', each once (sorted row,
        # duplicates dropped: most voxels see one or two labels, so few distances are computed).
        cand = label[nb]
        cand.sort(axis=1)
        keep = cand >= 0
        keep[:, 1:] &= cand[:, 1:] != cand[:, :-1]
        rows, slots = np.nonzero(keep)
        lab = cand[rows, slots]
        d2 = spatial_scale * _squared_norms(xyz[rows] - c_xyz[lab])
        if w_n > 0.0:
            d2 += w_n * (1.0 - np.abs(np.einsum("ij,ij->i", normal[rows], c_n[lab]))) ** 2
        if w_c > 0.0:
            d2 += w_c * _squared_norms(color[rows] - c_col[lab])
        # Per voxel with candidates (rows ascending, labels ascending within a row) the first minimum: ties go to
        # the lower supervoxel id; voxels without candidates stay -1.
        counts = np.bincount(rows, minlength=num)
        present = np.flatnonzero(counts)
        starts = np.cumsum(counts)[present] - counts[present]
        nearest = np.repeat(np.minimum.reduceat(d2, starts), counts[present])
        first = np.minimum.reduceat(np.where(d2 == nearest, np.arange(len(d2)), len(d2)), starts)
        label[:num] = -1
        label[present] = lab[first]
        current = label[:num]
        # k-means step: recompute the supervoxel centres from their voxels (empty ones keep theirs, unreachable).
        ok = current >= 0
        cnt = np.bincount(current[ok], minlength=num_sv).astype(np.float64)
        nz = cnt > 0
        for centre, values in ((c_xyz, xyz), (c_col, color)):
            s = np.stack([np.bincount(current[ok], values[ok, k], num_sv) for k in range(3)], axis=1)
            centre[nz] = s[nz] / cnt[nz, None]
        c_n = _aligned_mean(normal, c_n, current, num_sv)
    return label[:num].astype(np.int64)


# --- orientation towards the sensor -------------------------------------------------------------------


def _plane_basis(up: np.ndarray) -> np.ndarray:
    """(3, 2) orthonormal basis of the plane perpendicular to ``up``."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(up, helper)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(up, e1)], axis=1)


def column_votes(
    points: np.ndarray,
    probes: np.ndarray,
    normals: np.ndarray,
    up: np.ndarray,
    cell: float,
    offsets: Sequence[float],
    min_height: float,
) -> np.ndarray:
    """(M,) local evidence that each probe's normal points out of its object (> 0) or into it (< 0).

    Seen from above, the inside of an object is covered by its top: for a probe on a side
    face (``probes`` (M, 3), m) with horizontal normal ``n``, the height map of ``points``
    (max height per ``cell``-sized square of the table plane) is read at ``offsets`` (m)
    behind (``-n``) and in front (``+n``) of the probe. Something more than ``min_height``
    above the probe only behind says ``n`` is outward, only in front says it is inward; both
    (a narrow gap) or neither say nothing. Returns the sum over the offsets.
    """
    basis = _plane_basis(up)
    reach = max(offsets, default=0.0)
    p2 = points @ basis
    origin = column_min(p2) - reach - cell
    ij = np.floor((p2 - origin) / cell).astype(np.int64)
    dims = column_max(ij) + int(np.ceil(2.0 * reach / cell)) + 3
    height = np.full(int(dims[0] * dims[1]), -np.inf)
    np.maximum.at(height, ij[:, 0] * dims[1] + ij[:, 1], points @ up)
    q2, qh = probes @ basis, probes @ up
    n2 = normals @ basis
    n2 /= np.maximum(np.linalg.norm(n2, axis=1, keepdims=True), 1e-12)

    def covered(at: np.ndarray) -> np.ndarray:
        c = np.floor((at - origin) / cell).astype(np.int64)
        inside = np.all((c >= 0) & (c < dims), axis=1)
        h = np.where(inside, height[np.where(inside, c[:, 0] * dims[1] + c[:, 1], 0)], -np.inf)
        return h > qh + min_height

    votes = np.zeros(len(probes))
    for off in offsets:
        votes += covered(q2 - off * n2).astype(float) - covered(q2 + off * n2).astype(float)
    return votes


def fit_sensor_position(points: np.ndarray, normals: np.ndarray, votes: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The 2D sensor position (m) that best explains oriented-face votes, by grid search.

    ``points`` (M, 2) and unit ``normals`` (M, 2) are face centroids and horizontal normals in
    table-plane coordinates centred on the scene; ``votes`` (M,) +-1 says which way each
    normal should point. A face is visible only from its front half-plane, so the sensor lies
    where ``sign(n . (c - p)) = vote`` for as many (weighted) faces as possible. Candidates:
    72 directions x distances of 0.25-4 m from the scene centre (a tabletop sensor); ties go
    to the candidate that sees the agreeing faces most head-on.
    """
    angles = np.radians(np.arange(0.0, 360.0, _SENSOR_ANGLE_STEP))
    dist = np.asarray(_SENSOR_DISTANCES)
    cand = (dist[:, None, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)[None]).reshape(-1, 2)
    rx = cand[:, 0, None] - points[None, :, 0]  # (K, M)
    ry = cand[:, 1, None] - points[None, :, 1]
    margin = (rx * normals[None, :, 0] + ry * normals[None, :, 1]) / np.maximum(np.hypot(rx, ry), 1e-9)
    agree = (np.sign(margin) == votes[None, :]) @ weights
    head_on = (margin * votes[None, :]) @ weights / max(float(weights.sum()), 1e-9)
    return cand[int(np.argmax(agree + 1e-3 * head_on))]


def orient_supervoxel_normals(
    centroid: np.ndarray,
    normal: np.ndarray,
    up: np.ndarray,
    local_votes: np.ndarray,
    viewpoint: Sequence[float] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Flip supervoxel normals (S, 3) to the side the sensor sees; returns (normals, sensor position).

    LCCP's convexity test needs outward normals. PCL flips them towards the sensor at the
    camera-frame origin; a tabletop cloud in ``world`` has no sensor origin, so unless
    ``viewpoint`` (m, cloud frame) is given, the sensor's side is inferred from the scene:

    * normals more than 30 deg from the table plane point to ``up``'s side (the sensor
      looks down at the table);
    * near-vertical faces: ``local_votes`` (S,) (> 0: the normal as given points outward, see
      :func:`column_votes`) are wrong now and then (a neighbour's top close in front), so
      they are not used one by one: the sensor's horizontal position is fitted to all of
      them (:func:`fit_sensor_position`) and every vertical face is flipped towards it; a face
      seen nearly edge-on from there keeps its own vote.

    The returned position is the fitted horizontal sensor position on the plane of the
    scene centroid (only its horizontal part is estimated), or ``viewpoint``.
    """
    flip_up = np.where(normal @ up < 0.0, -1.0, 1.0)
    n = normal * flip_up[:, None]
    if viewpoint is not None:
        vp = np.asarray(viewpoint, float)
        side = np.einsum("ij,ij->i", n, vp[None, :] - centroid)
        return n * np.where(side < 0.0, -1.0, 1.0)[:, None], vp
    centre = centroid.mean(axis=0) if len(centroid) else np.zeros(3)
    vertical = np.abs(n @ up) < _VERTICAL_COS
    raw = local_votes * flip_up  # the votes refer to the normals as given
    vote, weight = np.sign(raw), np.minimum(np.abs(raw) / _VOTE_FULL, 1.0)
    voted = vertical & (vote != 0.0)
    if not voted.any():
        return n, centre
    basis = _plane_basis(up)
    p2 = (centroid - centre) @ basis
    n2 = n @ basis
    n2 /= np.maximum(np.linalg.norm(n2, axis=1, keepdims=True), 1e-12)
    c2 = fit_sensor_position(p2[voted], n2[voted], vote[voted], weight[voted])
    rel = c2[None, :] - p2
    margin = np.einsum("ij,ij->i", rel, n2) / np.maximum(np.linalg.norm(rel, axis=1), 1e-9)
    side = np.where(margin < 0.0, -1.0, 1.0)
    edge_on = (np.abs(margin) < _EDGE_ON_COS) & (vote != 0.0)
    side[edge_on] = vote[edge_on]
    n[vertical & (side < 0.0)] *= -1.0
    return n, centre + basis @ c2


# --- the whole VCCS ---------------------------------------------------------------------------------


def compute_supervoxels(
    xyz: np.ndarray,
    rgb: np.ndarray | None,
    up: np.ndarray,
    *,
    voxel_resolution: float,
    seed_resolution: float,
    spatial_importance: float = 1.0,
    normal_importance: float = 1.0,
    color_importance: float = 0.0,
    normal_method: str = "moments",
    normal_radius: float = 0.012,
    normal_max_nn: int = 30,
    viewpoint: Sequence[float] | None = None,
) -> Supervoxels:
    """VCCS supervoxels of finite points ``xyz`` (N, 3) (m) with optional ``rgb`` (N, 3) uint8.

    ``up`` is the unit table normal towards the objects (same frame as ``xyz``); the keyword
    arguments are :class:`tcf_segmenters.config.LccpConfig`'s fields of the same names.
    """
    if normal_method not in NORMAL_METHODS:
        raise ValueError(f"normal_method must be one of {NORMAL_METHODS}, got {normal_method!r}")
    up = np.asarray(up, float) / np.linalg.norm(up)
    xyz = np.asarray(xyz, dtype=np.float64)
    grid = voxelize(xyz, voxel_resolution)
    num = len(grid)
    if num == 0:
        e = np.empty((0, 3))
        return Supervoxels(grid, e, np.empty(0, np.int64), e, e, e, np.empty(0), np.empty((0, 2), np.int64), up)
    color = grid.mean(np.asarray(rgb, float) / 255.0) if rgb is not None else np.zeros((num, 3))
    neighbours = grid.neighbours()
    vox_edges = grid.adjacency(neighbours)
    table = neighbour_table(neighbours)
    if normal_method == "moments":
        vn = moment_normals(grid, xyz, block_matrix(num, vox_edges), up)
    else:
        vn = open3d_normals(grid.centroid, up, normal_radius, normal_max_nn)
    seeds = select_seeds(grid, column_min(xyz), seed_resolution)
    iterations = max(1, int(1.8 * seed_resolution / voxel_resolution))
    label = flow_constrained_clustering(
        table, grid.centroid, vn, color, seeds, iterations,
        (spatial_importance, normal_importance, color_importance), seed_resolution,
    )  # fmt: skip

    # Drop supervoxels that lost every voxel and renumber densely (order of their seeds).
    used, dense_ok = np.unique(label[label >= 0], return_inverse=True)
    dense = np.full(num, -1, dtype=np.int64)
    dense[label >= 0] = dense_ok.reshape(-1)
    s, ok = len(used), dense >= 0
    size = np.bincount(dense[ok], minlength=s).astype(np.float64)
    centroid = np.stack([np.bincount(dense[ok], grid.centroid[ok, k], s) for k in range(3)], axis=1) / size[:, None]
    col = np.stack([np.bincount(dense[ok], color[ok, k], s) for k in range(3)], axis=1) / size[:, None]
    normal = _aligned_mean(vn, vn[seeds[used]], dense, s)  # PCL's updateCentroid: mean voxel normal

    la, lb = dense[vox_edges[:, 0]], dense[vox_edges[:, 1]]
    cross = (la >= 0) & (lb >= 0) & (la != lb)
    lo, hi = np.minimum(la[cross], lb[cross]), np.maximum(la[cross], lb[cross])
    key = np.unique(lo * s + hi)
    sv_edges = np.stack([key // s, key % s], axis=1).astype(np.int64)

    if viewpoint is None:
        # Column votes per voxel (for its own normal), summed per supervoxel for the supervoxel's normal.
        vvote = column_votes(xyz, grid.centroid, vn, up, voxel_resolution, _COLUMN_OFFSETS, _COLUMN_MIN_HEIGHT)
        agree = np.where(np.einsum("ij,ij->i", vn[ok], normal[dense[ok]]) < 0.0, -1.0, 1.0)
        local = np.bincount(dense[ok], agree * vvote[ok], s)
    else:
        local = np.zeros(s)
    normal, sensor = orient_supervoxel_normals(centroid, normal, up, local, viewpoint)
    return Supervoxels(grid, vn, dense, centroid, normal, col, size, sv_edges, sensor)
