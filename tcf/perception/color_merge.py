"""Merge touching segments of one colour: the colour cue used for merging, as the split uses it for cutting.

Why: on real depth frames LCCP cuts one object at concave or noisy seams that are no object
boundary: a bowl's inside from its outside at the rim, a cup's handle, the two faces of a printed
box seen under a noisy edge (mOSD learn: 12 extra segments of 40 objects with ``perception=real``
without this step). Those pieces touch and have one colour; two objects touching each other
usually do not. No library offers a merge of given segments by colour (PCL's colour region
growing and open3d's clusterings start from points), so it is written here on scipy's k-d tree:

1. each segment's colour is the median CIE (a*, b*) chroma of its usable pixels
   (:func:`tcf.perception.color_split.chroma`, lightness left out);
2. two segments touch when a point of one lies within ``gap`` of a point of the other;
3. touching segments whose chromas are less than ``max_delta`` apart are merged, the closest pair
   first, the merged segment's chroma recomputed (so a chain of slowly changing colours does not
   merge a whole pile).

Two touching objects of one colour stay merged by this step (the geometry has to separate
them), so it is off by default (``perception.merge_color_delta=0``, tcf's simulated scenes give
touching objects of random colours) and on in ``perception=real``. Frames and units: the points'
frame, metres; colours uint8 RGB.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from tcf.perception.color_split import chroma


def segment_chroma(ab: np.ndarray, usable: np.ndarray, members: np.ndarray) -> np.ndarray | None:
    """Median (a*, b*) of the usable points among ``members`` (indices), None when none is usable."""
    ok = members[usable[members]]
    return np.median(ab[ok], axis=0) if len(ok) else None


def merge_by_color(
    xyz: np.ndarray, rgb: np.ndarray | None, ids: np.ndarray, max_delta: float, gap: float,
) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Segment ids (N,) after merging touching segments of one chroma; returns them and the merged
    ``(kept, absorbed)`` pairs of input ids. ``xyz`` (N, 3) m, ``rgb`` (N, 3) uint8 or None (nothing
    merges), ``ids`` -1 unassigned."""
    ids = np.asarray(ids, dtype=np.int32).copy()
    if rgb is None or max_delta <= 0 or len(np.unique(ids[ids >= 0])) < 2:
        return ids, []
    ab, usable = chroma(np.asarray(rgb))
    seg = np.unique(ids[ids >= 0])
    members = {int(s): np.flatnonzero(ids == s) for s in seg}
    colour = {s: segment_chroma(ab, usable, m) for s, m in members.items()}
    rows = np.flatnonzero(ids >= 0)
    tree = cKDTree(xyz[rows])
    pairs = tree.query_pairs(gap, output_type="ndarray")
    a, b = ids[rows[pairs[:, 0]]], ids[rows[pairs[:, 1]]]
    cross = a != b
    touching = {(int(min(x, y)), int(max(x, y))) for x, y in zip(a[cross], b[cross])}
    merged: list[tuple[int, int]] = []
    while touching:
        deltas = [(float(np.linalg.norm(colour[x] - colour[y])), x, y) for x, y in touching
                  if colour[x] is not None and colour[y] is not None]
        deltas = [d for d in deltas if d[0] < max_delta]
        if not deltas:
            break
        _, keep, gone = min(deltas)
        if len(members[gone]) > len(members[keep]):
            keep, gone = gone, keep
        ids[members[gone]] = keep
        members[keep] = np.concatenate([members[keep], members.pop(gone)])
        colour[keep] = segment_chroma(ab, usable, members[keep])
        colour.pop(gone)
        merged.append((keep, gone))
        touching = {(min(keep if x == gone else x, keep if y == gone else y),
                     max(keep if x == gone else x, keep if y == gone else y))
                    for x, y in touching if {x, y} != {keep, gone}}
        touching = {(x, y) for x, y in touching if x != y}
    return ids, merged
