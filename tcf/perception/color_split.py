"""Split segments that hold two differently coloured objects.

Why: LCCP (like the thesis's PCL pipeline) is geometric only, and two objects standing side by
side with tops at the same height, or a cylinder against a box, often meet along a convex or
flat seam it cannot cut. Such a merged segment is usually too wide for the gripper, and pushing
it moves both objects together, so an episode pushes it until its step limit (seen on most
failed default-scene episodes: two objects on the table, one segment). The camera's colour
tells them apart. No library provides this post-step (PCL's colour-based region growing and
open3d's clusterings work on whole clouds, not as a check of a geometric segment), so it is
written here from scipy's k-means and k-d tree:

1. the segment's colours go to CIE L*a*b* (OpenCV) and only the chroma (a*, b*) is clustered,
   so shading (darker side faces) and the scenes' brightness textures do not split an object;
   saturated white pixels (a specular highlight) and near-black ones, whose chroma means
   nothing, are left out of the clustering (and go to the nearest part in step 3);
2. k-means with two clusters (seeded); the split is kept only when the cluster means are at
   least ``min_delta`` apart in (a*, b*) and each cluster's largest spatially connected
   component (steps of at most ``gap``: :mod:`tcf.perception.components`) holds at least ``min_points`` points and has a
   footprint at least ``min_thickness`` thick (a highlight, a coloured stripe or a label is
   smaller than an object);
3. every point of the segment goes to the component (of the two) with the nearest point, so
   the parts are spatial, not colour, partitions; each part is tried again, up to
   ``max_parts`` parts per segment;
4. a part that touches another segment of its colour with more than twice its points joins
   it: a fragment of that object (the visible side of a stacked box, which LCCP's small-segment
   merge had given to the box below), not an object of its own.

On the default scene's simulated Kinect frames (PyBullet, textured) a lone object's two k-means
groups (lit top against shaded sides) are at most 22 apart in a*b* (the yellow box), merged
pairs at least 46 (an orange and a dark red box): ``perception.split_color_delta`` 30 lies
between. A uniformly coloured object is not split, whatever its shape; two touching objects of the
same colour stay merged (the geometry has to separate them). Multi-coloured objects (a printed
box) can be split: set ``perception.split_color_delta`` to 0 for such scenes.

Frames and units: the points' frame (``world`` for a capture), metres; colours uint8 RGB.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.cluster.vq import kmeans2
from scipy.spatial import cKDTree

from tcf.perception.components import radius_components
from tcf.perception.slivers import footprint_thickness
from tcf.plane import Plane

# Pixels whose three channels are all at least this (of 255) are saturated white: their colour is the
# light's (a specular highlight). One or two clipped channels (a bright yellow) still carry the hue.
SATURATED = 250
# Pixels darker than this CIE lightness (of 100) have no reliable chroma.
MIN_LIGHTNESS = 8.0


def chroma(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CIE (a*, b*) of uint8 RGB colours (N, 3) -> (N, 2) float, and (N,) bool: the chroma is usable
    (neither saturated nor near black)."""
    import cv2

    rgb = np.asarray(rgb, np.uint8).reshape(-1, 3)
    lab = cv2.cvtColor(rgb.astype(np.float32).reshape(-1, 1, 3) / 255.0, cv2.COLOR_RGB2Lab).reshape(-1, 3)
    darkest = np.minimum(np.minimum(rgb[:, 0], rgb[:, 1]), rgb[:, 2])  # per column: axis-1 reductions are slow
    usable = (darkest < SATURATED) & (lab[:, 0] >= MIN_LIGHTNESS)
    return lab[:, 1:].astype(np.float64), usable


def _largest_component(xyz: np.ndarray, gap: float) -> np.ndarray:
    """Indices into ``xyz`` of its largest set of points connected by steps of at most ``gap`` (m); ties: the
    one with the lowest first index."""
    comp = radius_components(xyz, gap)
    return np.flatnonzero(comp == np.bincount(comp).argmax())


class _Splitter:
    """The recursive two-way colour split of one cloud's segments (see the module docstring)."""

    def __init__(self, xyz: np.ndarray, rgb: np.ndarray, plane: Plane, min_delta: float, gap: float,
                 min_thickness: float, min_points: int, seed: int) -> None:
        self.xyz = np.asarray(xyz, float)
        self.ab, self.usable = chroma(rgb)
        self.plane = plane
        self.min_delta, self.gap, self.min_thickness = min_delta, gap, min_thickness
        self.min_points = min_points
        self.rng = np.random.default_rng(seed)

    def mean_chroma(self, rows: np.ndarray) -> np.ndarray:
        """Mean (a*, b*) of the usable colours of ``rows`` (all of them when none is usable)."""
        use = rows[self.usable[rows]]
        return self.ab[use if len(use) else rows].mean(axis=0)

    def two_cores(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """The two colour components of segment rows ``rows`` (input rows), or None when it is one colour."""
        use = rows[self.usable[rows]]
        if len(use) < 2 * self.min_points:
            return None
        ab = self.ab[use]
        # One colour when fewer than min_points points are min_delta / 2 from the median colour: two
        # groups min_delta apart with min_points points each would put one of them that far.
        off = ab - np.median(ab, axis=0)
        if np.sort(np.sqrt(off[:, 0] ** 2 + off[:, 1] ** 2))[-self.min_points] < 0.5 * self.min_delta:
            return None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # an empty cluster: the group sizes below reject it
            # chroma of uint8 colours is finite: scipy's finiteness checks (every iteration) cost ~10 % of the call
            centres, label = kmeans2(ab, 2, minit="++", seed=self.rng, check_finite=False)
        if np.linalg.norm(centres[0] - centres[1]) < self.min_delta:
            return None
        cores = []
        for k in (0, 1):
            members = use[label == k]
            if len(members) < self.min_points:
                return None
            core = members[_largest_component(self.xyz[members], self.gap)]
            if len(core) < self.min_points or footprint_thickness(self.xyz[core], self.plane) < self.min_thickness:
                return None
            cores.append(core)
        return cores[0], cores[1]

    def parts(self, rows: np.ndarray, budget: int) -> list[np.ndarray]:
        """``rows`` cut into at most ``budget`` parts of one colour each (input rows per part)."""
        if budget < 2:
            return [rows]
        cores = self.two_cores(rows)
        if cores is None:
            return [rows]
        # distances only (sliding-midpoint trees: the same exact distances, cheaper to build, as in the outlier filter)
        d0, _ = cKDTree(self.xyz[cores[0]], balanced_tree=False).query(self.xyz[rows])
        d1, _ = cKDTree(self.xyz[cores[1]], balanced_tree=False).query(self.xyz[rows])
        first, second = rows[d0 <= d1], rows[d0 > d1]
        head = self.parts(first, budget - 1)
        return head + self.parts(second, budget - len(head))


def split_by_color(xyz: np.ndarray, rgb: np.ndarray | None, ids: np.ndarray, plane: Plane, min_delta: float,
                   gap: float = 0.01, min_thickness: float = 0.02, min_points: int = 100, max_parts: int = 4,
                   seed: int = 0) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Relabel the segments of ``ids`` (one id per row of ``xyz``, < 0 unassigned) that hold objects of
    different colours (``rgb``, uint8 per row) as one segment per colour.

    ``min_delta`` is the least CIE a*b* distance between two parts' mean colours (0: off), ``gap``
    (m) the step that connects a part's points, ``min_thickness`` (m) its least footprint thickness
    on ``plane``, ``min_points`` its least point count, ``max_parts`` the most parts per segment;
    ``seed`` seeds the k-means. Returns the new ids (new segments get ids above the largest) and
    the splits done as ``(segment id, number of parts)``, not counting the fragments that joined
    another segment of their colour (step 4 of the module docstring).
    """
    ids = np.asarray(ids).copy()
    if rgb is None or min_delta <= 0 or len(ids) == 0:
        return ids, []
    splitter = _Splitter(xyz, rgb, plane, min_delta, gap, min_thickness, min_points, seed)
    next_id = int(ids.max()) + 1
    pieces: list[tuple[np.ndarray, int]] = []  # (rows, the segment they were cut from)
    for s in [int(s) for s in np.unique(ids) if s >= 0]:
        parts = splitter.parts(np.flatnonzero(ids == s), max_parts)
        if len(parts) > 1:
            for part in parts[1:]:
                ids[part] = next_id
                next_id += 1
            pieces += [(part, s) for part in parts]
    if not pieces:
        return ids, []
    rejoined = _rejoin_fragments(splitter, ids, pieces)
    left: dict[int, int] = {}
    for k, (_, origin) in enumerate(pieces):
        left[origin] = left.get(origin, 0) + (k not in rejoined)
    return ids, [(origin, n) for origin, n in left.items() if n > 1]


def _rejoin_fragments(splitter: _Splitter, ids: np.ndarray, pieces: list[tuple[np.ndarray, int]]) -> set[int]:
    """Give each cut-off piece, in place, to the segment it touches most (the most piece points whose
    nearest point of another segment is within ``gap``) when that segment is of the piece's colour
    (mean chroma closer than ``min_delta``) and has more than twice its points: a fragment of that
    object, not an object (the side of a stacked box, cut off the box below it, whose own top LCCP
    kept apart). Returns the indices of the pieces rejoined."""
    rejoined: set[int] = set()
    trees: dict[int, tuple[cKDTree, np.ndarray]] = {}  # per origin: the points of every other segment
    for k in sorted(range(len(pieces)), key=lambda k: len(pieces[k][0])):
        rows, origin = pieces[k]
        if origin not in trees:
            outside = np.flatnonzero((ids >= 0) & ~np.isin(ids, [int(ids[r[0]]) for r, o in pieces if o == origin]))
            trees[origin] = (cKDTree(splitter.xyz[outside]), outside)
        tree, outside = trees[origin]
        if len(outside) <= 2 * len(rows):
            continue
        dist, nearest = tree.query(splitter.xyz[rows], distance_upper_bound=splitter.gap)
        touched = ids[outside[nearest[np.isfinite(dist)]]]
        if len(touched) == 0:
            continue
        target = int(np.bincount(touched).argmax())
        members = np.flatnonzero(ids == target)
        if len(members) <= 2 * len(rows):
            continue
        if np.linalg.norm(splitter.mean_chroma(rows) - splitter.mean_chroma(members)) < splitter.min_delta:
            ids[rows] = target
            rejoined.add(k)
    return rejoined
