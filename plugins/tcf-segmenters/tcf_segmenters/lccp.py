"""LCCP segmentation (Stein et al., CVPR 2014) on VCCS supervoxels -- the ``lccp`` segmenter.

Why hand-written: the thesis (Sec. 4.3.2) uses PCL's ``LCCPSegmentation`` on PCL's
``SupervoxelClustering``; no library available here provides either (open3d has neither,
python-pcl does not build for Python 3.11), so both are written on numpy/scipy, vectorised
over voxels, supervoxels and adjacency edges (VCCS: :mod:`tcf_segmenters.supervoxels`).

References:
    J. Papon, A. Abramov, M. Schoeler, F. Woergoetter, "Voxel Cloud Connectivity
    Segmentation - Supervoxels for Point Clouds", CVPR 2013.
    S. C. Stein, M. Schoeler, J. Papon, F. Woergoetter, "Object Partitioning using Local
    Convexity", CVPR 2014.
    PCL 1.8+ ``segmentation/impl/lccp_segmentation.hpp`` (the sanity threshold function and
    the smoothness check are its).

For each adjacent supervoxel pair (i, j) with centroids x, outward unit normals n,
``d = (x_i - x_j) / |x_i - x_j|`` and normal angle ``beta``:

* basic convexity: the connection is convex when ``(n_i - n_j) . d >= 0`` (Stein's
  ``alpha_i <= alpha_j``) -- and, unless ``strict_convexity_deg`` is None, both normals point
  away from the other patch (``n_i . d >= -sin(s)``, ``n_j . d <= sin(s)``); a concave
  connection still counts as convex when ``beta < concavity_tolerance_deg`` (noise on flat
  surfaces);
* extended convexity (``k_factor`` = k): a convex edge survives only if its supervoxels
  have at least k common neighbours basically-convex (and smooth) to both -- triangles of
  convex edges -- counted for all edges at once by a sparse matrix product;
* sanity criterion: with ``s = n_i x n_j`` (the planes' intersection line), convexity is
  undefined when ``d`` runs nearly along ``s`` (a step seen edge-on, Stein's point D), so the
  edge is cut when ``angle(d, +-s) < sanity_angle_deg / (1 + exp(-0.25 (beta - 25 deg)))``;
* smoothness check (PCL's): near-parallel patches whose planes are offset by more than
  ``|s| seed_resolution + smoothness_threshold voxel_resolution`` are a step, not a surface;
* region growing over the surviving edges: connected components (scipy's csgraph);
* small-segment merging: a segment of fewer than ``min_segment_size`` supervoxels joins its
  largest adjacent segment (smoothed normals at edges make slivers, Stein's point G).

Labels go supervoxel -> voxel -> input point. Departures from PCL, each measured on the
simulated clutter of ``benchmarks/segmentation_quality.py``:

* the extended convexity counts triangles of basically-convex (and smooth) edges, and is then
  combined with the sanity criterion, as Stein et al. define it; PCL counts triangles of
  already sanity-checked edges, which with 1.5-2 cm supervoxels cuts most of them at box edges;
* the two-sided convexity test (``strict_convexity_deg``): LCCP's one-sided test takes the
  top of one object and the side of its neighbour seen down a gap for a convex box edge;
* the supervoxel normals are oriented by
  :func:`tcf_segmenters.supervoxels.orient_supervoxel_normals` (the cloud is in ``world``,
  not in the camera frame PCL flips normals towards);
* final segments with fewer than ``min_points`` input points, and voxels no supervoxel
  reached, are -1; ids are renumbered largest segment first.

Everything is deterministic: there is no randomness at all.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from tcf.cloud import PointCloud
from tcf.plane import Plane
from tcf.registry import BuildContext
from tcf_segmenters.config import LccpConfig
from tcf_segmenters.supervoxels import Supervoxels, compute_supervoxels
from tcf_segmenters.voxelgrid import compact_labels


@dataclass
class EdgeCriteria:
    """Per adjacency edge (A,) booleans of the LCCP criteria.

    Attributes:
        convex: basic convexity (convex, or concave within the concavity tolerance).
        sane: the sanity criterion holds (or it is disabled).
        smooth: no step between the patches (or the check is disabled).
    """

    convex: np.ndarray
    sane: np.ndarray
    smooth: np.ndarray


def edge_criteria(sv: Supervoxels, cfg: LccpConfig) -> EdgeCriteria:
    """Evaluate the convexity, sanity and smoothness criteria on every adjacency edge of ``sv``.

    Only ``sv.edges``, ``sv.centroid`` (m) and ``sv.normal`` (unit, outward) are used.
    """
    if len(sv.edges) == 0:
        empty = np.zeros(0, bool)
        return EdgeCriteria(empty, empty, empty)
    i, j = sv.edges[:, 0], sv.edges[:, 1]
    ni, nj = sv.normal[i], sv.normal[j]
    vec = sv.centroid[i] - sv.centroid[j]  # PCL's vec_t_to_s with i the source
    d = vec / np.maximum(np.linalg.norm(vec, axis=1), 1e-12)[:, None]
    beta = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", ni, nj), -1.0, 1.0)))
    ni_d, nj_d = np.einsum("ij,ij->i", ni, d), np.einsum("ij,ij->i", nj, d)

    convex = ni_d - nj_d >= 0.0
    if cfg.strict_convexity_deg is not None:
        slack = np.sin(np.radians(cfg.strict_convexity_deg))
        convex &= (ni_d >= -slack) & (nj_d <= slack)
    convex |= beta < cfg.concavity_tolerance_deg

    cross = np.cross(ni, nj)
    cross_norm = np.linalg.norm(cross, axis=1)
    sane = np.ones(len(i), bool)
    if cfg.use_sanity_criterion:
        cos_sd = np.abs(np.einsum("ij,ij->i", cross, d)) / np.maximum(cross_norm, 1e-12)
        # A zero cross product (parallel normals) has no intersection line: PCL's angle is then 90 deg.
        theta = np.where(cross_norm > 1e-9, np.degrees(np.arccos(np.clip(cos_sd, 0.0, 1.0))), 90.0)
        sane = theta >= cfg.sanity_angle_deg / (1.0 + np.exp(-0.25 * (beta - 25.0)))

    smooth = np.ones(len(i), bool)
    if cfg.use_smoothness_check:
        step = np.minimum(np.abs(np.einsum("ij,ij->i", vec, ni)), np.abs(np.einsum("ij,ij->i", vec, nj)))
        smooth = step <= cross_norm * cfg.seed_resolution + cfg.smoothness_threshold * cfg.voxel_resolution
    return EdgeCriteria(convex, sane, smooth)


def k_convexity(num: int, edges: np.ndarray, convex: np.ndarray, k: int) -> np.ndarray:
    """Extended convexity: keep a convex edge only with >= k common neighbours convex to both ends."""
    if k <= 0 or not convex.any():
        return convex
    e = edges[convex]
    ones = np.ones(2 * len(e))
    c = coo_matrix((ones, (np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]])), shape=(num, num)).tocsr()
    common = np.asarray((c @ c)[e[:, 0], e[:, 1]]).reshape(-1)
    out = convex.copy()
    out[np.nonzero(convex)[0]] = common >= k
    return out


def convex_connections(sv: Supervoxels, cfg: LccpConfig) -> np.ndarray:
    """(A,) bool: the adjacency edges LCCP grows segments over.

    Extended (k-)convexity over the basic convexity, then the sanity criterion and the
    smoothness check (Stein et al.'s combination; see the module docstring).
    """
    c = edge_criteria(sv, cfg)
    return k_convexity(len(sv), sv.edges, c.convex & c.smooth, cfg.k_factor) & c.sane & c.smooth


def merge_small_segments(seg: np.ndarray, edges: np.ndarray, min_size: int) -> np.ndarray:
    """Merge segments of fewer than ``min_size`` supervoxels into their largest adjacent segment.

    ``seg`` (S,) segment per supervoxel, ``edges`` (A, 2) supervoxel adjacency. As PCL's
    ``mergeSmallSegments``: a small segment joins the adjacent segment with the most
    supervoxels if that one is at least as large (ties: the lower id), sizes are updated
    after each merge, and passes repeat until nothing changes; smallest segments go first.
    The loop runs over the small segments only (tens), each step vectorised over the edges.
    Returns the segment per supervoxel with ids renumbered 0..K-1.
    """
    seg = np.asarray(seg, dtype=np.int64).copy()
    if min_size > 1 and len(edges):
        size = np.bincount(seg)
        changed = True
        while changed:
            changed = False
            a, b = seg[edges[:, 0]], seg[edges[:, 1]]
            small = np.nonzero((size > 0) & (size < min_size))[0]
            for s in small[np.lexsort((small, size[small]))]:
                if not 0 < size[s] < min_size:  # grew (or vanished) by an earlier merge of this pass
                    continue
                nb = np.unique(np.r_[b[a == s], a[b == s]])
                nb = nb[nb != s]
                if len(nb) == 0:
                    continue  # an isolated small segment stays (min_points may drop it later)
                best = nb[np.lexsort((nb, -size[nb]))[0]]
                if size[best] < size[s]:
                    continue
                seg[seg == s] = best
                a[a == s], b[b == s] = best, best
                size[best] += size[s]
                size[s] = 0
                changed = True
    return np.unique(seg, return_inverse=True)[1].reshape(-1)


class LccpSegmenter:
    """LCCP on VCCS supervoxels; a :class:`tcf.interfaces.segmenter.Segmenter`.

    Attributes:
        cfg: the parameters.
        last: timings (s) and counts of the last call (``voxels``, ``supervoxels``, ...), for benchmarks.
    """

    def __init__(self, cfg: LccpConfig) -> None:
        self.cfg = cfg
        self.last: dict[str, float] = {}

    def supervoxels(self, xyz: np.ndarray, rgb: np.ndarray | None, up: np.ndarray) -> Supervoxels:
        """The VCCS supervoxels of finite points ``xyz`` (N, 3) (m), ``up`` the unit table normal."""
        c = self.cfg
        return compute_supervoxels(
            xyz, rgb, up,
            voxel_resolution=c.voxel_resolution, seed_resolution=c.seed_resolution,
            spatial_importance=c.spatial_importance, normal_importance=c.normal_importance,
            color_importance=c.color_importance, normal_method=c.normal_method,
            normal_radius=c.normal_radius, normal_max_nn=c.normal_max_nn, viewpoint=c.viewpoint,
        )  # fmt: skip

    def segment_supervoxels(self, sv: Supervoxels) -> np.ndarray:
        """(S,) segment id per supervoxel: convex region growing, then small-segment merging."""
        if len(sv) == 0:
            return np.zeros(0, np.int64)
        e = sv.edges[convex_connections(sv, self.cfg)]
        graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(len(sv), len(sv)))
        _, seg = connected_components(graph, directed=False)
        return merge_small_segments(seg, sv.edges, self.cfg.min_segment_size)

    def segment(self, cloud: PointCloud, table: Plane) -> np.ndarray:
        """(N,) int32 segment ids 0..K-1 (largest first) for ``cloud`` (m, frame of ``table``); -1 unassigned."""
        t0 = time.perf_counter()
        labels = np.full(len(cloud), -1, dtype=np.int64)
        finite = np.nonzero(cloud.finite_mask())[0]
        if len(finite) == 0:
            return labels.astype(np.int32)
        xyz = cloud.xyz[finite]
        rgb = None if cloud.rgb is None or self.cfg.color_importance == 0.0 else cloud.rgb[finite]
        up = table.normal
        if np.median(table.signed_distance(xyz)) < 0.0:  # the plane's normal points away from the objects
            up = -up
        sv = self.supervoxels(xyz, rgb, up)
        t1 = time.perf_counter()
        seg = self.segment_supervoxels(sv)
        point_sv = sv.point_label
        if len(seg):
            labels[finite] = np.where(point_sv >= 0, seg[np.maximum(point_sv, 0)], -1)
        out = compact_labels(labels, self.cfg.min_points)
        t2 = time.perf_counter()
        self.last = {
            "points": float(len(finite)),
            "voxels": float(len(sv.grid)),
            "supervoxels": float(len(sv)),
            "segments": float(out.max() + 1),
            "supervoxel_s": t1 - t0,
            "lccp_s": t2 - t1,
            "total_s": t2 - t0,
        }
        return out

    def __repr__(self) -> str:
        c = self.cfg
        return (
            f"LccpSegmenter(voxel={c.voxel_resolution} m, seed={c.seed_resolution} m, "
            f"concavity={c.concavity_tolerance_deg} deg, k={c.k_factor})"
        )


def create(cfg: LccpConfig, ctx: BuildContext | None = None) -> LccpSegmenter:
    """The registry factory of ``segmenter/lccp`` (no randomness: the context's seed is not needed)."""
    return LccpSegmenter(cfg)
