"""VCCS supervoxels (Papon et al., CVPR 2013), vectorised on numpy/scipy/open3d.

Why hand-written: the thesis (Sec. 4.3.2) takes VCCS and LCCP from PCL; no Python package
here provides them (open3d has no supervoxels, python-pcl is unmaintained and does not
build for Python 3.11), so they are written on numpy arrays, with open3d for the normals
and scipy for the k-d tree.

Algorithm (frames and units: metres in the cloud's frame, ``world``; ``up`` is the table's
unit normal pointing to the objects):

1. Voxelize at ``voxel_resolution``; a voxel is the centroid and mean colour of its points.
   The adjacency graph is the 26-neighbourhood of occupied voxels.
2. Voxel normals: open3d ``estimate_normals`` (hybrid radius / max-nn) on the voxel
   centroids, oriented towards ``up`` (the VCCS distance uses ``|n1 . n2|``, so the sign does
   not matter for the clustering).
3. Seeds: one per occupied cell of a ``seed_resolution`` grid, the voxel nearest the cell's
   centre; seeds with too few voxels within half a seed cell are dropped (PCL's rule:
   more than 1/20 of the voxels that fit in a planar slice of that ball).
4. Flow-constrained clustering. PCL expands every supervoxel breadth-first, one voxel ring
   per step, a voxel going to the supervoxel of smallest distance
   ``D = sqrt(w_c Dc^2 + w_s Ds^2 / (3 R_seed^2) + w_n Dn^2)`` (Ds spatial, Dn = 1 - |cos| of
   the normals, Dc colour), centres updated after each step, for ``1.8 R_seed / R_voxel``
   steps. Here every step is one vectorised sweep over a dense (V, 27) table of each
   voxel's own and neighbour slots: a voxel takes, among its current supervoxel and the
   supervoxels of its 26 neighbours, the one of smallest D -- so labels flow only through
   adjacent voxels, as in PCL -- then centroids, mean normals and colours are recomputed.
   The differences with PCL: all supervoxels move at once (PCL expands them one after the
   other within a step, so the first ones win ties) and a voxel may also be re-assigned
   among the supervoxels around it (k-means-like refinement) instead of keeping the
   distance stored when it was taken.
5. Supervoxel adjacency: two supervoxels are adjacent when two of their voxels are.
6. Supervoxel normals are the (sign-aligned) mean of their voxel normals, as PCL's, then
   oriented towards the sensor, see :func:`orient_supervoxel_normals`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

from tcf_segmenters.voxelgrid import VoxelGrid, voxelize

#: Near-horizontal normals (|n . up| below this, i.e. within 30 deg of the table) need the sensor side.
_VERTICAL_COS = 0.5
#: Normals with n . up above this count as up-facing (tops) when voting for the sensor side.
_UPWARD_COS = 0.7
#: A supervoxel's summed column votes (voxels x offsets) of this size give it full weight in the sensor fit.
_VOTE_FULL = 6.0
#: Column test: offsets (m) behind / in front of a face voxel, and how much higher (m) a cover must be.
_COLUMN_OFFSETS = (0.01, 0.015)
_COLUMN_MIN_HEIGHT = 0.01
#: Candidate horizontal sensor distances from the scene centre (m).
_SENSOR_DISTANCES = (0.25, 0.4, 0.6, 0.9, 1.4, 2.2, 4.0)
#: Faces seen this edge-on (|cos| of the angle to the fitted sensor) keep their local vote.
_EDGE_ON_COS = 0.05


@dataclass
class Supervoxels:
    """The VCCS result.

    Attributes:
        grid: the voxel grid (``grid.point_voxel`` maps input points to voxels).
        voxel_normal: (V, 3) unit voxel normals, oriented towards ``up``.
        voxel_label: (V,) int64 supervoxel of each voxel, -1 if no seed reached it.
        centroid: (S, 3) supervoxel centroids (mean of their voxel centroids, m).
        normal: (S, 3) unit supervoxel normals, oriented towards the sensor's side.
        color: (S, 3) mean colour, channels in [0, 1].
        size: (S,) number of voxels.
        edges: (A, 2) int64 adjacent supervoxel pairs, ``edges[:, 0] < edges[:, 1]``, unique, sorted.
        sensor: (3,) the sensor position the normals were flipped towards (given, or its fitted
            horizontal position on the plane of the scene centroid), m.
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


def voxel_normals(centroid: np.ndarray, up: np.ndarray, radius: float, max_nn: int) -> np.ndarray:
    """(V, 3) unit normals of voxel centroids (m) from open3d's PCA, flipped to ``n . up >= 0``."""
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.ascontiguousarray(centroid)))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=radius, max_nn=max_nn))
    n = np.asarray(pcd.normals).copy()
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return n * np.where(n @ up < 0.0, -1.0, 1.0)[:, None]


def voxel_moments(grid: VoxelGrid, xyz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-voxel first (V, 3) and second (V, 3, 3) moments of the points about the voxel centroid (m, m^2)."""
    num, pv = len(grid), grid.point_voxel
    local = xyz - grid.centroid[pv]  # about the voxel centroid: no cancellation
    m1 = np.stack([np.bincount(pv, local[:, k], num) for k in range(3)], axis=1)
    m2 = np.empty((num, 3, 3))
    for a in range(3):
        for b in range(a, 3):
            m2[:, a, b] = m2[:, b, a] = np.bincount(pv, local[:, a] * local[:, b], num)
    return m1, m2


def _group_covariance(
    count: np.ndarray, centroid: np.ndarray, m1: np.ndarray, m2: np.ndarray, group: np.ndarray, num: int
) -> tuple[np.ndarray, np.ndarray]:
    """Point count (G,) and covariance (G, 3, 3) of the points of voxels grouped by ``group`` (-1: none).

    Uses the voxels' moments, shifted to a common origin per group (the group's first voxel).
    """
    ok = group >= 0
    g, c, cen, s1, s2 = group[ok], count[ok], centroid[ok], m1[ok], m2[ok]
    ref = np.zeros((num, 3))
    ref[g[::-1]] = cen[::-1]  # any member works as origin; the first keeps offsets small
    off = cen - ref[g]
    a1 = s1 + c[:, None] * off
    a2 = s2 + np.einsum("vi,vj->vij", s1, off) + np.einsum("vi,vj->vij", off, s1) + c[:, None, None] * np.einsum("vi,vj->vij", off, off)
    n = np.bincount(g, c, num)
    sum1 = np.stack([np.bincount(g, a1[:, k], num) for k in range(3)], axis=1)
    sum2 = np.stack([np.bincount(g, a2[:, i, j], num) for i in range(3) for j in range(3)], axis=1).reshape(num, 3, 3)
    mean = sum1 / np.maximum(n, 1.0)[:, None]
    cov = sum2 / np.maximum(n, 1.0)[:, None, None] - np.einsum("gi,gj->gij", mean, mean)
    return n, cov


def moment_normals(grid: VoxelGrid, xyz: np.ndarray, table: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(V, 3) unit normals: PCA of the raw points in each voxel's 3x3x3 block, flipped to ``n . up >= 0``.

    Per-voxel first and second moments of the points are summed over the voxel and its
    26 neighbours (``table``), so the plane fit sees every raw point within one voxel of the
    voxel (about +-1.5 voxel edges) at the cost of a few array passes.
    """
    num = len(grid)
    m1, m2 = voxel_moments(grid, xyz)
    valid = table >= 0
    nb = np.maximum(table, 0)
    w = valid.astype(np.float64)
    cnt = grid.count[nb] * w  # (V, K)
    # Shift each neighbour's moments to the centre voxel's centroid: x - c0 = (x - cj) + (cj - c0).
    off = (grid.centroid[nb] - grid.centroid[:, None, :]) * w[..., None]  # (V, K, 3)
    s1 = m1[nb] * w[..., None]
    n_tot = cnt.sum(axis=1)
    sum1 = (s1 + cnt[..., None] * off).sum(axis=1)
    sum2 = (m2[nb] * w[..., None, None]).sum(axis=1)
    sum2 += np.einsum("vki,vkj->vij", s1, off) + np.einsum("vki,vkj->vij", off, s1)
    sum2 += np.einsum("vk,vki,vkj->vij", cnt, off, off)
    mean = sum1 / n_tot[:, None]
    cov = sum2 / n_tot[:, None, None] - np.einsum("vi,vj->vij", mean, mean)
    _, vec = np.linalg.eigh(cov)
    n = vec[:, :, 0]
    n = np.where((n_tot >= 3)[:, None], n, up)
    return n * np.where(n @ up < 0.0, -1.0, 1.0)[:, None]


def neighbour_table(num: int, edges: np.ndarray) -> np.ndarray:
    """(num, 1 + max degree) int64: column 0 the voxel itself, then its neighbours, -1 padding."""
    src = np.concatenate([edges[:, 0], edges[:, 1]])
    dst = np.concatenate([edges[:, 1], edges[:, 0]])
    order = np.lexsort((dst, src))
    src, dst = src[order], dst[order]
    degree = np.bincount(src, minlength=num)
    start = np.concatenate([[0], np.cumsum(degree)[:-1]])
    rank = np.arange(len(src)) - start[src]
    table = np.full((num, 1 + (int(degree.max()) if len(src) else 0)), -1, dtype=np.int64)
    table[:, 0] = np.arange(num)
    table[src, 1 + rank] = dst
    return table


def select_seeds(grid: VoxelGrid, origin: np.ndarray, seed_resolution: float) -> np.ndarray:
    """Indices of the seed voxels: per occupied seed cell the voxel nearest the cell centre (ties: lowest index)."""
    cell = np.floor((grid.centroid - origin) / seed_resolution).astype(np.int64)
    centre = origin + (cell + 0.5) * seed_resolution
    d2 = np.sum((grid.centroid - centre) ** 2, axis=1)
    _, cell_id = np.unique(cell, axis=0, return_inverse=True)
    cell_id = cell_id.reshape(-1)
    order = np.lexsort((np.arange(len(d2)), d2, cell_id))
    first = np.ones(len(order), bool)
    first[1:] = cell_id[order][1:] != cell_id[order][:-1]
    seeds = np.sort(order[first])
    # PCL drops seeds with no more than 1/20 of the voxels of a planar slice through the
    # search ball (isolated noise); at the default resolutions this keeps any seed with a neighbour.
    radius = 0.5 * seed_resolution
    min_voxels = 0.05 * np.pi * radius**2 / grid.size**2
    counts = cKDTree(grid.centroid).query_ball_point(grid.centroid[seeds], radius, return_length=True)
    return seeds[np.asarray(counts) > min_voxels]


def _aligned_mean(vectors: np.ndarray, reference: np.ndarray, label: np.ndarray, num: int) -> np.ndarray:
    """Per-label unit mean of ``vectors`` after flipping each to agree with its label's ``reference``."""
    ok = label >= 0
    v, lab = vectors[ok], label[ok]
    sign = np.where(np.einsum("ij,ij->i", v, reference[lab]) < 0.0, -1.0, 1.0)
    out = np.stack([np.bincount(lab, v[:, k] * sign, num) for k in range(3)], axis=1)
    norm = np.linalg.norm(out, axis=1, keepdims=True)
    return np.where(norm > 1e-12, out / np.maximum(norm, 1e-12), reference)


PCA_NORMALS = False
ROBUST_NORMALS = False
ROBUST_SIGMA = 0.002
ROBUST_CENTROID = True
MOMENT_NORMALS = True


def _pca_normals(xyz: np.ndarray, label: np.ndarray, centroid: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Per-label plane normal (smallest-eigenvalue eigenvector of the voxel centroids' covariance).

    Signed like ``fallback``; labels with fewer than 4 voxels or a degenerate (linear) spread keep ``fallback``.
    """
    ok = label >= 0
    lab, p = label[ok], xyz[ok] - centroid[label[ok]]
    s = len(centroid)
    cov = np.zeros((s, 3, 3))
    for a in range(3):
        for b in range(a, 3):
            cov[:, a, b] = cov[:, b, a] = np.bincount(lab, p[:, a] * p[:, b], s)
    w, v = np.linalg.eigh(cov)
    n = v[:, :, 0]
    count = np.bincount(lab, minlength=s)
    good = (count >= 4) & (w[:, 1] > 4.0 * w[:, 0] + 1e-12)
    n = np.where(good[:, None], n, fallback)
    return n * np.where(np.einsum("ij,ij->i", n, fallback) < 0.0, -1.0, 1.0)[:, None]


def robust_plane_normals(
    xyz: np.ndarray, label: np.ndarray, num: int, fallback: np.ndarray, sigma: float, iterations: int = 3
) -> np.ndarray:
    """Per-label plane normals (num, 3) of raw points ``xyz`` (N, 3) (m), by iteratively reweighted PCA.

    A patch that straddles an edge gets the normal of its dominant plane instead of the
    average of both: after a plain PCA each point is reweighted by ``1 / (1 + (r / sigma)^2)``
    (Cauchy, r its distance to the plane, m) and the plane is refitted. Signed like
    ``fallback``; labels with fewer than 5 points or a degenerate (line-like) spread keep it.
    """
    ok = label >= 0
    lab, pts = label[ok], xyz[ok]
    w = np.ones(len(lab))
    n = fallback.copy()
    for it in range(iterations + 1):
        wsum = np.bincount(lab, w, num)
        safe = np.maximum(wsum, 1e-12)
        mean = np.stack([np.bincount(lab, w * pts[:, k], num) for k in range(3)], axis=1) / safe[:, None]
        q = pts - mean[lab]
        cov = np.empty((num, 3, 3))
        for a in range(3):
            for b in range(a, 3):
                cov[:, a, b] = cov[:, b, a] = np.bincount(lab, w * q[:, a] * q[:, b], num) / safe
        evals, evecs = np.linalg.eigh(cov)
        cand = evecs[:, :, 0]
        good = (np.bincount(lab, minlength=num) >= 5) & (evals[:, 1] > 4.0 * evals[:, 0] + 1e-14)
        n = np.where(good[:, None], cand, fallback)
        if it < iterations:
            r = np.abs(np.einsum("ij,ij->i", q, n[lab]))
            w = 1.0 / (1.0 + (r / sigma) ** 2)
    return n * np.where(np.einsum("ij,ij->i", n, fallback) < 0.0, -1.0, 1.0)[:, None], mean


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
        table: (V, K) neighbour table (:func:`neighbour_table`).
        xyz, normal, color: (V, 3) voxel centroids (m), unit normals, colours in [0, 1].
        seeds: (S,) seed voxel indices; supervoxel ``k`` starts at ``seeds[k]``.
        iterations: number of sweeps (PCL: 1.8 R_seed / R_voxel expansion steps).
        weights: (w_spatial, w_normal, w_color).
        seed_resolution: R_seed (m), normalises the spatial distance.
    """
    num, num_sv = len(xyz), len(seeds)
    w_s, w_n, w_c = weights
    label = np.full(num, -1, dtype=np.int64)
    label[seeds] = np.arange(num_sv)
    c_xyz, c_n, c_col = xyz[seeds].copy(), normal[seeds].copy(), color[seeds].copy()
    valid_slot = table >= 0
    spatial_scale = w_s / (3.0 * seed_resolution**2)
    for _ in range(iterations):
        cand = np.where(valid_slot, label[np.maximum(table, 0)], -1)  # (V, K) candidate supervoxels
        has = cand >= 0
        c = np.maximum(cand, 0)
        d2 = spatial_scale * np.sum((xyz[:, None, :] - c_xyz[c]) ** 2, axis=2)
        if w_n > 0.0:
            d2 += w_n * (1.0 - np.abs(np.einsum("vj,vkj->vk", normal, c_n[c]))) ** 2
        if w_c > 0.0:
            d2 += w_c * np.sum((color[:, None, :] - c_col[c]) ** 2, axis=2)
        d2[~has] = np.inf
        best = np.argmin(d2, axis=1)  # first minimum: ties go to the current label, then neighbour order
        reached = has.any(axis=1)
        label = np.where(reached, cand[np.arange(num), best], -1)
        # k-means step: recompute the supervoxel centres from their voxels (empty ones keep theirs, unreachable).
        ok = label >= 0
        cnt = np.bincount(label[ok], minlength=num_sv).astype(np.float64)
        nz = cnt > 0
        for arr, src in ((c_xyz, xyz), (c_col, color)):
            s = np.stack([np.bincount(label[ok], src[ok, k], num_sv) for k in range(3)], axis=1)
            arr[nz] = s[nz] / cnt[nz, None]
        c_n = _aligned_mean(normal, c_n, label, num_sv)
    return label


def _plane_basis(up: np.ndarray) -> np.ndarray:
    """(3, 2) orthonormal basis of the plane perpendicular to ``up``."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(up, helper)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(up, e1)], axis=1)


def fit_sensor_position(points: np.ndarray, normals: np.ndarray, votes: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The 2D sensor position (m) that best explains oriented-face votes, by grid search.

    ``points`` (M, 2) and unit ``normals`` (M, 2) are face centroids and horizontal normals in
    table-plane coordinates centred on the scene; ``votes`` (M,) +-1 says which way each
    normal should point. A face is visible only from its front half-plane, so the sensor lies
    where ``sign(n . (c - p)) = vote`` for as many (weighted) faces as possible. Candidates:
    72 directions x distances of 0.25-4 m from the scene centre (a tabletop sensor); ties go
    to the candidate that sees the agreeing faces most head-on.
    """
    angles = np.radians(np.arange(0.0, 360.0, 5.0))
    dist = np.asarray(_SENSOR_DISTANCES)
    cand = (dist[:, None, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)[None]).reshape(-1, 2)
    rel = cand[:, None, :] - points[None, :, :]  # (K, M, 2)
    margin = np.einsum("kmj,mj->km", rel, normals) / np.maximum(np.linalg.norm(rel, axis=2), 1e-9)
    agree = (np.sign(margin) == votes[None, :]) * weights[None, :]
    score = agree.sum(axis=1) + 1e-3 * (margin * votes[None, :] * weights[None, :]).sum(axis=1) / max(weights.sum(), 1e-9)
    return cand[int(np.argmax(score))]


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
    (a narrow gap) or neither say nothing. Returns the sum over the offsets (integers).
    """
    basis = _plane_basis(up)
    p2 = points @ basis
    origin = p2.min(axis=0) - 2.0 * max(offsets, default=0.0) - cell
    ij = np.floor((p2 - origin) / cell).astype(np.int64)
    dims = ij.max(axis=0) + int(np.ceil(4.0 * max(offsets, default=0.0) / cell)) + 3
    height = np.full(int(dims[0] * dims[1]), -np.inf)
    np.maximum.at(height, ij[:, 0] * dims[1] + ij[:, 1], points @ up)
    q2 = probes @ basis
    qh = probes @ up
    n2 = normals @ basis
    n2 /= np.maximum(np.linalg.norm(n2, axis=1, keepdims=True), 1e-12)

    def covered(at: np.ndarray) -> np.ndarray:
        c = np.floor((at - origin) / cell).astype(np.int64)
        inside = np.all((c >= 0) & (c < dims), axis=1)
        h = np.where(inside, height[np.where(inside, c[:, 0] * dims[1] + c[:, 1], 0)], -np.inf)
        return h > qh + min_height

    votes = np.zeros(len(probes))
    for off in offsets:
        behind, front = covered(q2 - off * n2), covered(q2 + off * n2)
        votes += behind.astype(float) - front.astype(float)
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
    angles = np.radians(np.arange(0.0, 360.0, 5.0))
    dist = np.asarray(_SENSOR_DISTANCES)
    cand = (dist[:, None, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)[None]).reshape(-1, 2)
    rel = cand[:, None, :] - points[None, :, :]  # (K, M, 2)
    margin = np.einsum("kmj,mj->km", rel, normals) / np.maximum(np.linalg.norm(rel, axis=2), 1e-9)
    agree = (np.sign(margin) == votes[None, :]) * weights[None, :]
    score = agree.sum(axis=1) + 1e-3 * (margin * votes[None, :] * weights[None, :]).sum(axis=1) / max(weights.sum(), 1e-9)
    return cand[int(np.argmax(score))]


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
      :func:`column_votes`) are summarised by fitting the sensor's horizontal position
      (:func:`fit_sensor_position`), and every vertical face is flipped towards it; a face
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
    raw = local_votes * flip_up  # votes refer to the normals as given
    vote = np.sign(raw)
    weight = np.minimum(np.abs(raw) / _VOTE_FULL, 1.0)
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


def compute_supervoxels(
    xyz: np.ndarray,
    rgb: np.ndarray | None,
    up: np.ndarray,
    *,
    voxel_resolution: float,
    seed_resolution: float,
    spatial_importance: float = 1.0,
    normal_importance: float = 4.0,
    color_importance: float = 0.0,
    normal_radius: float = 0.02,
    normal_max_nn: int = 30,
    viewpoint: Sequence[float] | None = None,
) -> Supervoxels:
    """VCCS supervoxels of finite points ``xyz`` (N, 3) (m) with optional ``rgb`` (N, 3) uint8.

    ``up`` is the unit table normal towards the objects (same frame as ``xyz``).
    """
    up = np.asarray(up, float) / np.linalg.norm(up)
    grid = voxelize(xyz, voxel_resolution)
    num = len(grid)
    color = grid.mean(np.asarray(rgb, float) / 255.0) if rgb is not None and num else np.zeros((num, 3))
    vox_edges = grid.adjacency()
    if num == 0:
        e = np.empty((0, 3))
        return Supervoxels(grid, e, np.empty(0, np.int64), e, e, e, np.empty(0), np.empty((0, 2), np.int64), up)
    table = neighbour_table(num, vox_edges)
    vn = moment_normals(grid, xyz, table, up) if MOMENT_NORMALS else voxel_normals(grid.centroid, up, normal_radius, normal_max_nn)
    origin = xyz.min(axis=0)
    seeds = select_seeds(grid, origin, seed_resolution)
    iterations = max(1, int(1.8 * seed_resolution / voxel_resolution))
    label = flow_constrained_clustering(
        table, grid.centroid, vn, color, seeds, iterations,
        (spatial_importance, normal_importance, color_importance), seed_resolution,
    )
    # Drop supervoxels that lost every voxel and renumber densely (order of their seeds).
    used, label_ok = np.unique(label[label >= 0], return_inverse=True)
    dense = np.full(num, -1, dtype=np.int64)
    dense[label >= 0] = label_ok.reshape(-1)
    s = len(used)
    ok = dense >= 0
    size = np.bincount(dense[ok], minlength=s).astype(np.float64)
    centroid = np.stack([np.bincount(dense[ok], grid.centroid[ok, k], s) for k in range(3)], axis=1) / size[:, None]
    col = np.stack([np.bincount(dense[ok], color[ok, k], s) for k in range(3)], axis=1) / size[:, None]
    # Normal of a supervoxel: mean voxel normal aligned with its seed's (VCCS / PCL's updateCentroid).
    normal = _aligned_mean(vn, vn[seeds[used]], dense, s)
    if ROBUST_NORMALS:
        normal, rc = robust_plane_normals(xyz, dense[grid.point_voxel], s, normal, ROBUST_SIGMA)
        if ROBUST_CENTROID:
            centroid = rc
    elif PCA_NORMALS:
        m1, m2 = voxel_moments(grid, xyz)
        _, cov = _group_covariance(grid.count, grid.centroid, m1, m2, dense, s)
        w, v = np.linalg.eigh(cov)
        pn = v[:, :, 0]
        good = (size >= 3) & (w[:, 1] > 4.0 * w[:, 0] + 1e-12)
        pn = np.where(good[:, None], pn, normal)
        normal = pn * np.where(np.einsum("ij,ij->i", pn, normal) < 0.0, -1.0, 1.0)[:, None]
    la, lb = dense[vox_edges[:, 0]], dense[vox_edges[:, 1]]
    cross = (la >= 0) & (lb >= 0) & (la != lb)
    sv_edges = np.unique(np.sort(np.stack([la[cross], lb[cross]], axis=1), axis=1), axis=0)
    if viewpoint is None:
        # Local evidence per voxel (against its own normal), summed per supervoxel against the supervoxel's.
        vvote = column_votes(xyz, grid.centroid, vn, up, voxel_resolution, _COLUMN_OFFSETS, _COLUMN_MIN_HEIGHT)
        ok = dense >= 0
        agree = np.where(np.einsum("ij,ij->i", vn[ok], normal[dense[ok]]) < 0.0, -1.0, 1.0)
        local = np.bincount(dense[ok], agree * vvote[ok], s)
    else:
        local = np.zeros(s)
    normal, view = orient_supervoxel_normals(centroid, normal, up, local, viewpoint)
    return Supervoxels(grid, vn, dense, centroid, normal, col, size, sv_edges.astype(np.int64), view)
