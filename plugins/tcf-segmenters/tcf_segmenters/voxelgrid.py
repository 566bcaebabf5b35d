"""Voxel grids and label bookkeeping shared by the segmenters (numpy only).

All coordinates are metres in the frame of the cloud being segmented; voxels are axis-aligned
cubes of that frame, anchored at the cloud's minimum corner so results do not depend on where
the frame's origin is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The 26 neighbour offsets, in lexicographic order (so offset c and offset 25 - c are opposite).
OFFSETS_26 = np.array(
    [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1) if (dx, dy, dz) != (0, 0, 0)],
    dtype=np.int64,
)
# The 13 offsets of one half (lexicographically positive): each undirected edge is found once.
_HALF_COLUMNS = np.array([c for c, off in enumerate(OFFSETS_26) if tuple(off) > (0, 0, 0)])


# neighbours() uses a dense table while the grid has at most this many cells per voxel (plus a floor): a
# tabletop's prism at 6 mm (8-object bench frames) has ~2.5k voxels in ~60k cells, ~24 per voxel.
_DENSE_CELLS_PER_VOXEL = 400
_DENSE_CELLS_MIN = 4_000_000


@dataclass
class VoxelGrid:
    """The occupied voxels of a cloud.

    Attributes:
        size: voxel edge (m).
        ijk: (V, 3) int64 integer voxel coordinates, sorted by ``keys``.
        keys: (V,) int64 linear keys of ``ijk`` (strictly increasing).
        point_voxel: (N,) int64 voxel index of every input point.
        centroid: (V, 3) mean of each voxel's points (m).
        count: (V,) number of points per voxel.
        dims: (3,) int64 grid extent used to linearise ``ijk`` (with a one-voxel border).
    """

    size: float
    ijk: np.ndarray
    keys: np.ndarray
    point_voxel: np.ndarray
    centroid: np.ndarray
    count: np.ndarray
    dims: np.ndarray

    def __len__(self) -> int:
        return len(self.keys)

    def mean(self, values: np.ndarray) -> np.ndarray:
        """Per-voxel mean of per-point ``values`` (N,) or (N, C)."""
        v = np.asarray(values, dtype=np.float64)
        flat = v.reshape(len(v), -1)
        out = np.stack([np.bincount(self.point_voxel, w, len(self)) for w in flat.T], axis=1) / self.count[:, None]
        return out.reshape((len(self),) + v.shape[1:])

    def lookup(self, ijk: np.ndarray) -> np.ndarray:
        """Voxel index of each integer coordinate in ``ijk`` (M, 3); -1 where unoccupied."""
        inside = np.all((ijk >= 0) & (ijk < self.dims), axis=1)
        keys = _linear(np.where(inside[:, None], ijk, 0), self.dims)
        pos = np.minimum(np.searchsorted(self.keys, keys), len(self.keys) - 1)
        return np.where(inside & (self.keys[pos] == keys), pos, -1)

    def neighbours(self) -> np.ndarray:
        """(V, 26) int64: each voxel's 26-neighbourhood, occupied neighbours' indices, else -1.

        Columns follow :data:`OFFSETS_26`; column ``c`` and column ``25 - c`` are opposite offsets.
        """
        if len(self) == 0:
            return np.empty((0, 26), np.int64)
        cells = int(np.prod(self.dims))
        if cells > _DENSE_CELLS_PER_VOXEL * len(self) + _DENSE_CELLS_MIN:  # sparse: binary search per offset
            return np.stack([self.lookup(self.ijk + off) for off in OFFSETS_26], axis=1)
        # A dense key -> voxel table: one gather per offset instead of a binary search (the same indices; the
        # one-voxel border keeps every neighbour key inside the grid): 0.2 ms instead of 4 on the bench frames.
        table = np.full(cells, -1, dtype=np.int64)
        table[self.keys] = np.arange(len(self), dtype=np.int64)
        steps = (OFFSETS_26[:, 0] * self.dims[1] + OFFSETS_26[:, 1]) * self.dims[2] + OFFSETS_26[:, 2]
        return table[self.keys[:, None] + steps[None, :]]

    def adjacency(self, neighbours: np.ndarray | None = None) -> np.ndarray:
        """(E, 2) int64 undirected edges between 26-adjacent occupied voxels, each edge once.

        ``neighbours`` (from :meth:`neighbours`) avoids recomputing the lookups.
        """
        nb = self.neighbours() if neighbours is None else neighbours
        half = nb[:, _HALF_COLUMNS]
        src, col = np.nonzero(half >= 0)
        return np.stack([src, half[src, col]], axis=1).astype(np.int64)


def column_min(a: np.ndarray) -> np.ndarray:
    """Per-column minimum of a 2D array (``a.min(axis=0)``: the same values, but numpy reduces a tall array along
    axis 0 row by row, ~15x slower on (16k, 3) points)."""
    return np.array([a[:, j].min() for j in range(a.shape[1])], dtype=a.dtype)


def column_max(a: np.ndarray) -> np.ndarray:
    """Per-column maximum of a 2D array (``a.max(axis=0)``, see :func:`column_min`)."""
    return np.array([a[:, j].max() for j in range(a.shape[1])], dtype=a.dtype)


def _linear(ijk: np.ndarray, dims: np.ndarray) -> np.ndarray:
    return (ijk[:, 0] * dims[1] + ijk[:, 1]) * dims[2] + ijk[:, 2]


def voxelize(xyz: np.ndarray, size: float) -> VoxelGrid:
    """Bin finite (N, 3) points (m) into cubes of edge ``size`` (m)."""
    xyz = np.asarray(xyz, dtype=np.float64)
    if len(xyz) == 0:
        none = np.empty(0, np.int64)
        return VoxelGrid(size, np.empty((0, 3), np.int64), none, none, np.empty((0, 3)), np.empty(0), np.ones(3, np.int64))
    # One voxel of border so that neighbour offsets never wrap around the linear key.
    ijk = np.floor((xyz - column_min(xyz)) / size).astype(np.int64) + 1
    dims = column_max(ijk) + 2
    keys, first, inverse, count = np.unique(
        _linear(ijk, dims), return_index=True, return_inverse=True, return_counts=True
    )
    inverse = inverse.reshape(-1)
    centroid = np.stack([np.bincount(inverse, xyz[:, k], len(keys)) for k in range(3)], axis=1) / count[:, None]
    return VoxelGrid(size, ijk[first], keys, inverse, centroid, count.astype(np.float64), dims)


def compact_labels(labels: np.ndarray, min_size: int = 1, max_size: int | None = None) -> np.ndarray:
    """Renumber non-negative ``labels`` (N,) to 0..K-1, largest segment first (ties: lowest old id).

    Segments with fewer than ``min_size`` or more than ``max_size`` members become -1.
    Returns int32.
    """
    labels = np.asarray(labels, dtype=np.int64)
    out = np.full(len(labels), -1, dtype=np.int32)
    valid = labels >= 0
    if not valid.any():
        return out
    ids, inv, counts = np.unique(labels[valid], return_inverse=True, return_counts=True)
    keep = counts >= min_size
    if max_size is not None:
        keep &= counts <= max_size
    order = np.lexsort((ids, -counts))  # by size descending, then by old id: deterministic
    order = order[keep[order]]
    new = np.full(len(ids), -1, dtype=np.int32)
    new[order] = np.arange(len(order), dtype=np.int32)
    out[valid] = new[inv.reshape(-1)]
    return out
