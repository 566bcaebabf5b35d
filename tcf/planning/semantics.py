"""A reference simulator of the table-clearing domain, independent of any planner and of PDDL.

It applies the state's :class:`tcf.domain.Domain` (the schemas of its action kinds,
Sec. 3.4.3 / Listing 3.1 for the thesis's grasp and push) directly on sets of fact tuples,
so tests can check every plan a planner returns (:func:`validate_plan`) and its optimality
on small states (:func:`optimal_cost`, a uniform-cost search). Preconditions: no forbidden
fact holds (existential variables), every required fact holds, the action is not marked
unreachable; effects: adds, the schema's deletes, and every ``ik_unfeasible_*`` fact gone.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterator

from tcf.domain import GroundAction
from tcf.planning.errors import InvalidPlanError, PlanParseError
from tcf.planning.pddl import split_action
from tcf.planning.state import validate_state
from tcf.symbolic import SymbolicState, format_fact

Fact = tuple[str, ...]
Facts = frozenset[Fact]

_GROUND_CACHE: dict[int, tuple[SymbolicState, dict[str, GroundAction]]] = {}


def ground_actions(state: SymbolicState) -> dict[str, GroundAction]:
    """Plan text -> ground action of ``state``'s problem (object-major order; cached per state object)."""
    key = id(state)
    hit = _GROUND_CACHE.get(key)
    if hit is not None and hit[0] is state:
        return hit[1]
    out = {g.text: g for g in state.planning_domain.ground(state.objects, state.cost_of)}
    if len(_GROUND_CACHE) > 64:
        _GROUND_CACHE.clear()
    _GROUND_CACHE[key] = (state, out)
    return out


def _ground(state: SymbolicState, action: str) -> GroundAction:
    domain = state.planning_domain
    name, args = split_action(action)
    parsed = domain.parse_step(action)
    if parsed is None:
        raise PlanParseError(domain.not_a_step(action), "write actions like (push o2 dir1)")
    if args[0] not in state.objects:
        raise PlanParseError(f"{action!r}: unknown object {args[0]!r}", f"use one of {', '.join(state.objects)}")
    text = parsed[0].text(parsed[1])
    g = ground_actions(state).get(text)
    if g is None:
        bad = [a for a, (_, t) in zip(parsed[1], parsed[0].params) if t == "obj" and a not in state.objects]
        hint = f"unknown object {bad[0]!r}" if bad else "an object appears twice"
        raise PlanParseError(f"{action!r}: {hint}", f"use objects of {', '.join(state.objects)}")
    return g


def _why(fact: Fact, obj: str, name: str) -> str:
    shown = format_fact(fact)
    if fact[0] == "on" and fact[2] == obj:
        return f"{shown}: an object stands on {obj}"
    if fact[0] == "on" and fact[1] == obj:
        return f"{shown}: {obj} stands on {fact[2]}"
    if fact[0].startswith("block_") and len(fact) >= 3:
        return f"{shown}: {fact[1]} blocks {name}ing {fact[2]}" + (f" along {fact[3]}" if len(fact) > 3 else "")
    return shown


def unmet_preconditions(state: SymbolicState, facts: Facts, action: str) -> list[str]:
    """The preconditions of ``action`` that ``facts`` violate, in words (empty = applicable)."""
    g = _ground(state, action)
    unmet = [_why(f, g.obj, g.schema.name) for f in g.forbidden & facts]
    unmet += [f"{format_fact(f)} does not hold" for f in g.required - facts]
    return sorted(unmet)


def applicable(state: SymbolicState, facts: Facts, action: str) -> bool:
    """True when ``action`` can be applied in ``facts`` (the current facts of ``state``'s problem)."""
    g = _ground(state, action)
    return not (g.forbidden & facts) and g.required <= facts


def apply(state: SymbolicState, facts: Facts, action: str) -> Facts:
    """The facts after ``action`` (its preconditions are not checked: see :func:`applicable`)."""
    g = _ground(state, action)
    unreachable = set(state.planning_domain.unreachable_predicates)
    out = {f for f in facts if f[0] not in unreachable and f not in g.deletes}  # any action makes IK answers stale
    return frozenset(out | g.adds)


def cost(state: SymbolicState, action: str) -> int:
    """The cost of ``action``: its schema's constant, or the state's per-ground-action value."""
    return _ground(state, action).cost


def goal_reached(state: SymbolicState, facts: Facts) -> bool:
    """True when every goal object is removed."""
    return all(("removed", o) in facts for o in state.goal_objects)


def validate_plan(state: SymbolicState, plan: list[str]) -> int:
    """The cost of ``plan`` from ``state``; an :class:`InvalidPlanError` names the first bad step."""
    validate_state(state)
    facts: Facts = frozenset(state.facts)
    total = 0
    for i, action in enumerate(plan, 1):
        unmet = unmet_preconditions(state, facts, action)
        if unmet:
            raise InvalidPlanError(
                f"step {i} {action} is not applicable: {'; '.join(unmet)}",
                "the planner's domain differs from the state's (tcf.domain), or the plan is for another state",
            )
        facts = apply(state, facts, action)
        total += cost(state, action)
    if not goal_reached(state, facts):
        left = [o for o in state.goal_objects if ("removed", o) not in facts]
        raise InvalidPlanError(f"the plan ends with {', '.join(left)} not removed", "a plan must reach the goal")
    return total


def actions(state: SymbolicState) -> Iterator[str]:
    """Every ground action of ``state``'s problem."""
    yield from ground_actions(state)


def optimal_cost(state: SymbolicState, max_states: int = 200_000) -> int | None:
    """The optimal plan cost by uniform-cost search, None when unsolvable (small states only).

    Raises ``RuntimeError`` when more than ``max_states`` states are expanded.
    """
    validate_state(state)
    ground = list(ground_actions(state).values())
    unreachable = set(state.planning_domain.unreachable_predicates)
    start: Facts = frozenset(state.facts)
    tie = itertools.count()
    frontier = [(0, next(tie), start)]
    best = {start: 0}
    closed: set[Facts] = set()
    while frontier:
        g, _, facts = heapq.heappop(frontier)
        if facts in closed:
            continue
        if goal_reached(state, facts):
            return g
        closed.add(facts)
        if len(closed) > max_states:
            raise RuntimeError(f"optimal_cost: more than {max_states} states; use a smaller state")
        for a in ground:
            if not (a.forbidden & facts) and a.required <= facts:
                nxt = frozenset({f for f in facts if f[0] not in unreachable and f not in a.deletes} | a.adds)
                ng = g + a.cost
                if ng < best.get(nxt, ng + 1):
                    best[nxt] = ng
                    heapq.heappush(frontier, (ng, next(tie), nxt))
    return None
