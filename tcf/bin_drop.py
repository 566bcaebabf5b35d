"""Where to release a grasped object over the bin: the lowest free spot of the pile.

The thesis drops every object at one pose, ``loop.drop_height`` above the bin's centre.
Blocks released there stack into a tower that the next drop knocks over the rim (packed
scenes of 9 blocks: 20 of 54 objects lost, docs/actions.md). Here the pile is a height map
of the bin's inside on a ``cell`` grid: the highest captured point per cell (the points over
the bin's outline), and the object's footprint (its long side along the bin's long side)
slid over the inside, clear of the walls by the opening fingers, to the place where the
highest cell under it is lowest; ties go to the place nearest one corner, so the releases
fill the bin row by row. The release height puts the object's bottom ``clearance`` above
that pile. A hand-written grid search: a few hundred cells, no library does less work.

The Kinect sees only a strip of the default bin (84 % of its cells get no point), so the
capture alone cannot tell where the pile is. The cells it does not see take their height
from :class:`BinMemory`, what this episode released there: the bin is empty at the start,
and every release raises the released object's footprint (grown by ``margin``, for where it
settles) to the pile under it plus the object's height. Without a memory an unseen cell is
as high as the rim (it may be hidden behind the pile or a wall), and over a pile that high
the centre wins the tie: every drop then went to the bin's centre and built a tower there,
which the next lowered object knocked over (packed 7, 6 of 7 losses).

World frame, metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tcf.scenes.spec import BinSpec


@dataclass(frozen=True)
class DropSpot:
    """Where to release: ``xy`` (m, world) of the object's centre, the pile's top under its
    footprint ``pile_top`` (m, world z) and the yaw of its long side (rad, world)."""

    xy: np.ndarray
    pile_top: float
    long_axis_yaw: float


def bin_inside(b: BinSpec) -> tuple[np.ndarray, np.ndarray, float]:
    """The bin's inside: (min x, y), (max x, y) (m, world) and its floor's z (m)."""
    half = np.asarray(b.size[:2], float) / 2 - b.wall
    centre = np.asarray(b.center, float)
    return centre - half, centre + half, float(b.rim_height - b.size[2] + b.wall)


def grid_shape(b: BinSpec, cell: float) -> tuple[int, int]:
    """Cells of the bin's inside along x and y on a ``cell`` (m) grid."""
    lo, hi, _ = bin_inside(b)
    nx, ny = (np.maximum(np.floor((hi - lo) / cell), 1)).astype(int)
    return int(nx), int(ny)


def footprint_half(b: BinSpec, length: float, width: float) -> tuple[float, float]:
    """Half extents (m, world x and y) of a ``length`` x ``width`` footprint laid along the bin's long side."""
    return (length / 2, width / 2) if b.size[0] >= b.size[1] else (width / 2, length / 2)


class BinMemory:
    """What this episode released into the bin: a height map (m, world z) on the bin's ``cell`` grid.

    Starts empty (the floor everywhere); :meth:`add` raises a released object's footprint.
    """

    def __init__(self, b: BinSpec, cell: float = 0.01, margin: float = 0.005) -> None:
        """``margin`` (m): how far around its footprint a released object may settle."""
        self.bin, self.cell, self.margin = b, cell, margin
        self.heights = np.full(grid_shape(b, cell), bin_inside(b)[2])

    def add(self, spot: DropSpot, length: float, width: float, height: float) -> None:
        """An object of ``length`` x ``width`` x ``height`` (m) released at ``spot`` (its long side along the bin's)."""
        lo = bin_inside(self.bin)[0]
        hx, hy = footprint_half(self.bin, length, width)
        half = np.array([hx, hy]) + self.margin
        i0, j0 = np.floor((spot.xy - half - lo) / self.cell).astype(int)
        i1, j1 = np.ceil((spot.xy + half - lo) / self.cell).astype(int)
        nx, ny = self.heights.shape
        block = self.heights[max(i0, 0): min(i1, nx), max(j0, 0): min(j1, ny)]
        np.maximum(block, spot.pile_top + height, out=block)


def pile_heights(b: BinSpec, points: np.ndarray, cell: float = 0.01,
                 unseen: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A height map of the bin's inside from captured ``points`` (N, 3; world, m).

    Returns (heights (nx, ny) in m, world z, the cell centres' (nx, ny, 2) x, y). A cell
    without points takes its height from ``unseen`` (an (nx, ny) map, e.g. :attr:`BinMemory.heights`),
    or is as high as the rim without one (it may be hidden behind the pile or a wall).
    """
    lo, _, floor = bin_inside(b)
    nx, ny = grid_shape(b, cell)
    heights = np.full((nx, ny), -np.inf)
    p = np.asarray(points, float).reshape(-1, 3)
    ij = np.floor((p[:, :2] - lo) / cell).astype(int)
    inside = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny) & np.isfinite(p[:, 2])
    np.maximum.at(heights, (ij[inside, 0], ij[inside, 1]), p[inside, 2])
    hidden = np.isneginf(heights)
    if unseen is None:
        heights[hidden] = float(b.rim_height)
    else:
        if np.shape(unseen) != (nx, ny):
            raise ValueError(f"unseen heights have shape {np.shape(unseen)}, the bin's {cell} m grid is {(nx, ny)}")
        heights[hidden] = np.asarray(unseen, float)[hidden]
    heights = np.maximum(heights, floor)
    xs = lo[0] + (np.arange(nx) + 0.5) * cell
    ys = lo[1] + (np.arange(ny) + 0.5) * cell
    return heights, np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1)


def drop_spot(b: BinSpec, points: np.ndarray, length: float, width: float, cell: float = 0.01,
              unseen: np.ndarray | None = None, inset: float = 0.0) -> DropSpot:
    """The spot of the bin's inside whose pile is lowest under an object ``length`` x ``width`` (m).

    The object's long side goes along the bin's long side, its footprint at least ``inset`` (m)
    from the walls (room for the opening fingers); an object larger than that is centred on
    the axis (the walls bound the search, not the object). ``unseen``: the heights of the cells
    the capture has no point in (see :func:`pile_heights`). Of the equally low spots the one
    nearest the corner at the least x, then y, is taken: the releases fill the bin row by row
    (from the middle out, the default bin held one row of 6 cm blocks, not two); over a pile as
    high as the rim, the one nearest the centre.
    """
    heights, centres = pile_heights(b, points, cell, unseen)
    nx, ny = heights.shape
    along_x = b.size[0] >= b.size[1]
    hx, hy = footprint_half(b, length, width)

    def cells(half: float) -> int:  # cells either side of its centre's cell that a footprint overlaps
        return int(np.ceil(half / cell + 0.5)) - 1

    kx, ky = cells(hx), cells(hy)
    wx, wy = cells(hx + inset), cells(hy + inset)  # and its room to the walls
    best: tuple[float, float, int, int] | None = None
    centre = np.asarray(b.center, float)
    for i in range(min(wx, (nx - 1) // 2), max(nx - wx, (nx + 1) // 2)):
        for j in range(min(wy, (ny - 1) // 2), max(ny - wy, (ny + 1) // 2)):
            top = float(heights[max(i - kx, 0): i + kx + 1, max(j - ky, 0): j + ky + 1].max())
            # Over a pile as high as the rim (or a bin not seen at all) the centre is safest.
            centred = float(np.linalg.norm(centres[i, j] - centre)) if top >= b.rim_height else 0.0
            key = (round(top, 3), centred, i, j)
            if best is None or key < best:
                best = key
    assert best is not None
    _, _, i, j = best
    return DropSpot(centres[i, j].copy(), float(heights[max(i - kx, 0): i + kx + 1, max(j - ky, 0): j + ky + 1].max()),
                    0.0 if along_x else float(np.pi / 2))
