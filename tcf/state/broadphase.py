"""Broad phase: separating-axis bounds on placed convex vertex sets, vectorised with numpy.

Every placed shape (object hull, gripper piece at a pose; vertices in ``world``, m) is
projected once onto a shared set of unit axes: the table normal and every object's and
gripper pose's horizontal axes. For two convex sets the separation of their projections
on any unit axis is a lower bound of their Euclidean distance, so

* a pair whose bound exceeds a margin (0 for collision, the grasp clearance, the safe
  distance n of the push cost) cannot matter and costs no narrow-phase query;
* for a shape translated by ``t * d`` the projections shift by ``t * (u . d)``, so the set of
  ``t`` where a pair may matter is an interval per axis, and their intersection is the one
  interval of push lengths where the narrow phase is needed.

With box-like objects and the boxes of the gripper model the axes include every face
normal of both shapes, so the bound is the exact separating-axis test for vertical prisms.
"""

from __future__ import annotations

import math

import numpy as np

_PARALLEL = 1e-12  # |u . d| below this: the axis does not see the translation


def unique_axes(axes: np.ndarray, tol: float = 1e-7) -> np.ndarray:
    """Unit axes (K, 3) without duplicates (u and -u are the same axis), in order of first appearance."""
    return unique_axes_index(axes, tol)[0]


def unique_axes_index(axes: np.ndarray, tol: float = 1e-7) -> tuple[np.ndarray, np.ndarray]:
    """:func:`unique_axes` and, for each input row, the index of its axis among them ((M,) int)."""
    a = np.asarray(axes, float)
    a = a / np.linalg.norm(a, axis=1, keepdims=True)
    # canonical sign: first clearly non-zero component positive
    first = np.argmax(np.abs(a) > 1e-9, axis=1)
    sign = np.sign(a[np.arange(len(a)), first])
    a = a * sign[:, None]
    key = np.round(a / tol).astype(np.int64)
    # Equal keys grouped by one stable lexicographic sort (np.unique(axis=0) does the same through a
    # structured view, ~5x the cost at a few hundred rows); each group's first row is its first
    # appearance, and the groups are then numbered in the order of first appearance.
    perm = np.lexsort(key.T[::-1])
    ordered = key[perm]
    new_group = np.ones(len(perm), dtype=bool)
    new_group[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    group = np.cumsum(new_group) - 1  # group of each sorted row
    first = perm[new_group]  # each group's first appearance (the sort is stable)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    inverse = np.empty(len(perm), dtype=np.int64)
    inverse[perm] = rank[group]
    return a[first[order]], inverse


def project_sets(vertex_sets: list[np.ndarray], axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Projection intervals of each vertex set on each axis: ``lo``, ``hi`` of shape (S, K) (m)."""
    sizes = np.fromiter((len(v) for v in vertex_sets), dtype=np.int64, count=len(vertex_sets))
    proj = np.concatenate(vertex_sets) @ axes.T
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    return np.minimum.reduceat(proj, starts, axis=0), np.maximum.reduceat(proj, starts, axis=0)


# Elementwise work on arrays above this many elements runs in slices of leading rows: every
# temporary of a large array is fresh memory the kernel must fault in (measured: a (616, 73)
# sweep, 16 objects' open-gripper candidates, took 1.6 ms whole and ~0.4 ms in slices).
CHUNK = 8192


def _in_row_slices(fn, arrays: tuple, *scalars: float) -> tuple[np.ndarray, ...]:
    """``fn(*arrays, *scalars)`` (elementwise over broadcast leading dims, reduced over the last)
    computed on slices of the leading axis when the broadcast is large; the same values."""
    shape = np.broadcast(*arrays).shape  # the C broadcast object: np.broadcast_shapes costs ~5x more
    size = math.prod(shape)
    if size <= CHUNK or len(shape) < 2 or shape[0] < 2:
        return fn(*arrays, *scalars)
    step = max(1, CHUNK * shape[0] // size)
    nd, n = len(shape), shape[0]
    parts = []
    for start in range(0, n, step):
        rows = slice(start, start + step)
        parts.append(fn(*(a[rows] if np.ndim(a) == nd and np.shape(a)[0] == n else a for a in arrays), *scalars))
    return tuple(np.concatenate(p) for p in zip(*parts))


def separation(alo: np.ndarray, ahi: np.ndarray, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """Lower bound (m) of the distance between sets with projections ``a`` and ``b`` (broadcast over
    leading dims, axes last); <= 0 when no axis separates them."""
    return _in_row_slices(_separation, (alo, ahi, blo, bhi))[0]


def _separation(alo: np.ndarray, ahi: np.ndarray, blo: np.ndarray, bhi: np.ndarray) -> tuple[np.ndarray]:
    return (np.maximum(blo - ahi, alo - bhi).max(axis=-1),)  # methods: np.max's wrapper costs ~1 us a call


def sweep_interval(
    mlo: np.ndarray, mhi: np.ndarray, s: np.ndarray, blo: np.ndarray, bhi: np.ndarray, margin: float
) -> tuple[np.ndarray, np.ndarray]:
    """Interval ``[t_lo, t_hi]`` of translations ``t`` (m) along a direction where the moving set
    (projections ``mlo``, ``mhi``, shifted by ``t * s`` with ``s = axes . d``) may come within
    ``margin`` of the fixed set ``b``. Broadcasts over leading dims (axes last); empty when
    ``t_lo > t_hi``.
    """
    return _in_row_slices(_sweep_interval, (mlo, mhi, s, blo, bhi), margin)


def _sweep_interval(
    mlo: np.ndarray, mhi: np.ndarray, s: np.ndarray, blo: np.ndarray, bhi: np.ndarray, margin: float
) -> tuple[np.ndarray, np.ndarray]:
    upper_gap = bhi + margin - mlo  # need  t * s <= upper_gap
    lower_gap = blo - margin - mhi  # need  t * s >= lower_gap
    moving = np.abs(s) > _PARALLEL
    safe = np.where(moving, s, 1.0)
    a, b = upper_gap / safe, lower_gap / safe
    # upper_gap >= lower_gap (also in floating point: every rounding here is monotone), so the
    # axis's interval is [b, a] for s > 0 and [a, b] for s < 0: its ends are min and max. Not a
    # select on the sign of s: np.where on a mask that random costs ~15x an add.
    t_hi_ax = np.where(moving, np.maximum(a, b), np.inf)
    t_lo_ax = np.where(moving, np.minimum(a, b), -np.inf)
    # An axis the translation does not see either always overlaps or never does.
    static_ok = (upper_gap >= 0.0) & (lower_gap <= 0.0)
    never = ~moving & ~static_ok
    t_lo_ax = np.where(never, np.inf, t_lo_ax)
    t_hi_ax = np.where(never, -np.inf, t_hi_ax)
    return t_lo_ax.max(axis=-1), t_hi_ax.min(axis=-1)
