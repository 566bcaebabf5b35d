"""Entry point ``strategies`` of the ``tcf`` plugin group: registers the built-in decision strategies."""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf.decision.config import GraspOnlyStrategyConfig, ReactiveStrategyConfig, SymbolicStrategyConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add ``strategy/symbolic``, ``strategy/grasp_only`` and ``strategy/reactive``."""
    registry.add("strategy", "symbolic", factory="tcf.decision.planning:create_symbolic",
                 config=SymbolicStrategyConfig,
                 description="the thesis: plan pushes and grasps for all objects, lazy reachability, replanning")
    registry.add("strategy", "grasp_only", factory="tcf.decision.planning:create_grasp_only",
                 config=GraspOnlyStrategyConfig,
                 description="the same planner and backtracking without push actions (baseline)")
    registry.add("strategy", "reactive", factory="tcf.decision.reactive:create", config=ReactiveStrategyConfig,
                 description="Dogar-Srinivasa adaptation (Ch. 7): free the least-blocked object, grasp it, repeat")
