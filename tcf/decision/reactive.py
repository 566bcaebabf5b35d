"""``reactive``: the adaptation of Dogar and Srinivasa's framework in the thesis's Ch. 7.

"Considering that the goal is to clear the whole table, their algorithm behaves as a
reactive strategy repeated for each object. We select the target object as the one yielding
the less number of objects that would collide with the end-effector if grasped; if there
are several candidates, the target object is selected randomly." Per iteration:

1. target: the object with the fewest grasp blockers (``on(x, o)`` or ``block_grasp(x, o)``),
   random among ties (seeded);
2. the target's grasp when nothing blocks it; otherwise clear its blockers: grasp a blocker
   that can be grasped, push it (cheapest applicable push first) when it cannot, and when it
   can do neither, clear what prevents those actions: the blocker's own grasp blockers, then
   the objects that block its pushes (up to ``max_depth`` levels). As in the
   thesis ("the objects around the target one are rearranged to make it graspable") the
   target itself is not moved;
3. every candidate action is checked for reachability; an unreachable one gets its
   ``ik_unfeasible_*`` fact (a backtrack) and the next candidate is tried; when the target has
   no reachable candidate, the next target is tried;
4. only when no target can be freed that way (``push_target``, a fallback so that the
   baseline does not stop where a push of the target is the only way on): the targets
   again, in the same order, now also pushing the target itself after its blockers.

No planner is called: the "plan" is the chosen action followed by the target's grasp. The
loop re-perceives after every action, so the target is chosen afresh each iteration (objects
are relabelled, Sec. 3.6).
"""

from __future__ import annotations

import logging
import time
from typing import Any, Iterator

import numpy as np

from tcf.actions import Action
from tcf.domain import GroundAction
from tcf.interfaces.reachability import ReachabilityResult
from tcf.decision.backtracking import ik_fact
from tcf.decision.config import ReactiveStrategyConfig
from tcf.interfaces.strategy import (BACKTRACK_LIMIT, FEASIBLE, GOAL_EMPTY, NO_PLAN, REACHABILITY_TIMEOUT, Decision,
                                     DecisionProblem)
from tcf.planning.semantics import ground_actions
from tcf.registry import BuildContext
from tcf.symbolic import SymbolicState, format_fact

log = logging.getLogger("tcf.planning")


def _removal(state: SymbolicState, obj: str) -> list[GroundAction]:
    return [g for g in ground_actions(state).values() if g.obj == obj and ("removed", obj) in g.adds]


def _blockers(state: SymbolicState, ground: list[GroundAction], obj: str) -> set[str]:
    """The objects named first in the facts of ``state`` that ``ground``'s preconditions forbid (not ``obj``)."""
    return {f[1] for g in ground for f in g.forbidden & state.facts if len(f) >= 3 and f[1] != obj}


def grasp_blockers(state: SymbolicState, obj: str) -> set[str]:
    """The objects that prevent grasping ``obj``: those on it and those its open gripper would hit."""
    return _blockers(state, _removal(state, obj), obj)


def push_blockers(state: SymbolicState, obj: str) -> set[str]:
    """The objects that block some other action of ``obj`` (``block_push(x, obj, d)`` for the thesis's push)."""
    others = [g for g in ground_actions(state).values() if g.obj == obj and ("removed", obj) not in g.adds]
    return _blockers(state, others, obj)


def choose_target(state: SymbolicState, rng: np.random.Generator, exclude: set[str] | frozenset[str] = frozenset()) -> str | None:
    """The goal object with the fewest grasp blockers, drawn with ``rng`` among ties; None if none is left."""
    candidates = sorted(o for o in state.goal_objects if o not in exclude)
    if not candidates:
        return None
    counts = {o: len(grasp_blockers(state, o)) for o in candidates}
    best = min(counts.values())
    ties = [o for o in candidates if counts[o] == best]
    return ties[0] if len(ties) == 1 else ties[int(rng.integers(len(ties)))]


def _applicable(state: SymbolicState, g: GroundAction) -> bool:
    return not (g.forbidden & state.facts) and g.required <= state.facts


def _grasps(state: SymbolicState, obj: str, actions: dict[str, Action]) -> list[Action]:
    """``obj``'s applicable removing actions (its grasp)."""
    return [actions[g.text] for g in _removal(state, obj) if g.text in actions and _applicable(state, g)]


def _pushes(state: SymbolicState, obj: str, actions: dict[str, Action]) -> list[Action]:
    """``obj``'s applicable other actions (the domain's preconditions, Listing 3.1), cheapest first."""
    ground = [g for g in ground_actions(state).values()
              if g.obj == obj and ("removed", obj) not in g.adds and g.text in actions and _applicable(state, g)]
    ranked = sorted(enumerate(ground), key=lambda ig: (ig[1].cost, ig[0]))
    return [actions[g.text] for _, g in ranked]


def reactive_candidates(state: SymbolicState, target: str, actions: dict[str, Action], max_depth: int = 3,
                        push_target: bool = True) -> Iterator[Action]:
    """The actions that free and grasp ``target``, in the order the reactive strategy tries them.

    The target's grasp when nothing blocks it; else, for each blocker (fewest blockers of its
    own first): its grasp if it can be grasped, its applicable pushes, then (recursively, up
    to ``max_depth`` levels) the same for what prevents those: the blocker's grasp blockers,
    then the objects blocking its pushes; finally the target's own pushes when
    ``push_target``. Facts added to ``state`` between yields are seen.
    """
    seen: set[str] = set()

    def clear(obj: str, depth: int, path: frozenset[str]) -> Iterator[Action]:
        yield from _grasps(state, obj, actions)
        yield from _pushes(state, obj, actions)
        if depth < max_depth:
            rank = lambda y: (len(grasp_blockers(state, y)), y)  # noqa: E731
            grasp_side = sorted(grasp_blockers(state, obj) - path, key=rank)
            push_side = sorted(push_blockers(state, obj) - path - set(grasp_side), key=rank)
            for y in grasp_side + push_side:
                yield from clear(y, depth + 1, path | {obj})

    own = _grasps(state, target, actions)
    if own:
        yield from own
        return
    for x in sorted(grasp_blockers(state, target), key=lambda x: (len(grasp_blockers(state, x)), x)):
        for action in clear(x, 1, frozenset({target})):
            if action.pddl not in seen:
                seen.add(action.pddl)
                yield action
    if push_target:
        for action in _pushes(state, target, actions):
            if action.pddl not in seen:
                seen.add(action.pddl)
                yield action


class ReactiveStrategy:
    """Free the least-blocked object and grasp it, one reachable action per iteration."""

    def __init__(self, cfg: ReactiveStrategyConfig, seed: int = 0) -> None:
        self.cfg = cfg
        self.rng = np.random.default_rng(seed)

    def decide(self, problem: DecisionProblem) -> Decision:
        """The first reachable candidate action of the first target that has one."""
        t_start = time.perf_counter()
        sr = problem.state_result
        base: SymbolicState = sr.state
        state = base.copy(goal=list(base.goal_objects))
        timings = {"planning": 0.0, "reachability": 0.0}
        backtracks: list[dict[str, Any]] = []
        given_up: list[str] = []
        reasons: dict[str, str] = {}
        targets: list[dict[str, Any]] = []

        def done(status: str, action: Action | None = None, reach: ReachabilityResult | None = None,
                 target: str | None = None, message: str = "") -> Decision:
            timings["planning"] = time.perf_counter() - t_start - timings["reachability"]
            plan = None
            if action is not None:
                removal = [g.text for g in _removal(state, target)]
                plan = [action.pddl] + ([removal[0]] if removal and action.pddl not in removal else [])
            return Decision(status, action, plan, backtracks, [], list(state.goal_objects), given_up, [], reach,
                            state, timings, message, reasons, info={"strategy": "reactive", "targets": targets})

        if not state.goal_objects:
            return done(GOAL_EMPTY, message="no object left in the goal")
        order: list[str] = []  # targets in the order drawn (pass 2 reuses it)
        passes = (False, True) if self.cfg.push_target else (False,)
        for push_target in passes:
            tried: set[str] = set()
            while True:
                if not push_target:
                    target = choose_target(state, self.rng, tried)
                    if target is not None:
                        order.append(target)
                else:
                    target = next((o for o in order if o not in tried), None)
                if target is None:
                    break
                tried.add(target)
                targets.append({"target": target, "blockers": sorted(grasp_blockers(state, target)),
                                **({"push_target": True} if push_target else {})})
                for action in reactive_candidates(state, target, sr.actions, self.cfg.max_depth, push_target):
                    t0 = time.perf_counter()
                    reach = problem.reachability.check(action, problem.q_start)
                    timings["reachability"] += time.perf_counter() - t0
                    if reach.feasible:
                        return done(FEASIBLE, action, reach, target)
                    if reach.timed_out:  # no answer: not a backtrack (tcf.interfaces.strategy)
                        return done(REACHABILITY_TIMEOUT, action, reach, target,
                                    message=f"the reachability check of {action.pddl} ran out of time: {reach.reason}")
                    fact = ik_fact(action, state.planning_domain)
                    state.facts.add(fact)
                    backtracks.append({"action": action.pddl, "failed_waypoint": reach.failed_waypoint,
                                       "reason": reach.reason, "fact": format_fact(fact)})
                    log.info("reactive backtrack: %s unreachable at %s -> %s", action.pddl, reach.failed_waypoint,
                             format_fact(fact))
                    if len(backtracks) >= problem.max_backtracks:
                        return done(BACKTRACK_LIMIT,
                                    message=f"{problem.max_backtracks} infeasible actions (loop.max_backtracks)")
        given_up.extend(order)
        reasons.update({o: "reactive: no reachable action frees or grasps it" for o in order})
        return done(NO_PLAN, message="no target has a reachable action that frees or grasps it")


def create(cfg: ReactiveStrategyConfig, ctx: BuildContext | None = None) -> ReactiveStrategy:
    """Factory of ``strategy=reactive``; ties are drawn with the run's seed."""
    return ReactiveStrategy(cfg, seed=(ctx.seed if ctx is not None else 0))
