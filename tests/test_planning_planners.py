"""Every installed planner backend agrees with the reference semantics and with the others.

The matrix is over the registry's planner names (plus Fast Downward's other encodings):
the thesis Fig. 4.32 state, 30 seeded random states of 3-7 objects (some unsolvable, some
with ik_unfeasible facts), sub-goals and the time limit.
"""

from __future__ import annotations

import time
from typing import Any

import pytest

from tcf.testing.planner_contract import THESIS_FIG_4_32_PLAN, check_result, thesis_fig_4_32_state
from tcf.planning.random_states import random_state
from tcf.planning.semantics import optimal_cost, validate_plan
from tcf.registry import get_registry

CONFIGS: dict[str, dict[str, Any]] = {
    "fast_downward": {"name": "fast_downward"},
    "fast_downward-grounded": {"name": "fast_downward", "grounded": True},
    "fast_downward-strips-lmcut": {"name": "fast_downward", "strips": True, "search": "astar(lmcut())"},
    "unified_planning": {"name": "unified_planning", "engine": "fast-downward"},
}
BACKENDS = ["fast_downward", "unified_planning"]  # the two planners of the task, by registry name


def make(config_id: str, **overrides: Any) -> Any:
    cfg = {**CONFIGS[config_id], **overrides}
    registry = get_registry()
    if cfg["name"] not in registry.names("planner"):
        pytest.skip(f"planner {cfg['name']} is not installed")
    return registry.create("planner", cfg)


RANDOM_STATES = [random_state(3 + i % 5, 1000 + i, clutter=(0.8, 1.0, 1.3)[i % 3], p_ik=0.15) for i in range(30)]


@pytest.fixture(scope="module")
def optimal_costs() -> list[int | None]:
    return [optimal_cost(s) for s in RANDOM_STATES]


def test_the_random_states_cover_the_cases(optimal_costs: list[int | None]) -> None:
    unsolvable = sum(c is None for c in optimal_costs)
    with_ik = sum(any(f[0].startswith("ik_") for f in s.facts) for s in RANDOM_STATES)
    with_on = sum(any(f[0] == "on" for f in s.facts) for s in RANDOM_STATES)
    assert 3 <= unsolvable <= 20 and with_ik >= 10 and with_on >= 3
    assert {len(s.objects) for s in RANDOM_STATES} == {3, 4, 5, 6, 7}


@pytest.mark.parametrize("config_id", BACKENDS)
def test_thesis_fig_4_32(config_id: str) -> None:
    state = thesis_fig_4_32_state()
    result = make(config_id).plan(state)
    check_result(state, result)
    assert result.status == "solved", result.output
    assert len(result.plan) == 5 and result.cost == validate_plan(state, THESIS_FIG_4_32_PLAN) == 6
    assert result.plan[0] == "(push o2 dir1)"  # o2 must be pushed first: its grasp is unreachable


@pytest.mark.slow
@pytest.mark.parametrize("config_id", list(CONFIGS))
def test_random_states_optimal_cost(config_id: str, optimal_costs: list[int | None]) -> None:
    planner = make(config_id)
    for i, (state, best) in enumerate(zip(RANDOM_STATES, optimal_costs)):
        result = planner.plan(state)
        check_result(state, result)  # every plan validates with the simulator
        assert result.status == ("unsolvable" if best is None else "solved"), (i, result.status, result.output[:300])
        assert result.cost == best, i


@pytest.mark.parametrize("config_id", BACKENDS)
def test_sub_goals(config_id: str) -> None:
    planner = make(config_id)
    for seed in range(5):
        state = random_state(6, 50 + seed, goal_fraction=0.4)
        result = planner.plan(state)
        check_result(state, result)
        assert result.cost == optimal_cost(state)
        if result.plan:
            removed = {a.split()[1].rstrip(")") for a in result.plan if a.startswith("(grasp")}
            assert set(state.goal_objects) <= removed


@pytest.mark.slow
@pytest.mark.parametrize("config_id", BACKENDS)
def test_time_limit(config_id: str) -> None:
    limit = 1.0
    planner = make(config_id, time_limit=limit)
    state = random_state(14, 1)  # blind search takes more than 10 s
    t0 = time.perf_counter()
    result = planner.plan(state)
    assert result.status == "timeout" and result.plan is None
    assert time.perf_counter() - t0 < limit + 2.0
