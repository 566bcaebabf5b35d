"""``symbolic`` and ``grasp_only``: the symbolic planner with backtracking and sub-goals (Alg. 1, Sec. 3.5)."""

from __future__ import annotations

from typing import Any

from tcf.decision.backtracking import plan_with_backtracking
from tcf.interfaces.strategy import Decision, DecisionProblem
from tcf.registry import BuildContext


class PlanningStrategy:
    """Plans every goal object and executes the first reachable action of the plan.

    ``allow_push=False`` is the ``grasp_only`` baseline: the same planner and backtracking
    with push actions priced out and push plans refused (see ``plan_with_backtracking``).
    """

    def __init__(self, allow_push: bool = True) -> None:
        self.allow_push = allow_push

    def decide(self, problem: DecisionProblem) -> Decision:
        """:func:`plan_with_backtracking` on ``problem``."""
        return plan_with_backtracking(
            problem.state_result, problem.planner, problem.reachability, problem.q_start, problem.workdir,
            problem.max_backtracks, relational_subgoals=problem.relational_subgoals, allow_push=self.allow_push,
        )


def create_symbolic(cfg: Any, ctx: BuildContext | None = None) -> PlanningStrategy:
    """Factory of ``strategy=symbolic``."""
    return PlanningStrategy(allow_push=True)


def create_grasp_only(cfg: Any, ctx: BuildContext | None = None) -> PlanningStrategy:
    """Factory of ``strategy=grasp_only``."""
    return PlanningStrategy(allow_push=False)
