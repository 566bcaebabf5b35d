"""Backtracking and sub-goals (thesis Alg. 1-2, Sec. 3.5) with the real planner and IK on the Panda.

The states are constructed by hand: facts, costs, and grasp/push waypoints (tool poses in
``world``, m) for objects at chosen places, one of them out of the arm's reach (x = 1.2 m).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tcf.actions import GraspAction, PushAction
from tcf.decision.backtracking import plan_with_backtracking
from tcf.objects import DIRECTIONS
from tcf.interfaces.strategy import FEASIBLE, GOAL_EMPTY, NO_PLAN
from tcf.pose import Pose
from tcf.registry import BuildContext, get_registry
from tcf.symbolic import SymbolicState

pytestmark = [pytest.mark.pybullet, pytest.mark.ik, pytest.mark.planner]

DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
UNIT = {"dir1": (1.0, 0.0), "dir2": (-1.0, 0.0), "dir3": (0.0, 1.0), "dir4": (0.0, -1.0)}


def tool(xyz, rotation=DOWN) -> Pose:
    return Pose(rotation, np.asarray(xyz, float), "world", "tool")


def grasp(obj: str, x: float, y: float, z: float = 0.03) -> GraspAction:
    """Top-down grasp at (x, y, z) with post-grasp 30 cm and approach 10 cm above."""
    return GraspAction(obj, [("post_grasp", tool((x, y, z + 0.3))), ("approach", tool((x, y, z + 0.1))),
                             ("grasp", tool((x, y, z)))])


def push(obj: str, d: str, x: float, y: float, length: float = 0.06, z: float = 0.03) -> PushAction:
    """Push the object at (x, y) along dir ``d`` (world +-x, +-y) from 8 cm behind it, wide pose (Eq. 5.1.1)."""
    u = np.array([*UNIT[d], 0.0])
    n = np.array([0.0, 0.0, 1.0])
    rot = np.array([-u, np.cross(n, u), -n]).T
    start = np.array([x, y, z]) - 0.08 * u
    end = start + (0.05 + length) * u
    moved = np.array([x, y, z]) + length * u
    return PushAction(
        obj,
        [("pre_push", tool(start + 0.3 * n, rot)), ("pushing", tool(start, rot)),
         ("midway", tool((start + end) / 2, rot)), ("end", tool(end, rot)), ("post_push", tool(end + 0.3 * n, rot))],
        direction=d, length=length, cost=1,
        predicted_grasp=[("approach", tool(moved + 0.1 * n)), ("grasp", tool(moved))],
    )


def state_result(objects: dict[str, tuple[float, float]], facts: set, costs: dict[str, int],
                 grasp_at: dict[str, tuple[float, float]] | None = None) -> SimpleNamespace:
    """A StateResult-like object: the symbolic state and the actions of objects at (x, y) (m)."""
    grasp_at = {**objects, **(grasp_at or {})}
    grasps = {o: grasp(o, *grasp_at[o]) for o in objects}
    pushes = {(o, d): push(o, d, *xy) for o, xy in objects.items() for d in DIRECTIONS}
    push_costs = {(o, d): costs[o] for o in objects for d in DIRECTIONS}
    actions = {a.pddl: a for a in [*grasps.values(), *pushes.values()]}
    return SimpleNamespace(state=SymbolicState(list(objects), set(facts), push_costs), grasps=grasps, pushes=pushes,
                           actions=actions)


@pytest.fixture(scope="module")
def backends():
    registry = get_registry()
    robot = registry.create("robot", {"name": "pybullet"}, BuildContext())
    ik = registry.create("reachability", {"name": "ik"}, BuildContext(seed=0, robot=robot))
    planner = registry.create("planner", {"name": "fast_downward"}, BuildContext())
    yield robot, ik, planner
    robot.close()


def test_unreachable_object_gets_ik_facts_and_the_rest_is_planned(backends, tmp_path) -> None:
    """o1 at x = 1.2 m blocks o0's grasp: all five o1 actions fail IK, then o0 is pushed first.

    The domain (Listing 3.1) deletes every ik_unfeasible fact after any action, so a plan
    that acts on o0 first and grasps o1 later still exists: o1 stays in the goal here.
    """
    robot, ik, planner = backends
    sr = state_result({"o0": (0.5, 0.0), "o1": (1.2, 0.0)}, {("block_grasp", "o1", "o0")}, {"o0": 5, "o1": 1})
    decision = plan_with_backtracking(sr, planner, ik, robot.arm.home, tmp_path, max_backtracks=20)
    assert decision.status == FEASIBLE, decision.message
    facts = decision.state.facts
    assert ("ik_unfeasible_grasp", "o1") in facts
    assert all(("ik_unfeasible_dir", "o1", d) in facts for d in DIRECTIONS)
    assert not any(f[0].startswith("ik_unfeasible") and f[1] == "o0" for f in facts)
    assert [b["fact"] for b in decision.backtracks] == ["(ik_unfeasible_grasp o1)"] + [
        f"(ik_unfeasible_dir o1 {d})" for d in DIRECTIONS
    ]
    assert all(b["failed_waypoint"] for b in decision.backtracks)
    assert decision.action is not None and decision.action.obj == "o0" and decision.action.kind == "push"
    assert decision.reachability is not None and decision.reachability.feasible
    assert decision.plan[0] == decision.action.pddl and "(grasp o0)" in decision.plan
    assert (tmp_path / "plan_00" / "problem.pddl").is_file() and (tmp_path / "plan_05" / "problem.pddl").is_file()
    assert sr.state.facts == {("block_grasp", "o1", "o0")}  # the caller's state is not modified


def test_sub_goal_drops_the_unreachable_object(backends, tmp_path) -> None:
    """The next iteration: o0 is gone, o1 is alone and out of reach -> five backtracks, no plan,
    o1 leaves the goal and the goal is empty (Alg. 1 lines 22-24): nothing to execute."""
    robot, ik, planner = backends
    sr = state_result({"o1": (1.2, 0.0)}, set(), {"o1": 1})
    decision = plan_with_backtracking(sr, planner, ik, robot.arm.home, tmp_path)
    assert len(decision.backtracks) == 5 and decision.plans[-1]["status"] == "unsolvable"
    assert decision.dropped == ["o1"] and decision.goal == []
    assert decision.status == GOAL_EMPTY and decision.action is None


def test_sub_goal_checks_the_unknown_actions_lazily(backends, tmp_path) -> None:
    """No plan after one backtrack: o1's four pushes are checked now; o1 is dropped, reachable o0 is not."""
    robot, ik, planner = backends
    facts = {("block_grasp", "o1", "o0")}
    facts |= {("block_push", "o1", "o0", d) for d in DIRECTIONS} | {("block_push", "o0", "o1", d) for d in DIRECTIONS}
    sr = state_result({"o0": (0.5, 0.0), "o1": (1.2, 0.0)}, facts, {"o0": 1, "o1": 1})
    decision = plan_with_backtracking(sr, planner, ik, robot.arm.home, tmp_path)
    assert [b["action"] for b in decision.backtracks] == ["(grasp o1)"]
    assert sorted(c["action"] for c in decision.lazy_checks) == [f"(push o1 {d})" for d in DIRECTIONS]
    assert not any(c["feasible"] for c in decision.lazy_checks)
    assert decision.dropped == ["o1"]
    # o0 stays blocked by o1, which is still on the table: no plan, and o0 is not dropped
    assert decision.status == NO_PLAN and decision.action is None and decision.goal == ["o0"]


def test_infeasible_first_action_once_then_replan_succeeds(backends, tmp_path) -> None:
    """o1's grasp waypoints are out of reach but its pushes are not: one backtrack, then (push o1 d)."""
    robot, ik, planner = backends
    sr = state_result({"o0": (0.5, 0.0), "o1": (0.5, 0.15)}, {("block_grasp", "o1", "o0")}, {"o0": 5, "o1": 1},
                      grasp_at={"o1": (1.2, 0.15)})
    decision = plan_with_backtracking(sr, planner, ik, robot.arm.home, tmp_path)
    assert decision.status == FEASIBLE
    assert decision.backtracks == [{"action": "(grasp o1)", "failed_waypoint": "post_grasp",
                                    "reason": decision.backtracks[0]["reason"], "fact": "(ik_unfeasible_grasp o1)"}]
    assert len(decision.plans) == 2 and decision.replans == 1
    assert decision.action is not None and decision.action.kind == "push" and decision.action.obj == "o1"
    assert decision.goal == ["o0", "o1"] and decision.dropped == []
    record = decision.to_dict()
    assert record["ik_facts"] == ["(ik_unfeasible_grasp o1)"] and record["action"] == decision.action.pddl


def test_relational_sub_goal_keeps_the_removable_objects(backends, tmp_path) -> None:
    """o0 and o1 block each other's grasps and pushes (a deadlock); o2 is free: without the
    relational sub-goal there is no plan, with it the goal is {o2} and o2 is grasped."""
    robot, ik, planner = backends
    facts = {("block_grasp", "o0", "o1"), ("block_grasp", "o1", "o0")}
    facts |= {("block_push", a, b, d) for a, b in (("o0", "o1"), ("o1", "o0")) for d in DIRECTIONS}
    sr = state_result({"o0": (0.45, -0.1), "o1": (0.45, -0.04), "o2": (0.5, 0.15)}, facts, {"o0": 1, "o1": 1, "o2": 1})
    strict = plan_with_backtracking(sr, planner, ik, robot.arm.home, None, relational_subgoals=False)
    assert strict.status == NO_PLAN and strict.action is None and strict.backtracks == []
    decision = plan_with_backtracking(sr, planner, ik, robot.arm.home, tmp_path)
    assert decision.status == FEASIBLE and decision.action.pddl == "(grasp o2)"
    assert sorted(decision.dropped) == ["o0", "o1"] and decision.goal == ["o2"]
    assert decision.backtracks == [] and decision.lazy_checks == []


def test_a_deadlock_is_decided_again_with_the_shoves_allowed(backends, tmp_path) -> None:
    """Two objects block each other's grasp and every push; one of those blocks, (push o0 dir4), is
    only a shove (o1 stands in the gripper's approach). The loop's first last resort decides again
    on Alg. 4's state: that push is chosen, the strict decision is kept as superseded."""
    from tcf.decision.checks import PhysicalChecks
    from tcf.decision.last_resorts import build_last_resorts, decide_with_last_resorts
    from tcf.state.generator import StateResult
    from tcf.state.predicates import PushResult

    robot, ik, planner = backends
    facts = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1")}
    facts |= {("block_push", "o1", "o0", d) for d in DIRECTIONS} | {("block_push", "o0", "o1", d) for d in DIRECTIONS}
    sr = state_result({"o0": (0.5, 0.0), "o1": (0.5, 0.05)}, facts, {"o0": 1, "o1": 1})
    results = {(o, d): PushResult(0.06, [1 - int(o[1])], 1, 0.05, shoved=[1] if (o, d) == ("o0", "dir4") else [])
               for o in ("o0", "o1") for d in DIRECTIONS}
    from tcf.actions import KindOutput

    def outputs(push_results):  # noqa: ANN001, ANN202
        return {"grasp": KindOutput(actions={(o,): a for o, a in sr.grasps.items()}),
                "push": KindOutput(actions=dict(sr.pushes), info={"results": push_results})}

    state = StateResult(sr.state, sr.actions, outputs(results))
    assert state.shove_facts() == {("block_push", "o1", "o0", "dir4")}
    calls = []

    def decide(st, subdir):
        calls.append(subdir)
        return plan_with_backtracking(st, planner, ik, robot.arm.home, tmp_path / (subdir or "strict"))

    checks, resorts = PhysicalChecks(ik, []), build_last_resorts(["shove", "tipping"])
    decision, superseded = decide_with_last_resorts(decide, state, checks, resorts)
    assert calls == ["", "shoving_allowed"]
    assert [(k, d.status) for k, d in superseded] == [("shove_fallback", NO_PLAN)]
    assert decision.status == FEASIBLE and decision.action.pddl == "(push o0 dir4)"
    assert ("block_push", "o1", "o0", "dir4") in state.state.facts  # the caller's state is kept

    # Without a shove among the blocks the deadlock stands: one decision, no last resort.
    plain = StateResult(sr.state, sr.actions,
                        outputs({k: PushResult(0.06, r.blockers, 1, 0.05) for k, r in results.items()}))
    calls.clear()
    decision, superseded = decide_with_last_resorts(decide, plain, checks, resorts)
    assert calls == [""] and not superseded and decision.status == NO_PLAN

    # rules=thesis has no last resorts: the deadlock stands even with a shove among the blocks.
    calls.clear()
    decision, superseded = decide_with_last_resorts(decide, state, checks, build_last_resorts([]))
    assert calls == [""] and not superseded and decision.status == NO_PLAN


def test_the_tipping_last_resort_decides_again_with_tipping_allowed_then_restores_the_check() -> None:
    """No action without a push the tipping check rejects: the last resort decides again with the check
    allowed (trace key tipping_fallback); afterwards the check rejects again. It applies only when the
    check rejected something, and not at all without it in loop.last_resorts."""
    from tcf.decision.checks import PhysicalChecks, Tipping
    from tcf.decision.last_resorts import build_last_resorts, decide_with_last_resorts
    from tcf.gripper import GripperParams
    from tcf.interfaces.reachability import ReachabilityResult
    from tcf.interfaces.strategy import Decision
    from tcf.state.from_scene import table_plane

    class Tips(Tipping):
        def reject(self, action, scene):  # noqa: ANN001, ANN201
            return "would tip it over" if self.friction > 0 else None

    class Feasible:
        def check(self, action, q_start):  # noqa: ANN001, ANN201
            return ReachabilityResult(True)

    act = push("o0", "dir1", 0.5, 0.0)
    state = SimpleNamespace(shove_facts=set)  # no shoves: the shove resort never applies
    calls: list[str] = []

    def decide_with(checks):  # noqa: ANN001, ANN202
        def decide(st, subdir):  # noqa: ANN001, ANN202
            calls.append(subdir)
            ok = checks.check(act, None).feasible
            return Decision(FEASIBLE if ok else NO_PLAN, act if ok else None, None, [], [], [], [], [], None, None)
        return decide

    for friction, names, expected in ((0.5, ["shove", "tipping"], ["", "tipping_allowed"]),
                                      (0.5, [], [""]), (0.0, ["tipping"], [""])):
        checks = PhysicalChecks(Feasible(), [Tips(GripperParams(), friction)])
        checks.update([], table_plane(0.0), set())
        calls.clear()
        decision, superseded = decide_with_last_resorts(decide_with(checks), state, checks, build_last_resorts(names))
        assert calls == expected, (friction, names)
        assert [k for k, _ in superseded] == (["tipping_fallback"] if len(expected) == 2 else [])
        assert (decision.status == FEASIBLE) == (len(expected) == 2 or friction == 0.0)
        assert checks.check(act, None).feasible == (friction == 0.0)  # the relaxation ended with the decision
