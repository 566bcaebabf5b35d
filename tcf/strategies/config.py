"""Config schemas of the built-in strategies (the ``strategy`` Hydra group)."""

from __future__ import annotations

from dataclasses import dataclass

from tcf.errors import ConfigError


@dataclass
class SymbolicStrategyConfig:
    """The thesis's strategy: plan every object with pushes and grasps, lazy reachability, replanning."""

    name: str = "symbolic"


@dataclass
class GraspOnlyStrategyConfig:
    """The same planner and backtracking without push actions (the thesis: "not enough")."""

    name: str = "grasp_only"


@dataclass
class ReactiveStrategyConfig:
    """The adaptation of Dogar and Srinivasa's reactive strategy (thesis Ch. 7).

    ``max_depth``: how many levels of blockers-of-blockers are cleared to free the target
    (1: only the objects that block the target's grasp). ``push_target``: when none of the
    target's blockers can be moved, push the target itself (its cheapest pushes first).
    Ties between targets are broken at random with the run's ``seed``.
    """

    name: str = "reactive"
    max_depth: int = 3
    push_target: bool = True

    def __post_init__(self) -> None:
        if self.max_depth < 1:
            raise ConfigError(f"strategy.max_depth must be >= 1, got {self.max_depth}",
                              "give a whole number >= 1, e.g. strategy.max_depth=3")
