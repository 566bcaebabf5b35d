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
from tcf.interfaces.reachability import ReachabilityResult
from tcf.interfaces.strategy import DecisionProblem
from tcf.objects import DIRECTIONS
from tcf.planning.backtracking import BACKTRACK_LIMIT, FEASIBLE, GOAL_EMPTY, NO_PLAN, Decision, ik_fact
from tcf.registry import BuildContext
from tcf.strategies.config import ReactiveStrategyConfig
from tcf.symbolic import SymbolicState, format_fact

log = logging.getLogger("tcf.planning")


def grasp_blockers(state: SymbolicState, obj: str) -> set[str]:
    """The objects that prevent grasping ``obj``: those on it and those its open gripper would hit."""
    return {f[1] for f in state.facts if f[0] in ("on", "block_grasp") and len(f) == 3 and f[2] == obj and f[1] != obj}


def push_blockers(state: SymbolicState, obj: str) -> set[str]:
    """The objects that block some push of ``obj`` (``block_push(x, obj, d)``)."""
    return {f[1] for f in state.facts if f[0] == "block_push" and f[2] == obj and f[1] != obj}


def choose_target(state: SymbolicState, rng: np.random.Generator, exclude: set[str] | frozenset[str] = frozenset()) -> str | None:
    """The goal object with the fewest grasp blockers, drawn with ``rng`` among ties; None if none is left."""
    candidates = sorted(o for o in state.goal_objects if o not in exclude)
    if not candidates:
        return None
    counts = {o: len(grasp_blockers(state, o)) for o in candidates}
    best = min(counts.values())
    ties = [o for o in candidates if counts[o] == best]
    return ties[0] if len(ties) == 1 else ties[int(rng.integers(len(ties)))]


def _graspable(state: SymbolicState, obj: str, grasps: dict) -> bool:
    return obj in grasps and not grasp_blockers(state, obj) and ("ik_unfeasible_grasp", obj) not in state.facts


def _pushes(state: SymbolicState, obj: str, pushes: dict) -> list[Action]:
    """``obj``'s applicable pushes (the domain's preconditions, Listing 3.1), cheapest first."""
    if any(f[0] == "on" and obj in (f[1], f[2]) for f in state.facts):
        return []
    out = []
    for d in DIRECTIONS:
        if (obj, d) not in pushes or ("ik_unfeasible_dir", obj, d) in state.facts:
            continue
        if any(f[0] == "block_push" and f[2] == obj and f[3] == d for f in state.facts):
            continue
        out.append(pushes[(obj, d)])
    return sorted(out, key=lambda a: (state.push_costs.get((obj, a.direction), 1), DIRECTIONS.index(a.direction)))


def reactive_candidates(state: SymbolicState, target: str, grasps: dict, pushes: dict, max_depth: int = 3,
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
        if _graspable(state, obj, grasps):
            yield grasps[obj]
        yield from _pushes(state, obj, pushes)
        if depth < max_depth:
            rank = lambda y: (len(grasp_blockers(state, y)), y)  # noqa: E731
            grasp_side = sorted(grasp_blockers(state, obj) - path, key=rank)
            push_side = sorted(push_blockers(state, obj) - path - set(grasp_side), key=rank)
            for y in grasp_side + push_side:
                yield from clear(y, depth + 1, path | {obj})

    if _graspable(state, target, grasps):
        yield grasps[target]
        return
    for x in sorted(grasp_blockers(state, target), key=lambda x: (len(grasp_blockers(state, x)), x)):
        for action in clear(x, 1, frozenset({target})):
            if action.pddl not in seen:
                seen.add(action.pddl)
                yield action
    if push_target:
        for action in _pushes(state, target, pushes):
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
        state = SymbolicState(list(base.objects), set(base.facts), dict(base.push_costs), list(base.goal_objects))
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
                plan = [action.pddl] + ([f"(grasp {target})"] if action.pddl != f"(grasp {target})" else [])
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
                for action in reactive_candidates(state, target, sr.grasps, sr.pushes, self.cfg.max_depth,
                                                  push_target):
                    t0 = time.perf_counter()
                    reach = problem.reachability.check(action, problem.q_start)
                    timings["reachability"] += time.perf_counter() - t0
                    if reach.feasible:
                        return done(FEASIBLE, action, reach, target)
                    fact = ik_fact(action)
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
