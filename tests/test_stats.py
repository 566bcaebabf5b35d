"""tcf.stats: order statistics equal to numpy's, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.stats import median


def test_median_is_numpys_to_the_bit() -> None:
    rng = np.random.default_rng(0)
    for n in [1, 2, 3, 4, 5, 10, 11, 999, 1000]:
        for _ in range(20):
            a = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3)
            for values in (a, np.round(a, 2), a.reshape(-1, 1)):  # ties; a column
                assert median(values) == float(np.median(values))
    assert np.isnan(median(np.array([1.0, np.nan, 2.0])))
    with pytest.warns(RuntimeWarning):
        assert np.isnan(median(np.zeros(0)))
