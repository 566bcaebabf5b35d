"""Where a grasped object is released: the lowest spot of the captured pile (tcf.bin_drop)."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.bin_drop import bin_inside, drop_spot, pile_heights
from tcf.scenes.spec import BinSpec

BIN = BinSpec()  # centre (0.15, -0.55), 0.20 x 0.30 x 0.15, rim at 0, 1 cm walls


def floor_points(b: BinSpec = BIN, step: float = 0.005) -> np.ndarray:
    lo, hi, floor = bin_inside(b)
    xs, ys = np.arange(lo[0], hi[0], step), np.arange(lo[1], hi[1], step)
    x, y = np.meshgrid(xs, ys, indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), np.full(x.size, floor)])


def block(points: np.ndarray, x0: float, x1: float, y0: float, y1: float, top: float) -> np.ndarray:
    """The points inside [x0, x1] x [y0, y1] raised to ``top`` (an object's top seen from above)."""
    out = points.copy()
    inside = (out[:, 0] >= x0) & (out[:, 0] <= x1) & (out[:, 1] >= y0) & (out[:, 1] <= y1)
    out[inside, 2] = top
    return out


def test_an_empty_bin_takes_the_object_at_its_centre_on_the_floor() -> None:
    spot = drop_spot(BIN, floor_points(), 0.05, 0.05)
    assert np.allclose(spot.xy, BIN.center, atol=0.011)
    assert spot.pile_top == pytest.approx(bin_inside(BIN)[2])


def test_a_tower_at_the_centre_sends_the_next_object_beside_it() -> None:
    # A column of blocks at the centre up to 19 cm above the rim (what the thesis's drop built).
    pts = block(floor_points(), 0.125, 0.175, -0.575, -0.525, 0.19)
    spot = drop_spot(BIN, pts, 0.05, 0.05)
    assert spot.pile_top == pytest.approx(bin_inside(BIN)[2])  # on the floor, not on the tower
    # The 5 cm footprint stays clear of the tower's cells.
    assert max(abs(spot.xy[0] - 0.15), abs(spot.xy[1] + 0.55)) >= 0.05 - 1e-9


def test_a_long_object_lies_along_the_bins_long_side_and_clear_of_the_walls() -> None:
    spot = drop_spot(BIN, floor_points(), 0.15, 0.04)
    assert spot.long_axis_yaw == pytest.approx(np.pi / 2)  # the default bin is long in y
    lo, hi, _ = bin_inside(BIN)
    assert lo[1] + 0.075 - 0.011 <= spot.xy[1] <= hi[1] - 0.075 + 0.011
    wide = BinSpec(size=[0.30, 0.20, 0.15])
    assert drop_spot(wide, floor_points(wide), 0.15, 0.04).long_axis_yaw == 0.0


def test_unseen_cells_count_as_high_as_the_rim_and_a_full_bin_says_so() -> None:
    heights, centres = pile_heights(BIN, np.zeros((0, 3)))
    assert np.all(heights == BIN.rim_height) and centres.shape[-1] == 2
    spot = drop_spot(BIN, np.zeros((0, 3)), 0.05, 0.05)
    assert spot.pile_top == BIN.rim_height and np.allclose(spot.xy, BIN.center, atol=0.011)
    # Half the bin piled 10 cm high, the other half 4 cm: the lower half is chosen.
    lo, hi, floor = bin_inside(BIN)
    pts = block(block(floor_points(), lo[0], hi[0], lo[1], -0.55, -0.05), lo[0], hi[0], -0.55, hi[1], -0.11)
    spot = drop_spot(BIN, pts, 0.05, 0.05)
    assert spot.xy[1] > -0.55 and spot.pile_top == pytest.approx(-0.11)
