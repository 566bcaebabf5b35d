"""Order statistics of 1-D samples without numpy's generic machinery: the same values, bit for bit.

``np.median`` handles any axis, masked arrays and overwrite options, ~20 us of Python per call
whatever the size; state generation takes a median of a few thousand heights per object.
"""

from __future__ import annotations

import numpy as np


def median(values: object) -> float:
    """``float(np.median(values))`` of the flattened ``values``: the middle order statistic, or
    the mean of the two middle ones (a NaN among them gives nan, and no values numpy's nan)."""
    a = np.asarray(values, dtype=np.float64).ravel()
    n = a.size
    if n == 0:
        return float(np.median(a))  # numpy's warning and nan
    half = n // 2
    # the largest too, as np.median does: NaN sorts last, so a NaN sample shows there
    part = np.partition(a, [half - 1, half, n - 1] if n % 2 == 0 else [half, n - 1])
    if np.isnan(part[-1]):
        return float("nan")
    return float(part[half]) if n % 2 else float((part[half - 1] + part[half]) / 2.0)
