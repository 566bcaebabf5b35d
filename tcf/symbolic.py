"""Symbolic states and plans of the table-clearing domain (thesis Sec. 3.4).

Facts are tuples of strings, e.g. ``("block_grasp", "o1", "o0")`` for
``(block_grasp o1 o0)``: "o1 prevents grasping o0". Push costs are per (object,
direction) positive integers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tcf.domain import Domain


def format_fact(fact: tuple[str, ...]) -> str:
    """``("on", "o0", "o1")`` -> ``"(on o0 o1)"``."""
    return "(" + " ".join(fact) + ")"


@dataclass
class SymbolicState:
    """Objects, true facts, action costs and the goal objects of one planning problem.

    Attributes:
        objects: the object names (``o0``...).
        facts: the true facts.
        push_costs: ``(object, direction)`` -> cost of the thesis's push (1 when omitted).
        goal: objects to remove; None means every object.
        costs: ``(kind, object, ...)`` -> cost of the ground actions of other kinds with a
            per-ground-action cost (1 when omitted).
        domain: the planning domain (:class:`tcf.domain.Domain`); None: the thesis's grasp and push.
    """

    objects: list[str]
    facts: set[tuple[str, ...]] = field(default_factory=set)
    push_costs: dict[tuple[str, str], int] = field(default_factory=dict)
    goal: list[str] | None = None
    costs: dict[tuple[str, ...], int] = field(default_factory=dict)
    domain: Domain | None = field(default=None, compare=False)

    @property
    def goal_objects(self) -> list[str]:
        """The objects the goal asks to remove."""
        return list(self.objects) if self.goal is None else list(self.goal)

    @property
    def planning_domain(self) -> Domain:
        """The domain this state is planned in (the thesis's when ``domain`` is None)."""
        if self.domain is not None:
            return self.domain
        from tcf.domain import thesis_domain

        return thesis_domain()

    def cost_of(self, name: str, args: tuple[str, ...]) -> int:
        """The cost of the ground action ``(name *args)`` (constant costs come from its schema)."""
        schema = self.planning_domain.schema(name)
        if schema.cost is not None:
            return int(schema.cost)
        if name == "push":  # the thesis's push costs keep their own table (state files: push_costs)
            return int(self.push_costs.get(tuple(args), 1))  # type: ignore[arg-type]
        return int(self.costs.get((name, *args), 1))

    def copy(self, **changes: Any) -> SymbolicState:
        """A copy with its own fact set and cost tables; ``changes`` replace fields (e.g. ``goal``)."""
        fields = {"objects": list(self.objects), "facts": set(self.facts), "push_costs": dict(self.push_costs),
                  "goal": None if self.goal is None else list(self.goal), "costs": dict(self.costs),
                  "domain": self.domain}
        fields.update(changes)
        return SymbolicState(**fields)

    def to_dict(self) -> dict:
        """The ``tcf-plan`` state-file form."""
        out: dict[str, Any] = {
            "objects": list(self.objects),
            "facts": sorted(format_fact(f) for f in self.facts),
            "push_costs": {f"{o} {d}": int(c) for (o, d), c in sorted(self.push_costs.items())},
            "goal": self.goal_objects,
        }
        if self.costs:
            out["costs"] = {" ".join(k): int(c) for k, c in sorted(self.costs.items())}
        if self.domain is not None:
            out["actions"] = [a.name for a in self.domain.actions]
        return out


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
