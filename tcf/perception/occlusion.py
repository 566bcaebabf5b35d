"""Merge the parts of one object seen on both sides of an occluder (organized camera-frame clouds).

Why: an object behind a nearer one shows as two segments, left and right of the occluder, which
nothing geometric joins (they do not touch). mOSD's ground truth counts them as one object, and
a robot should too: grasping or pushing "one half" plans against an object that is not there
(mOSD learn's occluded objects: 2 of 8 objects below IoU 0.5, each cut in two by a box in front).
No library does this (it needs the image layout and the sensor's viewpoint), so it is written
here on numpy and scipy's k-d tree:

two segments A and B are merged when

1. their median CIE a*b* chromas (:func:`tcf.perception.color_merge.segment_chroma`) are less than
   ``max_delta`` apart, and their nearest points are at most ``max_gap`` (m) apart in 3D;
2. on the image line between those nearest points' pixels, the measured pixels that are neither
   A's nor B's are (at least 80 % of them, and at least 3) points of other segments *nearer the
   sensor* than the straight line from A's point to B's: something stands in front of the gap, so
   the gap is an occlusion, not a space between two objects (pixels without depth, the shadow
   beside an occluder's edge, count neither way).

The sensor's position must be known (the ``camera`` frame's origin, or the cloud's
``viewpoint``, which ``input.extrinsics`` carries into ``world``); the caller passes the pixel of
every point. Merges go closest
pair first, chromas recomputed. Units: metres; colours uint8 RGB.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from tcf.perception.color_merge import segment_chroma
from tcf.perception.color_split import chroma

_MIN_GAP_PIXELS = 3
_MIN_OCCLUDED_SHARE = 0.8


def _line(pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """(K, 2) integer (row, col) pixels of the segment from ``pa`` to ``pb`` (both included)."""
    n = int(np.max(np.abs(pb - pa))) + 1
    t = np.linspace(0.0, 1.0, max(n, 2))
    return np.unique(np.rint(pa[None] + t[:, None] * (pb - pa)[None]).astype(int), axis=0)


def merge_occluded(
    xyz: np.ndarray, rgb: np.ndarray | None, ids: np.ndarray, pixels: np.ndarray, shape: tuple[int, int],
    max_delta: float, max_gap: float, measured: np.ndarray | None = None, sensor: np.ndarray | None = None,
) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Segment ids (N,) after joining same-coloured parts across an occluder; and the ``(kept, absorbed)`` pairs.

    ``xyz`` (N, 3) m, ``sensor`` (3,) the sensor's position in their frame (None: the origin, a camera
    frame), ``rgb`` (N, 3) uint8, ``ids`` (N,) -1
    unassigned, ``pixels`` (N,) the flat pixel index of each point in the ``shape`` (H, W) image,
    ``measured`` (H*W,) bool: the pixel has a depth (None: all have; the shadow a depth sensor leaves
    beside an occluder's edge has none and counts neither way).
    """
    ids = np.asarray(ids, dtype=np.int32).copy()
    if rgb is None or max_delta <= 0 or len(np.unique(ids[ids >= 0])) < 2:
        return ids, []
    xyz = np.asarray(xyz, float) - (np.zeros(3) if sensor is None else np.asarray(sensor, float))  # sensor at 0
    h, w = shape
    image = np.full(h * w, -1, dtype=np.int64)
    image[pixels] = np.arange(len(xyz))  # pixel -> point
    blank = np.zeros(h * w, dtype=bool) if measured is None else ~np.asarray(measured, bool).reshape(-1)
    ab, usable = chroma(np.asarray(rgb))
    members = {int(s): np.flatnonzero(ids == s) for s in np.unique(ids[ids >= 0])}
    colour = {s: segment_chroma(ab, usable, m) for s, m in members.items()}
    trees = {s: cKDTree(xyz[m]) for s, m in members.items()}
    merged: list[tuple[int, int]] = []
    while True:
        best = None
        segs = sorted(members)
        for i, a in enumerate(segs):
            for b in segs[i + 1:]:
                if colour[a] is None or colour[b] is None:
                    continue
                delta = float(np.linalg.norm(colour[a] - colour[b]))
                if delta >= max_delta:
                    continue
                dist, near = trees[a].query(xyz[members[b]], distance_upper_bound=max_gap)
                if not np.isfinite(dist).any():
                    continue
                k = int(np.argmin(dist))
                pa, pb = members[a][near[k]], members[b][k]
                if _occluded(xyz, ids, image, blank, pixels, pa, pb, a, b, w) and (best is None or delta < best[0]):
                    best = (delta, a, b)
        if best is None:
            return ids, merged
        _, keep, gone = best
        if len(members[gone]) > len(members[keep]):
            keep, gone = gone, keep
        ids[members[gone]] = keep
        members[keep] = np.concatenate([members[keep], members.pop(gone)])
        colour[keep] = segment_chroma(ab, usable, members[keep])
        trees[keep] = cKDTree(xyz[members[keep]])
        colour.pop(gone), trees.pop(gone)
        merged.append((keep, gone))


def _occluded(xyz: np.ndarray, ids: np.ndarray, image: np.ndarray, blank: np.ndarray, pixels: np.ndarray,
              pa: int, pb: int, a: int, b: int, width: int) -> bool:
    """Rule 2 of the module docstring for the nearest points ``pa`` of A and ``pb`` of B (point indices)."""
    ra, rb = np.array(divmod(int(pixels[pa]), width)), np.array(divmod(int(pixels[pb]), width))
    line = _line(ra, rb)
    flat = line[:, 0] * width + line[:, 1]
    pts = image[flat]
    seg = np.where(pts >= 0, ids[np.maximum(pts, 0)], -2)
    gap = (seg != a) & (seg != b) & ~blank[flat]
    if gap.sum() < _MIN_GAP_PIXELS:
        return False  # they (nearly) touch in the image: not an occlusion
    front = gap & (seg >= 0)
    if front.sum() < _MIN_OCCLUDED_SHARE * gap.sum():
        return False
    # the line A -> B in 3D at each gap pixel's fraction along the image line: the occluder must be nearer
    frac = np.linalg.norm(line - ra, axis=1) / max(float(np.linalg.norm(rb - ra)), 1e-9)
    behind = np.linalg.norm(xyz[pa][None] + frac[:, None] * (xyz[pb] - xyz[pa])[None], axis=1)
    return bool(np.all(np.linalg.norm(xyz[pts[front]], axis=1) < behind[front]))
