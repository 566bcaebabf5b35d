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


def percentile(values: object, q: float) -> float:
    """``float(np.percentile(values, q))`` (numpy's default, linear interpolation) of the flattened
    ``values``, ``q`` in [0, 100]: numpy's own steps (virtual index ``(n - 1) q / 100``, its two
    order statistics, numpy's lerp), so the same value; a NaN sample gives nan, no values numpy's nan."""
    a = np.asarray(values, dtype=np.float64).ravel()
    n = a.size
    if n == 0 or not 0.0 <= q <= 100.0:
        return float(np.percentile(a, q))  # numpy's warning or error
    virtual = (n - 1) * (q / 100.0)
    if virtual >= n - 1:
        part = np.partition(a, [0, n - 1])
        return float(part[-1])
    below = int(np.floor(virtual))
    part = np.partition(a, sorted({0, n - 1, below, below + 1}))
    if np.isnan(part[-1]):
        return float("nan")
    lo, hi = part[below], part[below + 1]
    gamma = virtual - below
    diff = hi - lo
    return float(hi - diff * (1.0 - gamma)) if gamma >= 0.5 else float(lo + diff * gamma)
