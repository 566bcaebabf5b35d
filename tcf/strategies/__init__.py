"""The built-in decision strategies (plugin kind ``strategy``): ``symbolic``, ``grasp_only``, ``reactive``.

They register through the ``tcf`` entry point ``strategies`` (:mod:`tcf.strategies.plugin`)
exactly as a third-party strategy would; select one with ``tcf strategy=NAME``.
"""

from tcf.strategies.config import GraspOnlyStrategyConfig, ReactiveStrategyConfig, SymbolicStrategyConfig
from tcf.strategies.planning import PlanningStrategy
from tcf.strategies.reactive import ReactiveStrategy, choose_target, grasp_blockers, reactive_candidates

__all__ = [
    "GraspOnlyStrategyConfig",
    "PlanningStrategy",
    "ReactiveStrategy",
    "ReactiveStrategyConfig",
    "SymbolicStrategyConfig",
    "choose_target",
    "grasp_blockers",
    "reactive_candidates",
]
