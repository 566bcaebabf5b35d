"""The decision strategy: from one iteration's symbolic state to the action to execute.

Contract: ``decide(problem)`` returns a :class:`tcf.planning.backtracking.Decision` whose
``action`` (set iff ``status == "feasible"``) is an action of ``problem.state_result`` that
``problem.reachability`` accepted from ``problem.q_start`` (its joint path is
``decision.reachability``); ``timings`` holds wall-clock seconds ``planning`` (deciding,
planner calls included) and ``reachability`` (every check). A strategy is built once per
episode (``ctx.seed`` seeds its random choices) and called once per iteration; it keeps no
object identities across iterations (objects are relabelled ``o0..`` every iteration).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np


@dataclass
class DecisionProblem:
    """What a strategy decides from (one iteration).

    Attributes:
        state_result: the :class:`tcf.state.generator.StateResult` (symbolic state, grasp and
            push actions with their waypoints in ``world``).
        planner: the configured symbolic planner (strategies that plan use it).
        reachability: checks an action's waypoints from ``q_start`` (rad).
        q_start: the arm's joint positions (rad) when the action starts.
        workdir: planner files go under it (``plan_KK/``), or None.
        max_backtracks: infeasible actions tolerated before giving up (``loop.max_backtracks``).
        relational_subgoals: ``loop.relational_subgoals`` (see
            :func:`tcf.planning.backtracking.plan_with_backtracking`).
    """

    state_result: Any
    planner: Any
    reachability: Any
    q_start: np.ndarray
    workdir: Path | None = None
    max_backtracks: int = 20
    relational_subgoals: bool = True


@runtime_checkable
class DecisionStrategy(Protocol):
    """Chooses the next action of the table-clearing loop."""

    def decide(self, problem: DecisionProblem) -> Any:
        """The :class:`tcf.planning.backtracking.Decision` for ``problem``."""
