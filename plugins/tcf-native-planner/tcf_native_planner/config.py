"""Parameters of the native planner (the structured config of ``planner=native``)."""

from __future__ import annotations

from dataclasses import dataclass

from tcf.errors import ConfigError

HEURISTICS = ("blocking", "grasps", "zero")


@dataclass
class NativeConfig:
    """Native A* planner parameters (seconds, node counts)."""

    name: str = "native"
    time_limit: float = 10.0  # wall-clock limit of one plan() call
    max_nodes: int = 2_000_000  # expansions before giving up (status "timeout")
    # blocking: grasps forced by `on` plus a vertex cover of forced unblockings (default);
    # grasps: one grasp per goal object still on the table; zero: uniform-cost search.
    heuristic: str = "blocking"
    # Optimality-preserving pruning (forced grasps, one push per object, spent objects,
    # irrelevant actions, dead ends; proofs in tcf_native_planner.planner).
    # False: plain A* over every applicable action but self-loops.
    prune: bool = True

    def __post_init__(self) -> None:
        if not self.time_limit > 0:
            raise ConfigError(
                f"planner.time_limit must be positive, got {self.time_limit}",
                "give seconds, e.g. planner.time_limit=10",
            )
        if not self.max_nodes > 0:
            raise ConfigError(
                f"planner.max_nodes must be positive, got {self.max_nodes}", "give a node count, e.g. 2000000"
            )
        if self.heuristic not in HEURISTICS:
            raise ConfigError(
                f"planner.heuristic {self.heuristic!r} is unknown", f"use one of {', '.join(HEURISTICS)}"
            )
