"""The symbolic planner: finds the cheapest push/grasp plan for a symbolic state.

Contract: ``plan(state)`` returns a :class:`PlanResult` with the ground actions as PDDL
strings (``"(push o2 dir1)"``, ``"(grasp o0)"``) in order and the plan cost (sum of push
costs plus one per grasp), or ``plan=None`` with ``status`` ``"unsolvable"`` / ``"timeout"``
/ ``"error"`` and the planner's output. It honours its configured time limit.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

from tcf.symbolic import PlanResult, SymbolicState


@runtime_checkable
class SymbolicPlanner(Protocol):
    """A classical planner for the table-clearing domain."""

    def plan(self, state: SymbolicState, workdir: Path | None = None) -> PlanResult:
        """Plan from ``state``; planner files (PDDL, logs) go to ``workdir`` when given."""
