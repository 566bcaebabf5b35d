"""tcf.sim.base.present_ids (the body ids a rendered segmentation shows) agrees with np.unique."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.sim.base import present_ids


@pytest.mark.parametrize(
    "seg",
    [
        pytest.param(np.random.default_rng(0).integers(-1, 9, (48, 64)).astype(np.int32), id="bodies-and-background"),
        pytest.param(np.full((4, 4), 5, np.int32), id="one-body"),
        pytest.param(np.array([[-1, 2**30]], np.int32), id="wide-range-falls-back-to-unique"),
        pytest.param(np.zeros((0, 0), np.int32), id="empty"),
        pytest.param(np.array([[-3, -1, 7]], np.int64), id="negative-ids"),
    ],
)
def test_present_ids_are_the_sorted_distinct_values(seg: np.ndarray) -> None:
    assert present_ids(seg) == sorted(set(np.unique(seg).tolist()))
