"""Planning with backtracking and sub-goals (thesis Alg. 1 lines 9-24, Alg. 2, Sec. 3.5).

:func:`plan_with_backtracking` plans from the symbolic state without reachability limits,
checks the reachability of the plan's *first* action only and, when it is infeasible, adds
``(ik_unfeasible_grasp o)`` / ``(ik_unfeasible_dir o d)`` and replans. When no plan exists,
the objects the robot provably cannot interact with (their grasp and all four pushes are
unreachable) are dropped from the goal (sub-goals) and it replans with the rest; it stops
when a feasible first action is found, the goal is empty, or nothing more can be dropped.

Reachability is lazy as in the thesis: an action's IK is solved only when a plan starts with
it, or (sub-goals) when an object already has an unreachable action and the goal is not
achievable, to decide whether the object is out of reach altogether. Joint values are rad,
times wall-clock seconds.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tcf.actions import Action
from tcf.domain import Domain
from tcf.interfaces.planner import SymbolicPlanner
from tcf.interfaces.reachability import ReachabilityChecker, ReachabilityResult
from tcf.interfaces.strategy import (BACKTRACK_LIMIT, FEASIBLE, GOAL_EMPTY, NO_PLAN, PLANNER_FAILED,
                                     REACHABILITY_TIMEOUT, Decision)
from tcf.planning.errors import PlanningError
from tcf.symbolic import PlanResult, SymbolicState, format_fact

if TYPE_CHECKING:
    from tcf.state.generator import StateResult

log = logging.getLogger("tcf.planning")


def ik_fact(action: Action, domain: Domain | None = None) -> tuple[str, ...]:
    """The ``ik_unfeasible_*`` fact that marks ``action`` unreachable (its kind's unreachable predicate)."""
    from tcf.domain import thesis_domain

    schema = (domain or thesis_domain()).schema(action.kind)
    return (schema.unreachable, *action.ground_args)


def action_of(step: str, actions: dict[str, Action]) -> Action:
    """The geometric action of a plan step ``"(grasp o1)"`` / ``"(push o1 dir2)"`` (``actions``: plan text -> action)."""
    key = "(" + " ".join(step.strip().strip("()").lower().split()) + ")"
    try:
        return actions[key]
    except KeyError:
        raise PlanningError(
            f"plan step {step!r} names no action of the state (objects {sorted({a.obj for a in actions.values()})})",
            "plan from the state the actions were generated with",
        ) from None


def _actions_of(obj: str, actions: dict[str, Action]) -> list[Action]:
    """Every action of ``obj`` (its grasp and its pushes dir1..dir4 for the thesis's kinds), in order."""
    return [a for a in actions.values() if a.obj == obj]


def _unreachable(state: SymbolicState, obj: str, actions: dict[str, Action]) -> list[bool]:
    """Known-unreachable flags of ``obj``'s actions (in :func:`_actions_of` order)."""
    domain = state.planning_domain
    return [ik_fact(a, domain) in state.facts for a in _actions_of(obj, actions)]


def removing_kinds(domain: Domain) -> set[str]:
    """The kinds whose effect removes an object (``grasp``): the others are priced out by ``allow_push=False``."""
    return {a.name for a in domain.actions if any(atom.predicate == "removed" for atom in a.adds)}


class _CheckTimedOut(Exception):
    """A reachability check returned ``timed_out``: ends the decision with ``reachability_timeout``."""

    def __init__(self, action: Action, result: ReachabilityResult) -> None:
        super().__init__(result.reason)
        self.action, self.result = action, result


def plan_with_backtracking(
    state_result: StateResult,
    planner: SymbolicPlanner,
    reachability: ReachabilityChecker,
    q_start: np.ndarray,
    workdir: Path | None = None,
    max_backtracks: int = 20,
    max_plans: int = 60,
    relational_subgoals: bool = True,
    exclude: dict[str, str] | None = None,
    allow_push: bool = True,
) -> Decision:
    """Find a plan whose first action is reachable from ``q_start`` (rad), or say why there is none.

    Args:
        state_result: the state and its actions (``state``, ``actions``:
            plan text -> action); its state is not modified (a copy is planned on).
        planner: the symbolic planner.
        reachability: checks an action's waypoints (tool poses in ``world``) from ``q_start``.
        q_start: the arm's joints when the action starts (rad), e.g. home.
        workdir: planner files go to ``workdir/plan_KK/`` for the k-th call (none when None).
        max_backtracks: stop after this many infeasible first actions.
        max_plans: stop after this many planner calls (a guard; each call adds a fact or
            drops an object, so 5 x objects + 1 calls always suffice).
        relational_subgoals: when no plan exists and no object is out of reach, keep in the
            goal only the objects that can be removed on their own (one planner call each),
            so a deadlocked cluster (objects blocking each other's grasps and pushes) does
            not stop the rest of the table from being cleared. The thesis proposes such
            sub-goals (Sec. 1.3) but drops objects only for reachability (Sec. 3.5); False
            is that rule alone.
        exclude: objects to leave out of the goal from the start, with the reason (e.g. too
            wide for the gripper); recorded in ``dropped`` / ``drop_reasons``.
        allow_push: False plans grasps only (the ``grasp_only`` baseline): every push costs
            ``len(objects) + 1``, more than any grasp-only plan (at most one grasp per
            object), so the optimal plan has a push only when no grasp-only plan exists, and
            such a plan counts as unsolvable (status ``needs_push`` in ``plans``). Exact with
            any optimal planner; with a satisficing one it may miss a grasp-only plan.

    Returns:
        A :class:`Decision`; ``status == "feasible"`` iff ``action`` is set.
    """
    base: SymbolicState = state_result.state
    actions: dict[str, Action] = state_result.actions
    state = base.copy(goal=list(base.goal_objects))
    domain = state.planning_domain
    if not allow_push:  # every non-removing ground action costs more than any plan without them
        price = len(state.objects) + 1
        keep = removing_kinds(domain)
        for g in domain.ground(state.objects):
            if g.schema.name not in keep and g.schema.cost is None:
                if g.schema.name == "push":
                    state.push_costs[g.args] = price  # type: ignore[index]
                else:
                    state.costs[(g.schema.name, *g.args)] = price
    backtracks: list[dict[str, Any]] = []
    lazy: list[dict[str, Any]] = []
    plans: list[dict[str, Any]] = []
    dropped: list[str] = []
    reasons: dict[str, str] = {}
    for obj, why in (exclude or {}).items():
        if obj in state.goal_objects:
            dropped.append(obj)
            reasons[obj] = why
    state.goal = [o for o in state.goal_objects if o not in reasons]
    timings = {"planning": 0.0, "reachability": 0.0}
    checked: dict[str, ReachabilityResult] = {}

    def check(action: Action) -> ReachabilityResult:
        t0 = time.perf_counter()
        result = reachability.check(action, q_start)
        timings["reachability"] += time.perf_counter() - t0
        checked[action.pddl] = result
        if result.timed_out:  # no answer: not a backtrack, not a reason to drop an object
            raise _CheckTimedOut(action, result)
        return result

    def done(status: str, plan: list[str] | None = None, action: Action | None = None,
             reach: ReachabilityResult | None = None, message: str = "") -> Decision:
        return Decision(status, action, plan, backtracks, lazy, list(state.goal_objects), dropped, plans,
                        reach, state, timings, message, reasons)

    plan: list[str] | None = None
    try:  # a check that ran out of time ends the decision (check() raises _CheckTimedOut)
        relational_done = False
        while True:
            if not state.goal_objects:
                return done(GOAL_EMPTY, plan, message="no object left in the goal")
            if len(plans) >= max_plans:
                return done(PLANNER_FAILED, plan, message=f"{max_plans} planner calls without a decision")
            call_dir = None if workdir is None else Path(workdir) / f"plan_{len(plans):02d}"
            if call_dir is not None:
                call_dir.mkdir(parents=True, exist_ok=True)
            t0 = time.perf_counter()
            result: PlanResult = _without_pushes(planner.plan(state, call_dir), allow_push, domain)
            timings["planning"] += time.perf_counter() - t0
            plans.append({"plan": result.plan, "status": result.status, "cost": result.cost, "time": result.time,
                          "goal": list(state.goal_objects),
                          "workdir": None if call_dir is None else str(call_dir)})
            if result.solved:
                plan = list(result.plan or [])
                if not plan:  # the goal already holds (cannot happen for fresh objects): nothing to do
                    return done(GOAL_EMPTY, plan, message="the planner returned an empty plan")
                action = action_of(plan[0], actions)
                reach = checked.get(action.pddl) or check(action)
                if reach.feasible:
                    return done(FEASIBLE, plan, action, reach)
                fact = ik_fact(action, domain)
                state.facts.add(fact)
                backtracks.append({"action": action.pddl, "failed_waypoint": reach.failed_waypoint,
                                   "reason": reach.reason, "fact": format_fact(fact)})
                log.info("backtrack: %s unreachable at %s -> %s", action.pddl, reach.failed_waypoint, format_fact(fact))
                if len(backtracks) >= max_backtracks:
                    return done(BACKTRACK_LIMIT, plan, message=f"{max_backtracks} infeasible first actions (loop.max_backtracks)")
                continue
            if result.status not in ("unsolvable", "needs_push"):
                # A timeout or a planner error proves nothing about the goal: no object is dropped for
                # it, the decision fails cleanly (the loop counts an iteration without an action).
                return done(PLANNER_FAILED, None, message=planner_failure(result))
            plan = None
            drop = _sub_goal(state, actions, checked, check, lazy)
            why = "grasp and pushes unreachable"
            note = ""
            if not drop and relational_subgoals and len(state.goal_objects) > 1 and not relational_done:
                relational_done = True  # once per decision: the singles' answers do not change
                drop, removable, failed = _relational_sub_goal(state, planner, workdir, plans, timings, allow_push)
                if failed is not None:
                    return done(PLANNER_FAILED, None, message=planner_failure(failed) + " (planning a goal object alone)")
                why = "relationally blocked: no plan removes it on its own"
                note = (" and no goal object can be removed on its own (a deadlock)" if not removable
                        else " although each goal object alone can be removed")
            if not drop:
                return done(NO_PLAN, None, message="no plan, no goal object is out of reach" + note)
            dropped.extend(drop)
            reasons.update({o: why for o in drop})
            state.goal = [o for o in state.goal_objects if o not in drop]
            log.info("sub-goal: dropped %s (%s); goal %s", ", ".join(drop), why, state.goal)
    except _CheckTimedOut as stop:
        return done(REACHABILITY_TIMEOUT, plan, stop.action, stop.result,
                    message=f"the reachability check of {stop.action.pddl} ran out of time: {stop.result.reason}")


def _sub_goal(state: SymbolicState, actions: dict[str, Action], checked: dict, check: Any,
              lazy: list[dict[str, Any]]) -> list[str]:
    """The goal objects whose actions are all unreachable (updateGoal of Alg. 1; five for the thesis's kinds).

    Candidates are goal objects with at least one known unreachable action; their unknown
    actions are checked now (stopping at the first reachable one), and the facts are added.
    """
    drop = []
    domain = state.planning_domain
    for obj in state.goal_objects:
        flags = _unreachable(state, obj, actions)
        if not any(flags):
            continue
        for action, known in zip(_actions_of(obj, actions), flags):
            if known:
                continue
            reach = checked.get(action.pddl) or check(action)
            fact = ik_fact(action, domain)
            lazy.append({"action": action.pddl, "feasible": reach.feasible, "failed_waypoint": reach.failed_waypoint,
                         "reason": reach.reason, "fact": None if reach.feasible else format_fact(fact)})
            if reach.feasible:
                break
            state.facts.add(fact)
        if all(_unreachable(state, obj, actions)):
            drop.append(obj)
    return drop


def planner_failure(result: PlanResult) -> str:
    """Why a planner call gave no answer: its status and the first line of its note.

    The planners' notes name the limit and its key for a timeout, e.g. ``stopped at the 10 s
    time limit (planner.time_limit)``.
    """
    first = next((line.strip() for line in (result.output or "").splitlines() if line.strip()), "")
    return f"planner {result.planner}: {result.status}" + (f" ({first[:300]})" if first else "")


def _without_pushes(result: PlanResult, allow_push: bool, domain: Domain) -> PlanResult:
    """``result``, or (``allow_push`` False and its plan has a non-removing step) the same answer as unsolvable."""
    keep = removing_kinds(domain)
    if allow_push or not result.solved or all(step.strip("( ").split()[0] in keep for step in result.plan or []):
        return result
    return PlanResult(None, None, "needs_push", result.planner, result.time, result.output, dict(result.timings))


def _relational_sub_goal(state: SymbolicState, planner: SymbolicPlanner, workdir: Path | None,
                         plans: list[dict[str, Any]], timings: dict[str, float],
                         allow_push: bool = True) -> tuple[list[str], list[str], PlanResult | None]:
    """(objects to drop, objects removable on their own, the failed call), planning for each goal object alone.

    Nothing is dropped when every object alone is removable (the conflict is between goals)
    or when none is (nothing would be left to plan for). A call that times out or fails says
    nothing about its object: the search stops there and that call is returned third (else None).
    """
    keep, drop = [], []
    for obj in state.goal_objects:
        single = state.copy(goal=[obj])
        call_dir = None if workdir is None else Path(workdir) / f"plan_{len(plans):02d}_{obj}"
        if call_dir is not None:
            call_dir.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        result = _without_pushes(planner.plan(single, call_dir), allow_push, state.planning_domain)
        timings["planning"] += time.perf_counter() - t0
        plans.append({"plan": result.plan, "status": result.status, "cost": result.cost, "time": result.time,
                      "goal": [obj], "workdir": None if call_dir is None else str(call_dir)})
        if not result.solved and result.status not in ("unsolvable", "needs_push"):
            return [], keep, result
        (keep if result.solved else drop).append(obj)
    return (drop if keep and drop else []), keep, None
