"""The contract every symbolic planner passes (:class:`tcf.interfaces.planner.SymbolicPlanner`).

Use it from a planner's tests by subclassing and providing the fixture ``planner`` (an
optimal configuration: the suite checks costs against the reference semantics)::

    import pytest
    from tcf.testing.planner_contract import PlannerContract

    class TestMyPlannerContract(PlannerContract):
        @pytest.fixture
        def planner(self):
            return make_my_planner(time_limit=30)

Every returned plan is checked with :func:`tcf.planning.semantics.validate_plan` and its
cost with :func:`tcf.planning.semantics.optimal_cost` (uniform-cost search in Python).
(Kept here beside the planning code; it belongs with the other suites in ``tcf/testing/``.)
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tcf.interfaces.planner import SymbolicPlanner
from tcf.planning.random_states import random_state
from tcf.planning.semantics import optimal_cost, validate_plan
from tcf.symbolic import PlanResult, SymbolicState

THESIS_FIG_4_32_PLAN = ["(push o2 dir1)", "(grasp o2)", "(push o0 dir1)", "(grasp o1)", "(grasp o0)"]


def thesis_fig_4_32_state() -> SymbolicState:
    """The Fig. 4.32 state; ``tests/data/thesis_fig_4_32_state.json`` holds the same (a test checks it).

    From Sec. 4.4.4 (the twelve block_push facts) and Sec. 3.5 / Fig. 3.3 (o0 and o1 block
    each other's grasp and o2 blocks theirs; o2's grasp is out of reach). The push costs are
    ours: they make (push o2 dir1) and (push o0 dir1) the cheapest pushes, so the thesis plan
    (push o2 dir1) (grasp o2) (push o0 dir1) (grasp o1) (grasp o0) is optimal, cost 6.
    """
    pairs = ["o2 o0 dir1", "o2 o0 dir2", "o1 o0 dir3", "o1 o0 dir4", "o0 o1 dir3", "o0 o1 dir4",
             "o2 o1 dir1", "o2 o1 dir2", "o0 o2 dir3", "o0 o2 dir4", "o1 o2 dir3", "o1 o2 dir4"]  # fmt: skip
    facts = {("block_push", *p.split()) for p in pairs}
    facts |= {("block_grasp", a, b) for a, b in [("o0", "o1"), ("o1", "o0"), ("o2", "o0"), ("o2", "o1")]}
    facts.add(("ik_unfeasible_grasp", "o2"))
    costs = {("o0", "dir1"): 1, ("o0", "dir2"): 3, ("o0", "dir3"): 2, ("o0", "dir4"): 2,
             ("o1", "dir1"): 4, ("o1", "dir2"): 3, ("o1", "dir3"): 2, ("o1", "dir4"): 2,
             ("o2", "dir1"): 2, ("o2", "dir2"): 5, ("o2", "dir3"): 1, ("o2", "dir4"): 1}  # fmt: skip
    return SymbolicState(["o0", "o1", "o2"], facts, costs, goal=["o0", "o1", "o2"])


def deadlock_state() -> SymbolicState:
    """Two objects that block each other's grasp and every push: no plan exists."""
    facts = {("block_grasp", "o0", "o1"), ("block_grasp", "o1", "o0")}
    facts |= {
        ("block_push", a, b, d) for a, b in [("o0", "o1"), ("o1", "o0")] for d in ("dir1", "dir2", "dir3", "dir4")
    }
    return SymbolicState(["o0", "o1"], facts)


def check_result(state: SymbolicState, result: PlanResult) -> None:
    """A solved result's plan is valid and its reported cost is the plan's cost."""
    assert isinstance(result, PlanResult)
    assert result.status in ("solved", "unsolvable", "timeout", "error"), result.status
    assert result.time >= 0.0
    if result.status == "solved":
        assert result.plan is not None and result.solved
        assert all(isinstance(a, str) and a.startswith("(") and a.endswith(")") for a in result.plan)
        assert result.cost == validate_plan(state, result.plan)
    else:
        assert result.plan is None and not result.solved


class PlannerContract:
    """Backend-agnostic tests of the SymbolicPlanner contract; needs a fixture ``planner`` (optimal), or
    ``backend = "NAME"`` (a registered planner, built with its config and ``backend_config``)."""

    backend: str | None = None
    backend_config: dict = {}

    @pytest.fixture
    def planner(self) -> SymbolicPlanner:
        """The planner named by ``backend``, built through the registry."""
        from tcf.testing import contract_backend

        return contract_backend(self, "planner")

    def test_implements_protocol(self, planner: SymbolicPlanner) -> None:
        assert isinstance(planner, SymbolicPlanner)

    def test_thesis_fig_4_32_plan(self, planner: SymbolicPlanner) -> None:
        state = thesis_fig_4_32_state()
        result = planner.plan(state)
        check_result(state, result)
        assert result.status == "solved", result.output
        assert len(result.plan) == 5
        assert result.cost == validate_plan(state, THESIS_FIG_4_32_PLAN) == 6

    def test_trivial_and_unsolvable(self, planner: SymbolicPlanner) -> None:
        free = SymbolicState(["o0"])
        result = planner.plan(free)
        check_result(free, result)
        assert result.plan == ["(grasp o0)"] and result.cost == 1
        stuck = deadlock_state()
        result = planner.plan(stuck)
        check_result(stuck, result)
        assert result.status == "unsolvable", result.output
        assert result.output  # the planner's own words are kept on failure

    def test_sub_goal(self, planner: SymbolicPlanner) -> None:
        # o0 is stuck under o1 ... only the goal object o2 has to go: one grasp.
        state = SymbolicState(["o0", "o1", "o2"], {("on", "o1", "o0"), ("block_grasp", "o1", "o0")}, goal=["o2"])
        result = planner.plan(state)
        check_result(state, result)
        assert result.plan == ["(grasp o2)"]
        stuck = deadlock_state()
        stuck.objects.append("o2")
        stuck.goal = ["o2"]  # the deadlocked pair is not in the goal: solvable
        result = planner.plan(stuck)
        check_result(stuck, result)
        assert result.plan == ["(grasp o2)"]

    def test_ik_unfeasible_backtracking(self, planner: SymbolicPlanner) -> None:
        # Sec. 3.5: with (ik_unfeasible_grasp o2) the thesis replans to push o2 first.
        state = thesis_fig_4_32_state()
        state.facts.discard(("ik_unfeasible_grasp", "o2"))
        result = planner.plan(state)
        check_result(state, result)
        assert result.plan[0] == "(grasp o2)" and result.cost == 4
        state.facts.add(("ik_unfeasible_grasp", "o2"))
        state.facts |= {("ik_unfeasible_dir", "o2", "dir1")}
        result = planner.plan(state)
        check_result(state, result)
        assert result.plan[0] == "(push o2 dir2)" and result.cost == 9

    def test_random_states_are_optimal(self, planner: SymbolicPlanner) -> None:
        for seed in range(4):
            state = random_state(5, seed)
            result = planner.plan(state)
            check_result(state, result)
            best = optimal_cost(state)
            assert result.status == ("unsolvable" if best is None else "solved"), (seed, result.output)
            assert result.cost == best

    def test_workdir_keeps_the_planner_files(self, planner: SymbolicPlanner, tmp_path: Path) -> None:
        state = thesis_fig_4_32_state()
        result = planner.plan(state, workdir=tmp_path)
        check_result(state, result)
        assert (tmp_path / "domain.pddl").is_file() and (tmp_path / "problem.pddl").is_file()
        assert "(define (domain" in (tmp_path / "domain.pddl").read_text()

    def test_same_state_same_plan(self, planner: SymbolicPlanner) -> None:
        state = random_state(6, 3)
        first, second = planner.plan(state), planner.plan(state)
        assert (first.status, first.plan, first.cost) == (second.status, second.plan, second.cost)

    def test_invalid_state_is_a_typed_error(self, planner: SymbolicPlanner) -> None:
        from tcf.planning.errors import StateError

        with pytest.raises(StateError, match="unknown object 'o9'"):
            planner.plan(SymbolicState(["o0"], {("on", "o0", "o9")}))
