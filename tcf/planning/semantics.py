"""A reference simulator of the table-clearing domain, independent of any planner and of PDDL.

It implements Sec. 3.4.3 / Listing 3.1 directly on sets of fact tuples (see
:mod:`tcf.planning.pddl` for the rules) so tests can check every plan a planner returns
(:func:`validate_plan`) and its optimality on small states (:func:`optimal_cost`, a
uniform-cost search).
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterator

from tcf.planning.errors import InvalidPlanError, PlanParseError
from tcf.planning.pddl import GRASP_COST, split_action
from tcf.planning.state import DIRECTIONS, push_cost, validate_state
from tcf.symbolic import SymbolicState, format_fact

Fact = tuple[str, ...]
Facts = frozenset[Fact]

_IK = ("ik_unfeasible_dir", "ik_unfeasible_grasp")


def _check_action(state: SymbolicState, action: str) -> tuple[str, tuple[str, ...]]:
    name, args = split_action(action)
    ok = (name == "grasp" and len(args) == 1) or (name == "push" and len(args) == 2 and args[1] in DIRECTIONS)
    if not ok:
        raise PlanParseError(f"{action!r} is neither (grasp o) nor (push o d)", "write actions like (push o2 dir1)")
    if args[0] not in state.objects:
        raise PlanParseError(f"{action!r}: unknown object {args[0]!r}", f"use one of {', '.join(state.objects)}")
    return name, args


def unmet_preconditions(state: SymbolicState, facts: Facts, action: str) -> list[str]:
    """The preconditions of ``action`` that ``facts`` violate, in words (empty = applicable)."""
    name, args = _check_action(state, action)
    o = args[0]
    unmet = []
    for f in facts:
        if f[0] == "on" and f[2] == o:
            unmet.append(f"{format_fact(f)}: an object stands on {o}")
    if name == "grasp":
        unmet += [f"{format_fact(f)}: {f[1]} blocks grasping {o}" for f in facts if f[0] == "block_grasp" and f[2] == o]
        if ("ik_unfeasible_grasp", o) in facts:
            unmet.append(f"(ik_unfeasible_grasp {o})")
    else:
        d = args[1]
        unmet += [
            f"{format_fact(f)}: {f[1]} blocks pushing {o} along {d}"
            for f in facts
            if f[0] == "block_push" and f[2] == o and f[3] == d
        ]
        unmet += [f"{format_fact(f)}: {o} stands on {f[2]}" for f in facts if f[0] == "on" and f[1] == o]
        if ("ik_unfeasible_dir", o, d) in facts:
            unmet.append(f"(ik_unfeasible_dir {o} {d})")
    return sorted(unmet)


def applicable(state: SymbolicState, facts: Facts, action: str) -> bool:
    """True when ``action`` can be applied in ``facts`` (the current facts of ``state``'s problem)."""
    return not unmet_preconditions(state, facts, action)


def apply(state: SymbolicState, facts: Facts, action: str) -> Facts:
    """The facts after ``action`` (its preconditions are not checked: see :func:`applicable`)."""
    name, args = _check_action(state, action)
    o = args[0]
    out = {f for f in facts if f[0] not in _IK}  # any action makes every IK answer stale
    if name == "grasp":
        out.add(("removed", o))
        out = {f for f in out if not (f[0] in ("on", "block_grasp", "block_push") and f[1] == o)}
    else:
        out = {f for f in out if not (f[0] in ("block_push", "block_grasp") and (f[1] == o or f[2] == o))}
    return frozenset(out)


def cost(state: SymbolicState, action: str) -> int:
    """The cost of ``action``: 1 for a grasp, the state's push cost for a push."""
    name, args = _check_action(state, action)
    return GRASP_COST if name == "grasp" else push_cost(state, args[0], args[1])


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
                "the planner's domain differs from Sec. 3.4.3, or the plan is for another state",
            )
        facts = apply(state, facts, action)
        total += cost(state, action)
    if not goal_reached(state, facts):
        left = [o for o in state.goal_objects if ("removed", o) not in facts]
        raise InvalidPlanError(f"the plan ends with {', '.join(left)} not removed", "a plan must reach the goal")
    return total


def actions(state: SymbolicState) -> Iterator[str]:
    """Every ground action of ``state``'s problem."""
    for o in state.objects:
        yield f"(grasp {o})"
        for d in DIRECTIONS:
            yield f"(push {o} {d})"


def optimal_cost(state: SymbolicState, max_states: int = 200_000) -> int | None:
    """The optimal plan cost by uniform-cost search, None when unsolvable (small states only).

    Raises ``RuntimeError`` when more than ``max_states`` states are expanded.
    """
    validate_state(state)
    all_actions = list(actions(state))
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
        for action in all_actions:
            if applicable(state, facts, action):
                nxt = apply(state, facts, action)
                ng = g + cost(state, action)
                if ng < best.get(nxt, ng + 1):
                    best[nxt] = ng
                    heapq.heappush(frontier, (ng, next(tie), nxt))
    return None
