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
    (1: only the objects that block the target's grasp). The target itself is not moved, as in
    the thesis; ``push_target``: when no target at all can be freed by moving other objects,
    try the targets again pushing the target too (a fallback; False: the iteration has no
    action then).
    Ties between targets are broken at random with the run's ``seed``.
    """

    name: str = "reactive"
    max_depth: int = 3
    push_target: bool = True

    def __post_init__(self) -> None:
        if self.max_depth < 1:
            raise ConfigError(f"strategy.max_depth must be >= 1, got {self.max_depth}",
                              "give a whole number >= 1, e.g. strategy.max_depth=3")
