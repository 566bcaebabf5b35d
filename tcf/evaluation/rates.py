"""Rates with their count and a 95 % interval, so "30/30" and "29/30" read as what they are.

Episode outcomes are chaotic in the sensor noise and every threshold (README "Measured"), and
last bits still differ between CPUs in perception's BLAS products: a rate over 30 seeds is a
sample. :func:`wilson_interval` is the Wilson score interval of a binomial proportion (good at
0 and n successes, where the normal approximation collapses to a point); :func:`rate_text`
writes a rate as ``29/30 (96.7 %, 95 % CI 83.3-99.4 %)``.
"""

from __future__ import annotations

import math

__all__ = ["rate_text", "wilson_interval"]


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval (lower, upper) of ``successes`` out of ``n`` (fractions in [0, 1]).

    ``z`` is the normal quantile (1.96: 95 %). ``n == 0`` gives (0, 1): nothing is known.
    Raises ``ValueError`` unless 0 <= successes <= n.
    """
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be within 0..n, got {successes} of {n}")
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    lower = 0.0 if successes == 0 else max(0.0, centre - half)  # exact at the edges (no rounding)
    upper = 1.0 if successes == n else min(1.0, centre + half)
    return lower, upper


def rate_text(successes: int, n: int) -> str:
    """``"29/30 (96.7 %, 95 % CI 83.3-99.4 %)"``: the count, the rate and its Wilson 95 % interval."""
    lo, hi = wilson_interval(successes, n)
    rate = f"{100 * successes / n:.1f} %" if n else "n/a"
    return f"{successes}/{n} ({rate}, 95 % CI {100 * lo:.1f}-{100 * hi:.1f} %)"
