"""The decision strategy: from one iteration's symbolic state to the action to execute.

Contract: ``decide(problem)`` returns a :class:`Decision` whose ``action`` (set iff
``status == "feasible"``) is an action of ``problem.state_result`` that
``problem.reachability`` accepted from ``problem.q_start`` (its joint path is
``decision.reachability``); ``timings`` holds wall-clock seconds ``planning`` (deciding,
planner calls included) and ``reachability`` (every check). A strategy is built once per
episode (``ctx.seed`` seeds its random choices) and called once per iteration; it keeps no
object identities across iterations (objects are relabelled ``o0..`` every iteration).

The built-in strategies, backtracking, the physical pre-checks and the last resorts are in
:mod:`tcf.decision`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from tcf.actions import Action
from tcf.interfaces.planner import SymbolicPlanner
from tcf.interfaces.reachability import ReachabilityChecker, ReachabilityResult
from tcf.symbolic import SymbolicState, format_fact

if TYPE_CHECKING:  # tcf.state imports tcf.interfaces back
    from tcf.state.generator import StateResult

# Decision.status values.
FEASIBLE = "feasible"  # a plan whose first action is reachable
GOAL_EMPTY = "goal_empty"  # every goal object was dropped (or there was none)
NO_PLAN = "no_plan"  # unsolvable and no object can be dropped from the goal
BACKTRACK_LIMIT = "backtrack_limit"  # max_backtracks infeasible first actions
PLANNER_FAILED = "planner_failed"  # the planner timed out or failed
# a reachability check ran out of its wall-clock budget: no answer (neither reachable nor
# proved unreachable), so no ik_unfeasible fact is added and no object is dropped for it
REACHABILITY_TIMEOUT = "reachability_timeout"


@dataclass
class DecisionProblem:
    """What a strategy decides from (one iteration).

    Attributes:
        state_result: the symbolic state and the actions with their waypoints in ``world``
            (plan text -> action).
        planner: the configured symbolic planner (strategies that plan use it).
        reachability: checks an action's waypoints from ``q_start`` (rad); the loop's is the
            reachability plugin behind the physical pre-checks (:mod:`tcf.decision.checks`).
        q_start: the arm's joint positions (rad) when the action starts.
        workdir: planner files go under it (``plan_KK/``), or None.
        max_backtracks: infeasible actions tolerated before giving up (``loop.max_backtracks``).
        relational_subgoals: ``loop.relational_subgoals`` (see
            :func:`tcf.decision.backtracking.plan_with_backtracking`).
    """

    state_result: StateResult
    planner: SymbolicPlanner
    reachability: ReachabilityChecker
    q_start: np.ndarray
    workdir: Path | None = None
    max_backtracks: int = 20
    relational_subgoals: bool = True


@dataclass
class Decision:
    """A strategy's answer for one iteration.

    Attributes:
        status: one of ``feasible``, ``goal_empty``, ``no_plan``, ``backtrack_limit``,
            ``planner_failed``.
        action: the first action of ``plan`` (reachable), or None.
        plan: the last plan found (PDDL strings), or None.
        backtracks: one record per infeasible first action: ``action`` (PDDL),
            ``failed_waypoint``, ``reason``, ``fact`` (the ``ik_unfeasible_*`` fact added).
        lazy_checks: reachability checks made to decide the sub-goals (same record form,
            ``feasible`` added).
        goal: the goal objects after the sub-goal updates.
        dropped: objects removed from the goal, in order; ``drop_reasons`` says why.
        plans: every planner call: ``plan``, ``status``, ``cost``, ``time`` (s), ``workdir``.
        reachability: the check of ``action`` (joint path to execute, rad), or None.
        state: the final symbolic state (with the ``ik_unfeasible_*`` facts and the goal).
        timings: wall-clock seconds: ``planning`` (all planner calls), ``reachability`` (all checks).
        message: why no action was chosen (empty when ``feasible``).
        info: strategy-specific notes for the trace (e.g. the reactive strategy's target).
    """

    status: str
    action: Action | None
    plan: list[str] | None
    backtracks: list[dict[str, Any]]
    lazy_checks: list[dict[str, Any]]
    goal: list[str]
    dropped: list[str]
    plans: list[dict[str, Any]]
    reachability: ReachabilityResult | None
    state: SymbolicState
    timings: dict[str, float] = field(default_factory=dict)
    message: str = ""
    drop_reasons: dict[str, str] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def replans(self) -> int:
        """Planner calls after the first one."""
        return max(len(self.plans) - 1, 0)

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly record for the trace (no joint paths)."""
        reach = self.reachability
        return {
            "status": self.status,
            "action": self.action.pddl if self.action is not None else None,
            "plan": self.plan,
            "backtracks": self.backtracks,
            "lazy_checks": self.lazy_checks,
            "goal": self.goal,
            "dropped": self.dropped,
            "drop_reasons": self.drop_reasons,
            "plans": self.plans,
            "reachability": None
            if reach is None
            else {"feasible": reach.feasible, "labels": list(reach.labels), "time": reach.time},
            "ik_facts": sorted(format_fact(f) for f in self.state.facts if f[0].startswith("ik_unfeasible")),
            "timings": dict(self.timings),
            "message": self.message,
            **({"info": self.info} if self.info else {}),
        }


@runtime_checkable
class DecisionStrategy(Protocol):
    """Chooses the next action of the table-clearing loop."""

    def decide(self, problem: DecisionProblem) -> Decision:
        """The :class:`Decision` for ``problem``."""
