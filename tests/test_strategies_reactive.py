"""The decision strategies without a simulator: reactive target choice and candidates, grasp_only.

States are built by hand (facts and costs); actions carry no geometry, and a fake
reachability checker says which ones are feasible.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tcf.actions import GraspAction, PushAction
from tcf.decision.config import ReactiveStrategyConfig
from tcf.decision.reactive import ReactiveStrategy, choose_target, grasp_blockers, reactive_candidates
from tcf.interfaces.reachability import ReachabilityResult
from tcf.interfaces.strategy import FEASIBLE, NO_PLAN, DecisionProblem, DecisionStrategy
from tcf.objects import DIRECTIONS
from tcf.registry import BuildContext, get_registry
from tcf.symbolic import SymbolicState


class FakeReach:
    """Feasible unless the action's PDDL is in ``infeasible``; records every check."""

    def __init__(self, infeasible: set[str] | None = None) -> None:
        self.infeasible = infeasible or set()
        self.checked: list[str] = []

    def check(self, action, q_start):  # noqa: ANN001
        self.checked.append(action.pddl)
        ok = action.pddl not in self.infeasible
        return ReachabilityResult(ok, failed_waypoint=None if ok else "grasp", reason="" if ok else "fake")


def state_result(objects: list[str], facts: set[tuple[str, ...]], costs: dict[tuple[str, str], int] | None = None):
    """A StateResult-like namespace: the state, one grasp and four pushes per object."""
    costs = costs or {}
    push_costs = {(o, d): costs.get((o, d), 1) for o in objects for d in DIRECTIONS}
    grasps = {o: GraspAction(o, []) for o in objects}
    pushes = {(o, d): PushAction(o, [], direction=d, length=0.03, cost=push_costs[(o, d)]) for o in objects
              for d in DIRECTIONS}
    actions = {a.pddl: a for a in [*grasps.values(), *pushes.values()]}
    return SimpleNamespace(state=SymbolicState(list(objects), set(facts), push_costs), grasps=grasps, pushes=pushes,
                           actions=actions)


def problem(sr, reach=None, planner=None) -> DecisionProblem:
    return DecisionProblem(sr, planner, reach or FakeReach(), np.zeros(7))


# A row o0 | o1 | o2 side by side: o1 blocks both neighbours' grasps and they block its own;
# o3 lies on o2.
ROW = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1"), ("block_grasp", "o2", "o1"),
       ("block_grasp", "o1", "o2"), ("on", "o3", "o2")}


def test_grasp_blockers_count_on_and_block_grasp() -> None:
    st = state_result(["o0", "o1", "o2", "o3"], ROW).state
    assert grasp_blockers(st, "o0") == {"o1"}
    assert grasp_blockers(st, "o1") == {"o0", "o2"}
    assert grasp_blockers(st, "o2") == {"o1", "o3"}
    assert grasp_blockers(st, "o3") == set()


def test_target_is_the_least_blocked_object() -> None:
    st = state_result(["o0", "o1", "o2", "o3"], ROW).state
    assert choose_target(st, np.random.default_rng(0)) == "o3"
    assert choose_target(st, np.random.default_rng(0), exclude={"o3"}) == "o0"
    assert choose_target(st, np.random.default_rng(0), exclude={"o0", "o1", "o2", "o3"}) is None


def test_ties_are_drawn_with_the_seed() -> None:
    st = state_result([f"o{k}" for k in range(6)], set()).state  # nothing blocks anything: all tie
    draws = {s: [choose_target(st, np.random.default_rng(s)) for _ in range(3)] for s in range(8)}
    assert all(d == [choose_target(st, np.random.default_rng(s)) for _ in range(3)] for s, d in draws.items())
    assert len({d[0] for d in draws.values()}) > 1  # different seeds pick different targets


def test_candidates_grasp_a_free_blocker_before_pushing_it() -> None:
    # o0 is blocked by o1, which nothing blocks: grasp o1 first.
    sr = state_result(["o0", "o1"], {("block_grasp", "o1", "o0")})
    assert [a.pddl for a in reactive_candidates(sr.state, "o0", sr.actions)][0] == "(grasp o1)"


def test_candidates_push_a_blocker_that_cannot_be_grasped_cheapest_first() -> None:
    costs = {("o1", "dir1"): 9, ("o1", "dir2"): 2, ("o1", "dir3"): 5, ("o1", "dir4"): 5}
    facts = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1"), ("block_push", "o0", "o1", "dir3")}
    sr = state_result(["o0", "o1"], facts, costs)
    order = [a.pddl for a in reactive_candidates(sr.state, "o0", sr.actions)]
    assert order[:3] == ["(push o1 dir2)", "(push o1 dir4)", "(push o1 dir1)"]  # dir3 is blocked
    assert order[3:] == [f"(push o0 {d})" for d in DIRECTIONS]  # last resort: the target itself


def test_candidates_recurse_into_the_blockers_of_an_immovable_blocker() -> None:
    # o1 blocks o0; o1 is blocked by o2 and o2 blocks each of its pushes.
    facts = {("block_grasp", "o1", "o0"), ("block_grasp", "o2", "o1")}
    facts |= {("block_push", "o2", "o1", d) for d in DIRECTIONS}
    sr = state_result(["o0", "o1", "o2"], facts)
    order = [a.pddl for a in reactive_candidates(sr.state, "o0", sr.actions, push_target=False)]
    assert order == ["(grasp o2)"] + [f"(push o2 {d})" for d in DIRECTIONS]
    assert [a.pddl for a in reactive_candidates(sr.state, "o0", sr.actions, max_depth=1,
                                                push_target=False)] == []


def test_reactive_backtracks_past_unreachable_candidates() -> None:
    # o0 is blocked by o1 only; o1 by o0 and o2 (o2 sits apart, blocked by o1): the target is o0.
    facts = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1"), ("block_grasp", "o2", "o1"),
             ("block_grasp", "o1", "o2"), ("block_grasp", "o0", "o2")}
    sr = state_result(["o0", "o1", "o2"], facts)
    reach = FakeReach({"(push o1 dir1)", "(push o1 dir2)"})
    decision = ReactiveStrategy(ReactiveStrategyConfig(), seed=3).decide(problem(sr, reach))
    assert decision.status == FEASIBLE and decision.action.pddl == "(push o1 dir3)"
    assert [b["fact"] for b in decision.backtracks] == ["(ik_unfeasible_dir o1 dir1)", "(ik_unfeasible_dir o1 dir2)"]
    assert decision.plan == ["(push o1 dir3)", "(grasp o0)"]
    assert decision.info["targets"] == [{"target": "o0", "blockers": ["o1"]}]
    assert decision.timings["reachability"] >= 0 and decision.replans == 0


def test_reactive_moves_the_target_only_as_a_fallback() -> None:
    # o0's grasp is unreachable and nothing else is on the table: only moving o0 itself helps.
    sr = state_result(["o0"], set())
    strict = ReactiveStrategy(ReactiveStrategyConfig(push_target=False), 0).decide(problem(sr, FakeReach({"(grasp o0)"})))
    assert strict.status == NO_PLAN and strict.action is None and strict.dropped == ["o0"]
    fallback = ReactiveStrategy(ReactiveStrategyConfig(), 0).decide(problem(sr, FakeReach({"(grasp o0)"})))
    assert fallback.status == FEASIBLE and fallback.action.pddl == "(push o0 dir1)"
    assert fallback.info["targets"] == [{"target": "o0", "blockers": []},
                                        {"target": "o0", "blockers": [], "push_target": True}]


def test_reactive_says_no_plan_when_nothing_is_reachable() -> None:
    sr = state_result(["o0"], set())
    unreachable = FakeReach({"(grasp o0)"} | {f"(push o0 {d})" for d in DIRECTIONS})
    decision = ReactiveStrategy(ReactiveStrategyConfig(), 0).decide(problem(sr, unreachable))
    assert decision.status == NO_PLAN and decision.action is None
    assert decision.dropped == ["o0"] and len(decision.backtracks) == 5


@pytest.mark.planner
def test_grasp_only_never_pushes_and_symbolic_does() -> None:
    # o0 and o1 block each other: only a push resolves it. o2 is free.
    facts = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1")}
    sr = state_result(["o0", "o1", "o2"], facts)
    registry = get_registry()
    planner = registry.create("planner", {"name": "native"}, BuildContext())
    strategies = {n: registry.create("strategy", {"name": n}, BuildContext(seed=0)) for n in ("symbolic", "grasp_only")}
    assert all(isinstance(s, DecisionStrategy) for s in strategies.values())
    sym = strategies["symbolic"].decide(problem(sr, planner=planner))
    assert sym.status == FEASIBLE and any(step.startswith("(push") for step in sym.plan)
    only = strategies["grasp_only"].decide(problem(sr, planner=planner))
    assert only.status == FEASIBLE and only.action.pddl == "(grasp o2)"
    assert only.plan == ["(grasp o2)"] and only.dropped == ["o0", "o1"]
    deadlock = state_result(["o0", "o1"], facts)
    assert strategies["grasp_only"].decide(problem(deadlock, planner=planner)).status == NO_PLAN


@pytest.mark.planner
def test_grasp_only_finds_the_grasp_order() -> None:
    # o1 is on o0 and o2 blocks o1's grasp: grasp o2, o1, o0 without a push although pushes are cheap.
    facts = {("on", "o1", "o0"), ("block_grasp", "o2", "o1")}
    sr = state_result(["o0", "o1", "o2"], facts)
    planner = get_registry().create("planner", {"name": "native"}, BuildContext())
    decision = get_registry().create("strategy", {"name": "grasp_only"}, BuildContext()).decide(problem(sr, planner=planner))
    assert decision.plan == ["(grasp o2)", "(grasp o1)", "(grasp o0)"]
