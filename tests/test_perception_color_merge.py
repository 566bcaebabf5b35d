"""Touching segments of one colour merge (tcf.perception.color_merge); other colours, or a gap, keep them apart."""

from __future__ import annotations

import numpy as np

from tcf.perception.color_merge import merge_by_color


def _slab(x0: float, n: int = 200, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(x0, x0 + 0.04, n), rng.uniform(0, 0.04, n), rng.uniform(0, 0.04, n)])


def test_touching_pieces_of_one_colour_merge_and_others_stay() -> None:
    # segments 0 and 1 touch and are both red; 2 touches 1 but is blue; 3 is red but 5 cm away from 2
    xyz = np.vstack([_slab(0.0), _slab(0.04, seed=1), _slab(0.08, seed=2), _slab(0.17, seed=3)])
    red, blue = [200, 30, 30], [30, 30, 200]
    rgb = np.array([red] * 400 + [blue] * 200 + [red] * 200, np.uint8)
    shade = np.repeat(np.linspace(0.9, 1.0, 4), 200)[:, None]  # faces lit a little differently
    rgb = (rgb * shade).astype(np.uint8)
    ids = np.repeat(np.arange(4), 200).astype(np.int32)
    ids[5] = -1  # an unassigned point stays unassigned
    out, merged = merge_by_color(xyz, rgb, ids, max_delta=8.0, gap=0.01)
    assert len(merged) == 1 and set(merged[0]) == {0, 1}
    assert len(np.unique(out[:400][out[:400] >= 0])) == 1 and out[5] == -1
    assert len({out[0], out[450], out[650]}) == 3
    assert (merge_by_color(xyz, rgb, ids, 0.0, 0.01)[0] == ids).all()  # 0: off
    assert (merge_by_color(xyz, None, ids, 8.0, 0.01)[0] == ids).all()  # no colour: nothing to go by
