"""Entry point ``strategies`` of the ``tcf`` plugin group: registers the built-in decision strategies and predictor."""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf.decision.config import GraspOnlyStrategyConfig, ReactiveStrategyConfig, SymbolicStrategyConfig
from tcf.prediction.geometric import GeometricPredictorConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add ``strategy/symbolic``, ``strategy/grasp_only``, ``strategy/reactive`` and ``predictor/geometric``."""
    registry.add("strategy", "symbolic", factory="tcf.decision.planning:create_symbolic",
                 config=SymbolicStrategyConfig,
                 description="the thesis: plan pushes and grasps for all objects, lazy reachability, replanning")
    registry.add("strategy", "grasp_only", factory="tcf.decision.planning:create_grasp_only",
                 config=GraspOnlyStrategyConfig,
                 description="the same planner and backtracking without push actions (baseline)")
    registry.add("strategy", "reactive", factory="tcf.decision.reactive:create", config=ReactiveStrategyConfig,
                 description="Dogar-Srinivasa adaptation (Ch. 7): free the least-blocked object, grasp it, repeat")
    registry.add("predictor", "geometric", factory="tcf.prediction.geometric:create", config=GeometricPredictorConfig,
                 description="no look-ahead beyond the geometric rules (the physical pre-checks)")
