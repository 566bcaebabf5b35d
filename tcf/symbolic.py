"""Symbolic states and plans of the table-clearing domain (thesis Sec. 3.4).

Facts are tuples of strings, e.g. ``("block_grasp", "o1", "o0")`` for
``(block_grasp o1 o0)``: "o1 prevents grasping o0". Push costs are per (object,
direction) positive integers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

PREDICATES = {
    "removed": 1,
    "on": 2,
    "block_grasp": 2,
    "block_push": 3,
    "ik_unfeasible_dir": 2,
    "ik_unfeasible_grasp": 1,
}


def format_fact(fact: tuple[str, ...]) -> str:
    """``("on", "o0", "o1")`` -> ``"(on o0 o1)"``."""
    return "(" + " ".join(fact) + ")"


@dataclass
class SymbolicState:
    """Objects, true facts, push costs and the goal objects of one planning problem."""

    objects: list[str]
    facts: set[tuple[str, ...]] = field(default_factory=set)
    push_costs: dict[tuple[str, str], int] = field(default_factory=dict)
    goal: list[str] | None = None  # objects to remove; None means every object

    @property
    def goal_objects(self) -> list[str]:
        """The objects the goal asks to remove."""
        return list(self.objects) if self.goal is None else list(self.goal)

    def to_dict(self) -> dict:
        """The ``tcf-plan`` state-file form."""
        return {
            "objects": list(self.objects),
            "facts": sorted(format_fact(f) for f in self.facts),
            "push_costs": {f"{o} {d}": int(c) for (o, d), c in sorted(self.push_costs.items())},
            "goal": self.goal_objects,
        }


@dataclass
class PlanResult:
    """A planner's answer: the plan (ground actions as strings) or None, and how it went."""

    plan: list[str] | None
    cost: float | None
    status: str  # "solved", "unsolvable", "timeout", "error"
    planner: str
    time: float  # wall-clock seconds
    output: str = ""  # the planner's own output, kept for the trace on failure
    # Per-phase wall-clock split (s); keys depend on the planner, e.g. Fast Downward's ``write``,
    # ``subprocess``, ``translate``, ``search``, ``overhead`` (process start-ups), ``python``.
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def solved(self) -> bool:
        """True when a plan was found."""
        return self.plan is not None
