"""Merge sliver segments into the object they were cut from.

Why: on a simulated Kinect frame LCCP (and Euclidean clustering at a tight tolerance) often
cuts the side face of a tall box, seen at a grazing angle, off its top: a segment a few
millimetres to 2 cm thick standing against the box. Each such sliver becomes an "object"
whose hull blocks the grasps and pushes of its neighbours, and the state deadlocks. No
library segmenter has this post-step (PCL's and open3d's clusterings stop at the segments),
so it is written here: a segment whose footprint on the table is thinner than
``max_thickness`` (the 2nd-98th percentile span across its principal axis in the plane) is
merged into the segment that has the most points within ``gap`` of its points, when there is
one. Real objects of the scenes are at least 3 cm wide, so 2 cm leaves them alone.

Frames and units: the points' frame (``world`` for a capture), metres.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from tcf.perception.geometry import column_max, column_min, plane_basis
from tcf.plane import Plane


def footprint_thickness(points: np.ndarray, plane: Plane) -> float:
    """Thickness (m) of ``points``' projection on ``plane``: the 2nd-98th percentile span across
    the projection's principal axis (its minor extent)."""
    uv = np.asarray(points, float) @ plane_basis(plane.normal).T
    if len(uv) < 3:
        return 0.0
    centred = uv - uv.mean(axis=0)
    _, vecs = np.linalg.eigh(centred.T @ centred)
    lo, hi = np.percentile(centred @ vecs[:, 0], [2.0, 98.0])  # eigh: ascending, column 0 = minor axis
    return float(hi - lo)


def merge_slivers(xyz: np.ndarray, ids: np.ndarray, plane: Plane, max_thickness: float, gap: float = 0.01,
                  min_points: int = 1) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Relabel sliver segments of ``ids`` (one id per row of ``xyz``, < 0 unassigned) as their neighbour.

    Returns the new ids and the merges done as ``(sliver id, into id)``, thinnest first. Segments
    with fewer than ``min_points`` points are left alone (perception drops them anyway).
    """
    ids = np.asarray(ids).copy()
    if max_thickness <= 0 or len(ids) == 0:
        return ids, []
    segs = [int(s) for s in np.unique(ids) if s >= 0]
    if len(segs) < 2:
        return ids, []
    thin = []
    for s in segs:
        rows = np.flatnonzero(ids == s)
        if len(rows) >= min_points:
            t = footprint_thickness(xyz[rows], plane)
            if t < max_thickness:
                thin.append((t, s))
    merges: list[tuple[int, int]] = []
    if not thin:
        return ids, merges
    pts = np.asarray(xyz, float)
    segmented = np.flatnonzero(ids >= 0)
    box = pts[segmented]
    reach = gap * (1.0 + 1e-9) + 1e-12  # the box test must not miss a pair at exactly gap (rounding)
    for _, s in sorted(thin):
        rows = np.flatnonzero(ids == s)
        if len(rows) == 0:
            continue
        # Only segmented points in the sliver's bounding box grown by gap can be within gap of it: the k-d
        # tree is built on those (a few hundred) instead of the whole cloud. Every (sliver point, point)
        # pair within gap comes as arrays: the same pairs as one query_ball_point per point on every point.
        sliver = pts[rows]
        lo, hi = column_min(sliver) - reach, column_max(sliver) + reach
        inside = (box[:, 0] >= lo[0]) & (box[:, 0] <= hi[0])  # per column: axis-1 reductions of (N, 3) are slow
        for j in (1, 2):
            inside &= (box[:, j] >= lo[j]) & (box[:, j] <= hi[j])
        near = segmented[inside]
        pairs = cKDTree(pts[rows]).sparse_distance_matrix(cKDTree(pts[near]), gap, output_type="ndarray")
        hits = ids[near[pairs["j"]]]
        hits = hits[hits != s]
        if len(hits) == 0:
            continue
        target = int(np.bincount(hits).argmax())
        ids[ids == s] = target
        merges.append((s, target))
    return ids, merges
