"""tcf.stats: order statistics equal to numpy's, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.stats import median, percentile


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


def test_percentile_is_numpys_to_the_bit() -> None:
    rng = np.random.default_rng(1)
    for n in [1, 2, 3, 7, 50, 51, 1000]:
        for q in (0.0, 2.0, 2.5, 50.0, 97.3, 100.0):
            for _ in range(10):
                a = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3)
                for values in (a, np.round(a, 1)):
                    assert percentile(values, q) == float(np.percentile(values, q))
    assert np.isnan(percentile(np.array([1.0, np.nan, 2.0]), 2.0))
