"""Sliver segments (thin side faces cut off tall boxes) merge into their box (world, m)."""

from __future__ import annotations

import numpy as np

from tcf.perception.slivers import footprint_thickness, merge_slivers
from tcf.plane import Plane

TABLE = Plane(np.array([0.0, 0.0, 1.0, 0.0]))


def grid(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float, step: float = 0.004) -> np.ndarray:
    xs, ys, zs = (np.arange(a, b + 1e-9, step) if b > a else np.array([a]) for a, b in ((x0, x1), (y0, y1), (z0, z1)))
    return np.stack(np.meshgrid(xs, ys, zs), axis=-1).reshape(-1, 3)


def test_a_side_face_merges_into_its_box_and_real_objects_stay_apart() -> None:
    top = grid(0.50, 0.60, 0.00, 0.04, 0.09, 0.09)  # a 10 x 4 cm box top at 9 cm
    side = grid(0.50, 0.60, -0.006, -0.002, 0.03, 0.088)  # its front face, cut off: 4 mm thick
    other = grid(0.50, 0.56, -0.045, -0.012, 0.05, 0.05)  # a 3.3 cm wide box 1 cm in front
    lonely = grid(0.70, 0.80, 0.20, 0.212, 0.03, 0.03)  # a 1.2 cm thin object alone
    xyz = np.vstack([top, side, other, lonely])
    ids = np.concatenate([np.full(len(p), k) for k, p in enumerate((top, side, other, lonely))])
    assert footprint_thickness(side, TABLE) < 0.01 and footprint_thickness(other, TABLE) > 0.03
    merged, merges = merge_slivers(xyz, ids, TABLE, 0.02, 0.01)
    assert merges == [(1, 0)]
    assert set(np.unique(merged)) == {0, 2, 3}
    assert np.all(merged[len(top):len(top) + len(side)] == 0)
    # off: nothing changes
    same, none = merge_slivers(xyz, ids, TABLE, 0.0)
    assert none == [] and np.array_equal(same, ids)
