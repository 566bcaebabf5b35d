"""Where to release a grasped object over the bin: the lowest free spot of the pile, as captured.

The thesis drops every object at one pose, ``loop.drop_height`` above the bin's centre.
Blocks released there stack into a tower that the next drop knocks over the rim (packed
scenes of 9 blocks: 20 of 54 objects lost, docs/actions.md). Here the pile is seen in the
iteration's capture (the bin is in view; its points are the ones over its outline): a
height map of the bin's inside on a ``cell`` grid (the highest point per cell; a cell no
point falls in is taken as high as the rim, since it may be hidden), and the object's
footprint (its long side along the bin's long side) slid over the inside, away from the
walls, to the place where the highest cell under it is lowest; ties go to the place
nearest the bin's centre. The release height puts the object's bottom ``clearance`` above
that pile. A hand-written grid search: a few hundred cells, no library does less work.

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


def pile_heights(b: BinSpec, points: np.ndarray, cell: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """A height map of the bin's inside from captured ``points`` (N, 3; world, m).

    Returns (heights (nx, ny) in m, world z, the cell centres' (nx, ny, 2) x, y). A cell
    without points is as high as the rim (it may be hidden behind the pile or a wall).
    """
    lo, hi, floor = bin_inside(b)
    nx, ny = (np.maximum(np.floor((hi - lo) / cell), 1)).astype(int)
    heights = np.full((nx, ny), -np.inf)
    p = np.asarray(points, float).reshape(-1, 3)
    ij = np.floor((p[:, :2] - lo) / cell).astype(int)
    inside = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny) & np.isfinite(p[:, 2])
    np.maximum.at(heights, (ij[inside, 0], ij[inside, 1]), p[inside, 2])
    heights[np.isneginf(heights)] = float(b.rim_height)
    heights = np.maximum(heights, floor)
    xs = lo[0] + (np.arange(nx) + 0.5) * cell
    ys = lo[1] + (np.arange(ny) + 0.5) * cell
    return heights, np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1)


def drop_spot(b: BinSpec, points: np.ndarray, length: float, width: float, cell: float = 0.01) -> DropSpot:
    """The spot of the bin's inside whose pile is lowest under an object ``length`` x ``width`` (m).

    The object's long side goes along the bin's long side; an object larger than the inside
    is centred on that axis (the bin's walls bound the search, not the object).
    """
    heights, centres = pile_heights(b, points, cell)
    nx, ny = heights.shape
    along_x = b.size[0] >= b.size[1]
    hx, hy = (length / 2, width / 2) if along_x else (width / 2, length / 2)
    kx, ky = int(np.ceil(hx / cell)), int(np.ceil(hy / cell))  # cells the footprint covers either side
    best: tuple[float, float, int, int] | None = None
    centre = np.asarray(b.center, float)
    for i in range(min(kx, (nx - 1) // 2), max(nx - kx, (nx + 1) // 2)):
        for j in range(min(ky, (ny - 1) // 2), max(ny - ky, (ny + 1) // 2)):
            top = float(heights[max(i - kx, 0): i + kx + 1, max(j - ky, 0): j + ky + 1].max())
            key = (round(top, 3), float(np.linalg.norm(centres[i, j] - centre)), i, j)
            if best is None or key < best:
                best = key
    assert best is not None
    _, _, i, j = best
    return DropSpot(centres[i, j].copy(), float(heights[max(i - kx, 0): i + kx + 1, max(j - ky, 0): j + ky + 1].max()),
                    0.0 if along_x else float(np.pi / 2))
