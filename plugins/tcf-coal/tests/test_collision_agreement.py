"""fcl and coal agree: 2000 seeded random pairs of random convex hulls in random poses.

Both checkers build their polytopes from the same scipy hull (tcf_*.hull), so they must
agree on every boolean collision and, where both report a distance above 1e-4 m, on the
distance to 1e-5 m (measured: about 1e-16 m). Inside, fcl reports 0.0 and coal minus the
penetration depth, so only both being <= 0 is compared there.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from tcf.registry import discover
from tcf.testing.collision_contract import random_convex_pairs

pytestmark = [
    pytest.mark.coal,
    pytest.mark.fcl,
    pytest.mark.skipif(
        importlib.util.find_spec("tcf_fcl") is None,
        reason="tcf-fcl is not installed (pip install -e plugins/tcf-fcl): the agreement test needs both checkers",
    ),
]

N_PAIRS = 2000


@pytest.fixture(scope="module")
def results() -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """Per backend: batch collide, batch distance, single collide, single distance."""
    registry = discover(autoload=True)
    data = random_convex_pairs(N_PAIRS, seed=2026, n_vertices=(4, 40), flat_fraction=0.1)
    out = {}
    for name in ("fcl", "coal"):
        checker = registry.create("collision", {"name": name})
        pairs = [(checker.convex(va), pa, checker.convex(vb), pb) for va, pa, vb, pb in data]
        out[name] = (
            checker.collide_many(pairs),
            checker.distance_many(pairs),
            np.array([checker.collide(*p) for p in pairs]),
            np.array([checker.distance(*p) for p in pairs]),
        )
    return out


def test_the_random_pairs_are_a_fair_mix(results: dict) -> None:
    hits = results["coal"][0]
    assert 0.3 < hits.mean() < 0.7, f"{hits.mean():.0%} of the pairs collide"


def test_fcl_and_coal_agree_on_every_collision(results: dict) -> None:
    for batch, single in ((0, 2), (2, 2)):
        fcl_hits, coal_hits = results["fcl"][batch], results["coal"][single]
        differ = np.flatnonzero(fcl_hits != coal_hits)
        detail = [(int(i), float(results["coal"][1][i])) for i in differ[:10]]
        assert differ.size == 0, f"{differ.size} of {N_PAIRS} pairs differ (index, coal distance): {detail}"


def test_fcl_and_coal_agree_on_distances(results: dict) -> None:
    d_fcl, d_coal = results["fcl"][1], results["coal"][1]
    both = (d_fcl > 1e-4) & (d_coal > 1e-4)
    assert both.sum() > 0.3 * N_PAIRS
    err = np.abs(d_fcl[both] - d_coal[both])
    assert err.max() <= 1e-5, f"max |fcl - coal| = {err.max():.3g} m at pair {np.flatnonzero(both)[err.argmax()]}"
    # Where one reports contact (<= 0), so does the other, up to the 1e-4 m band.
    assert (d_coal[d_fcl <= 0.0] <= 1e-4).all() and (d_fcl[d_coal <= 0.0] <= 1e-4).all()


def test_single_and_batched_queries_agree(results: dict) -> None:
    for name in ("fcl", "coal"):
        hits, dists, single_hits, single_dists = results[name]
        np.testing.assert_array_equal(hits, single_hits)
        np.testing.assert_array_equal(dists, single_dists)
