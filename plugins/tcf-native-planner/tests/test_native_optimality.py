"""The native planner's costs equal the reference search's and Fast Downward's (astar(blind()))."""

from __future__ import annotations

import pytest

from tcf.planning.random_states import random_state
from tcf.planning.semantics import optimal_cost, validate_plan
from tcf.symbolic import SymbolicState
from tcf_native_planner.config import NativeConfig
from tcf_native_planner.planner import create

pytestmark = pytest.mark.native


def varied_state(i: int) -> SymbolicState:
    """State ``i`` of the CI subset: 3-8 objects, varied clutter, stacks, ik facts and sub-goals."""
    n = 3 + i % 6
    return random_state(
        n,
        50_000 + i,
        clutter=(0.6, 1.0, 1.5, 2.0)[i % 4],
        p_on=(0.0, 0.1, 0.3)[i % 3],
        p_ik=(0.0, 0.1, 0.3)[(i // 3) % 3],
        goal_fraction=(1.0, 1.0, 0.7, 0.4)[(i // 2) % 4],
    )


STATES = [varied_state(i) for i in range(120)]


def test_optimal_on_120_random_states() -> None:
    planners = {
        "blocking": create(NativeConfig()),
        "grasps": create(NativeConfig(heuristic="grasps")),
        "blocking-unpruned": create(NativeConfig(prune=False)),
    }
    unsolvable = with_ik = 0
    for i, state in enumerate(STATES):
        best = optimal_cost(state, max_states=500_000)
        unsolvable += best is None
        with_ik += any(f[0].startswith("ik_") for f in state.facts)
        for label, planner in planners.items():
            result = planner.plan(state)
            assert result.status == ("unsolvable" if best is None else "solved"), (i, label, result.output)
            assert result.cost == best, (i, label)
            if result.plan is not None:
                assert validate_plan(state, result.plan) == best
    # the subset exercises both outcomes and the ik facts
    assert 10 <= unsolvable <= 110 and with_ik >= 30


def test_same_costs_as_fast_downward_blind() -> None:
    pytest.importorskip("up_fast_downward")
    from tcf_fast_downward.config import FastDownwardConfig
    from tcf_fast_downward.planner import create as create_fd

    fd = create_fd(FastDownwardConfig(search="astar(blind())", time_limit=60))
    native = create(NativeConfig())
    for i, state in enumerate(STATES[::4]):  # 30 states
        ours, theirs = native.plan(state), fd.plan(state)
        assert theirs.status in ("solved", "unsolvable"), (i, theirs.output[:300])
        assert ours.status == theirs.status, i
        assert ours.cost == theirs.cost, i
        if ours.plan is not None:
            assert validate_plan(state, ours.plan) == ours.cost
            assert validate_plan(state, theirs.plan) == theirs.cost
