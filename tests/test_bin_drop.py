"""Where a grasped object is released: the lowest spot of the captured pile (tcf.bin_drop)."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.bin_drop import BinMemory, bin_inside, drop_spot, pile_heights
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


def test_an_empty_bin_takes_the_object_in_its_first_corner_on_the_floor() -> None:
    lo, _, floor = bin_inside(BIN)
    spot = drop_spot(BIN, floor_points(), 0.05, 0.05)
    assert np.allclose(spot.xy, lo + 0.025, atol=0.006)
    assert spot.pile_top == pytest.approx(floor)
    inset = drop_spot(BIN, floor_points(), 0.05, 0.05, inset=0.02)  # room for the fingers
    assert np.allclose(inset.xy, lo + 0.045, atol=0.006)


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


def seen_strip(b: BinSpec = BIN) -> np.ndarray:
    """What the default Kinect sees of the bin: a 5 cm strip of floor along one wall (84 % unseen)."""
    pts = floor_points(b)
    lo = bin_inside(b)[0]
    return pts[pts[:, 0] < lo[0] + 0.05]


def test_unseen_cells_are_as_high_as_what_was_released_there() -> None:
    memory = BinMemory(BIN)
    lo, hi, floor = bin_inside(BIN)
    spots = []
    for _ in range(6):  # six 6 cm blocks, 1.5 cm from the walls: one layer of 2 x 3, no tower
        spot = drop_spot(BIN, seen_strip(), 0.06, 0.06, unseen=memory.heights, inset=0.015)
        spots.append(spot)
        memory.add(spot, 0.06, 0.06, 0.06)
    assert all(s.pile_top == pytest.approx(floor) for s in spots)
    centres = np.array([s.xy for s in spots])
    gaps = np.abs(centres[:, None] - centres[None]).max(axis=-1) + np.eye(len(spots))
    assert gaps.min() >= 0.06 + 2 * memory.margin - 1e-9  # no two footprints overlap, margins included
    assert np.all(centres >= lo + 0.045 - 1e-9) and np.all(centres <= hi - 0.045 + 1e-9)
    # The seventh block has no floor left: it goes on top of a released one, not onto the rim.
    spot = drop_spot(BIN, seen_strip(), 0.06, 0.06, unseen=memory.heights, inset=0.015)
    assert spot.pile_top == pytest.approx(floor + 0.06)


def test_without_a_memory_the_strip_counts_as_full_to_the_rim() -> None:
    spot = drop_spot(BIN, seen_strip(), 0.06, 0.06)
    assert spot.pile_top == BIN.rim_height


def test_unseen_heights_of_the_wrong_grid_are_refused() -> None:
    with pytest.raises(ValueError, match="grid"):
        pile_heights(BIN, floor_points(), unseen=np.zeros((3, 3)))
