"""The reference simulator: Listing 3.1's preconditions, effects and costs, plan validation, optimal cost."""

from __future__ import annotations

import pytest

from tcf.testing.planner_contract import THESIS_FIG_4_32_PLAN, thesis_fig_4_32_state
from tcf.planning.errors import InvalidPlanError, PlanParseError
from tcf.planning.random_states import push_cost_of_clearance, random_state
from tcf.planning.semantics import applicable, apply, cost, optimal_cost, unmet_preconditions, validate_plan
from tcf.symbolic import SymbolicState


def test_thesis_plan_is_valid_and_optimal() -> None:
    state = thesis_fig_4_32_state()
    assert validate_plan(state, THESIS_FIG_4_32_PLAN) == 6
    assert optimal_cost(state) == 6
    # Sec. 3.5: before (ik_unfeasible_grasp o2) was learnt the plan started with (grasp o2).
    state.facts.discard(("ik_unfeasible_grasp", "o2"))
    assert validate_plan(state, ["(grasp o2)", "(push o0 dir1)", "(grasp o1)", "(grasp o0)"]) == 4


def test_grasp_preconditions_and_effects() -> None:
    facts = {
        ("on", "o0", "o1"),
        ("block_grasp", "o0", "o2"),
        ("block_push", "o0", "o2", "dir1"),
        ("block_push", "o2", "o0", "dir3"),  # kept: o0 is gone, so it never matters
        ("ik_unfeasible_dir", "o2", "dir2"),
        ("ik_unfeasible_grasp", "o1"),
    }
    state = SymbolicState(["o0", "o1", "o2"], facts)
    now = frozenset(facts)
    assert applicable(state, now, "(grasp o0)")  # o0 stands on o1: it can be grasped
    assert "(on o0 o1): an object stands on o1" in unmet_preconditions(state, now, "(grasp o1)")
    assert "(ik_unfeasible_grasp o1)" in unmet_preconditions(state, now, "(grasp o1)")
    assert "(block_grasp o0 o2): o0 blocks grasping o2" in unmet_preconditions(state, now, "(grasp o2)")
    after = apply(state, now, "(grasp o0)")
    assert after == {("removed", "o0"), ("block_push", "o2", "o0", "dir3")}  # every ik fact is gone too


def test_push_preconditions_and_effects() -> None:
    facts = {
        ("block_push", "o1", "o0", "dir1"),
        ("block_push", "o0", "o1", "dir2"),
        ("block_push", "o2", "o1", "dir3"),
        ("block_grasp", "o0", "o1"),
        ("block_grasp", "o1", "o0"),
        ("block_grasp", "o2", "o1"),
        ("ik_unfeasible_dir", "o0", "dir3"),
        ("on", "o2", "o1"),
    }
    state = SymbolicState(["o0", "o1", "o2"], facts, {("o0", "dir2"): 75})
    now = frozenset(facts)
    assert not applicable(state, now, "(push o0 dir1)")  # o1 is in the way
    assert not applicable(state, now, "(push o0 dir3)")  # unreachable
    assert not applicable(state, now, "(push o1 dir4)")  # o2 stands on o1
    assert not applicable(state, now, "(push o2 dir4)")  # o2 stands on o1
    assert applicable(state, now, "(push o0 dir2)")
    assert cost(state, "(push o0 dir2)") == 75 and cost(state, "(push o0 dir4)") == 1 and cost(state, "(grasp o0)") == 1
    after = apply(state, now, "(push o0 dir2)")
    assert after == {("block_push", "o2", "o1", "dir3"), ("block_grasp", "o2", "o1"), ("on", "o2", "o1")}


def test_validate_plan_names_the_bad_step() -> None:
    state = thesis_fig_4_32_state()
    with pytest.raises(InvalidPlanError, match=r"step 1 \(grasp o0\) is not applicable: \(block_grasp o1 o0\)"):
        validate_plan(state, ["(grasp o0)"])
    with pytest.raises(InvalidPlanError, match="o0, o1 not removed"):
        validate_plan(state, ["(push o2 dir1)", "(grasp o2)"])
    with pytest.raises(PlanParseError, match="unknown object 'o7'"):
        validate_plan(state, ["(grasp o7)"])
    with pytest.raises(PlanParseError, match="neither"):
        validate_plan(state, ["(push o0 up)"])


def test_optimal_cost_unsolvable_and_sub_goal() -> None:
    facts = {("block_grasp", "o0", "o1"), ("block_grasp", "o1", "o0")}
    facts |= {
        ("block_push", a, b, d) for a, b in [("o0", "o1"), ("o1", "o0")] for d in ("dir1", "dir2", "dir3", "dir4")
    }
    assert optimal_cost(SymbolicState(["o0", "o1"], facts)) is None
    assert optimal_cost(SymbolicState(["o0", "o1", "o2"], set(facts), goal=["o2"])) == 1
    # Only IK facts keep the single free object: stuck.
    ik = {("ik_unfeasible_grasp", "o0")} | {("ik_unfeasible_dir", "o0", d) for d in ("dir1", "dir2", "dir3", "dir4")}
    assert optimal_cost(SymbolicState(["o0"], ik)) is None


def test_random_states_are_seeded_and_varied() -> None:
    a, b = random_state(6, 7), random_state(6, 7)
    assert (a.facts, a.push_costs) == (b.facts, b.push_costs)
    assert a.facts != random_state(6, 8).facts
    kinds = {f[0] for s in (random_state(7, seed) for seed in range(10)) for f in s.facts}
    assert kinds == {"on", "block_grasp", "block_push", "ik_unfeasible_dir", "ik_unfeasible_grasp"}
    assert random_state(6, 1, goal_fraction=0.5).goal_objects.__len__() == 3
    assert push_cost_of_clearance(0.05) == 1 and push_cost_of_clearance(0.0) == 149 and push_cost_of_clearance(0.2) == 1
