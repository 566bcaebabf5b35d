"""Connected components of the points closer than a radius: exact, without the full list of pairs.

The colour split (:mod:`tcf.perception.color_split`) needs, for a group of a few thousand points,
the parts connected by steps of at most ``radius`` (1 cm). scipy's ``cKDTree.query_pairs`` gives
every pair within the radius: at the simulated Kinect's ~2 mm spacing that is ~20 pairs per point,
and listing them and building the sparse graph was ~70 % of the colour split's CPU.

The same components from far fewer pairs (scipy's k-d tree and ``connected_components``):

1. the points are binned in cubes of side ``radius / sqrt(3)`` (shrunk by 1e-6): two points of one
   cube are closer than ``radius``, so every cube lies in one component;
2. the cubes' first points (one per cube) closer than ``radius`` join their cubes: each such pair
   is a real edge;
3. every edge not yet used joins two cubes of different components from step 2 at most two cube
   steps apart per axis (``radius`` is 1.73 sides); only the points of such cubes can carry one,
   so the pairs within ``radius`` among those points (a k-d tree of the few points near the
   boundaries between components) complete the graph.

The result is the components of the full graph, labelled as scipy labels that graph (in the order
of each component's first point).
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from tcf.perception.geometry import column_max, column_min

# Cube offsets within reach of a radius of sqrt(3) cube sides: every offset of at most 2 per axis.
_OFFSETS = np.array([d for d in itertools.product(range(-2, 3), repeat=3) if d != (0, 0, 0)], dtype=np.int64)
# Cubes whose neighbour lookups are done at once (8192 x 124 int64 keys: 8 MB).
_CUBES_PER_BLOCK = 8192


def _components(n: int, pairs: np.ndarray) -> np.ndarray:
    """(n,) component labels of the graph with undirected edges ``pairs`` (E, 2)."""
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def radius_components(points: np.ndarray, radius: float) -> np.ndarray:
    """(N,) int label per point of (N, 3) ``points`` (m, any frame): points joined by a chain of steps of at
    most ``radius`` (m, > 0) share a label. Labels are 0..C-1 in the order of each component's first point,
    as ``scipy.sparse.csgraph.connected_components`` labels the graph of all pairs within ``radius``."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = len(pts)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    if not radius > 0:
        raise ValueError(f"radius_components needs a radius > 0 m, got {radius}")
    side = radius / np.sqrt(3.0) * (1.0 - 1e-6)  # a cube's diagonal stays below the radius
    # +2: the neighbours two cubes below the lowest stay at non-negative coordinates; dims leave 2 above.
    cube = np.floor((pts - column_min(pts)) / side).astype(np.int64) + 2
    dims = column_max(cube) + 3
    strides = np.array([dims[1] * dims[2], dims[2], 1], dtype=np.int64)
    keys, first, inverse = np.unique(cube @ strides, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    cubes = len(keys)
    comp = _components(cubes, cKDTree(pts[first]).query_pairs(radius, output_type="ndarray"))
    if comp.max() > 0:
        # Cubes within reach of a cube of another component: only their points can carry the missing edges.
        steps = _OFFSETS @ strides
        boundary = np.zeros(cubes, dtype=bool)
        for a in range(0, cubes, _CUBES_PER_BLOCK):  # (block, 124) lookups at a time: bounded memory
            b = min(a + _CUBES_PER_BLOCK, cubes)
            near = keys[a:b, None] + steps[None, :]
            slot = np.minimum(np.searchsorted(keys, near), cubes - 1)
            boundary[a:b] = ((keys[slot] == near) & (comp[slot] != comp[a:b, None])).any(axis=1)
        rows = np.flatnonzero(boundary[inverse])
        pairs = cKDTree(pts[rows]).query_pairs(radius, output_type="ndarray")
        a, b = comp[inverse[rows[pairs[:, 0]]]], comp[inverse[rows[pairs[:, 1]]]]
        cross = a != b
        if cross.any():
            comp = _components(int(comp.max()) + 1, np.column_stack([a[cross], b[cross]]))[comp]
    label = comp[inverse]
    # Renumber in the order of each component's first point (scipy's order on the full graph).
    _, first_point = np.unique(label, return_index=True)
    rank = np.empty(len(first_point), dtype=np.int64)
    rank[np.argsort(first_point)] = np.arange(len(first_point))
    return rank[label]
