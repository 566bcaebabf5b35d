"""The ``ik`` checker on the real Panda model of the PyBullet backend."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reach_helpers import DOWN, grasp_action, push_action, set_arm, tool

from tcf.errors import PluginError
from tcf.interfaces.reachability import ReachabilityChecker, ReachabilityResult
from tcf.registry import BuildContext
from tcf_reachability.config import IkConfig
from tcf_reachability.ik import IkChecker

pytestmark = [pytest.mark.ik, pytest.mark.pybullet]


@pytest.fixture(scope="module")
def checker(reach_robot) -> IkChecker:
    return IkChecker(IkConfig(), BuildContext(seed=0, robot=reach_robot))


def _pose_errors(checker: IkChecker, q: np.ndarray, target) -> tuple[float, float]:
    """Independent check of a solution: FK position error (m) and rotation angle (rad)."""
    reached = checker.forward_kinematics(q)
    pos = float(np.linalg.norm(reached.translation - target.translation))
    cos = (np.trace(reached.rotation.T @ target.rotation) - 1.0) / 2.0
    return pos, float(np.arccos(np.clip(cos, -1.0, 1.0)))


def test_is_a_reachability_checker(checker) -> None:
    assert isinstance(checker, ReachabilityChecker)


def test_ik_recovers_poses_of_random_configurations(checker, reach_robot) -> None:
    """FK of 50 seeded in-limit configurations -> IK from home reaches each within tolerance."""
    arm = reach_robot.arm
    rng = np.random.default_rng(7)
    cfg = checker.cfg
    solved = 0
    for k in range(50):
        target = checker.forward_kinematics(rng.uniform(arm.lower, arm.upper))
        sol = checker.kinematics.solve(target, arm.home, cfg, np.random.default_rng([0, k]))
        assert np.all(sol.q >= arm.lower) and np.all(sol.q <= arm.upper)
        pos, rot = _pose_errors(checker, sol.q, target)
        if sol.success:
            assert pos <= cfg.tolerance_position + 1e-9 and rot <= cfg.tolerance_rotation + 1e-9
            solved += 1
    assert solved >= 48, f"only {solved}/50 poses recovered"


def test_fk_agrees_with_pybullet(checker, reach_robot) -> None:
    """Same URDF, same tool offset: pinocchio's tool pose = the backend's tool_pose() to < 1 mm."""
    rng = np.random.default_rng(3)
    arm = reach_robot.arm
    try:
        for q in [arm.home, *rng.uniform(arm.lower, arm.upper, size=(4, len(arm.joint_names)))]:
            set_arm(reach_robot, q)
            ours, theirs = checker.forward_kinematics(q), reach_robot.tool_pose()
            assert np.linalg.norm(ours.translation - theirs.translation) < 1e-3
            assert np.abs(ours.rotation - theirs.rotation).max() < 1e-3
    finally:
        set_arm(reach_robot, arm.home)


def test_top_down_grasp_is_feasible(checker, reach_robot) -> None:
    action = grasp_action(0.5, 0.0, 0.05)
    result = checker.check(action, reach_robot.arm.home)
    assert isinstance(result, ReachabilityResult)
    assert result.feasible, result.reason
    assert result.failed_waypoint is None
    assert result.labels == ["post_grasp", "approach", "grasp"]
    assert len(result.joint_path) == 3 and result.path_states == 0
    for (name, target), q in zip(action.waypoints, result.joint_path):
        pos, rot = _pose_errors(checker, q, target)
        assert pos <= 1e-3 and rot <= 1e-2, name
        assert np.all(q >= reach_robot.arm.lower) and np.all(q <= reach_robot.arm.upper)
    # Continuity: each waypoint seeded from the previous one stays in the same arm posture.
    steps = [np.abs(b - a).max() for a, b in zip(result.joint_path[:-1], result.joint_path[1:])]
    assert max(steps) < 1.0, steps  # 20 cm and 10 cm moves
    assert [w.name for w in result.waypoints] == ["post_grasp", "approach", "grasp"]


def test_out_of_reach_grasp_is_infeasible(checker, reach_robot) -> None:
    result = checker.check(grasp_action(1.2, 0.0, 0.05), reach_robot.arm.home)
    assert not result.feasible
    assert result.failed_waypoint == "post_grasp"
    assert "no IK solution for 'post_grasp' within 5 restarts" in result.reason
    assert "position error" in result.reason
    assert result.waypoints[-1].attempts == 6


def test_push_with_unreachable_predicted_grasp_is_infeasible(checker, reach_robot) -> None:
    home = reach_robot.arm.home
    ok = checker.check(push_action((0.4, 0.0), 0.10, 0.02, predicted_xy=(0.6, 0.0)), home)
    assert ok.feasible, ok.reason
    assert ok.labels == ["pre_push", "pushing", "midway", "end", "post_push"]
    assert len(ok.predicted_path) == 2
    assert [w.name for w in ok.waypoints][-2:] == ["predicted_approach", "predicted_grasp"]

    bad = checker.check(push_action((0.4, 0.0), 0.10, 0.02, predicted_xy=(1.2, 0.0)), home)
    assert not bad.feasible
    assert bad.failed_waypoint == "predicted_approach"
    assert len(bad.joint_path) == 5  # the push itself was solved
    no_prediction = IkChecker(
        IkConfig(check_predicted_grasp=False), BuildContext(seed=0, robot=reach_robot)
    ).check(push_action((0.4, 0.0), 0.10, 0.02, predicted_xy=(1.2, 0.0)), home)
    assert no_prediction.feasible


def test_same_seed_same_answer(reach_robot, checker) -> None:
    home = reach_robot.arm.home
    actions = [grasp_action(0.55, 0.2, 0.05), grasp_action(1.2, 0.0, 0.05), grasp_action(0.35, -0.3, 0.08)]
    first = [checker.check(a, home) for a in actions]
    other = IkChecker(IkConfig(), BuildContext(seed=0, robot=reach_robot))
    again = [other.check(a, home) for a in reversed(actions)][::-1]
    for a, b in zip(first, again):
        assert a.feasible == b.feasible and a.failed_waypoint == b.failed_waypoint and a.reason == b.reason
        assert len(a.joint_path) == len(b.joint_path)
        assert all(np.array_equal(x, y) for x, y in zip(a.joint_path, b.joint_path))


def test_time_limit_is_enforced(reach_robot) -> None:
    limit = 0.01
    # 50 restarts on an unreachable pose: about 0.35 s without the limit.
    checker = IkChecker(IkConfig(restarts=50, time_limit=limit), BuildContext(seed=0, robot=reach_robot))
    result = checker.check(grasp_action(1.2, 0.0, 0.05), reach_robot.arm.home)
    assert not result.feasible and result.timed_out  # no answer, not "unreachable" (tcf.decision)
    assert result.failed_waypoint == "post_grasp"
    assert result.reason == f"time limit {limit:g} s (reachability.time_limit) reached while solving the IK of 'post_grasp'"
    assert result.waypoints[-1].q is None
    # The deadline is checked every DLS iteration (~50 us); the slack is for a loaded machine.
    assert result.time < limit + 0.1


def test_joint_limit_is_named(reach_robot) -> None:
    """With joints 1, 3, 5 limited to +-0.1 rad, a grasp off to the side fails at joint 1's limit."""
    arm = dataclasses.replace(reach_robot.arm, lower=reach_robot.arm.lower.copy(), upper=reach_robot.arm.upper.copy())
    arm.lower[[0, 2, 4]], arm.upper[[0, 2, 4]] = -0.1, 0.1

    class Robot:
        pass

    robot = Robot()
    robot.arm = arm  # type: ignore[attr-defined]
    checker = IkChecker(IkConfig(restarts=1), BuildContext(seed=0, robot=robot))
    result = checker.check(grasp_action(0.3, 0.4, 0.1), arm.home)
    assert not result.feasible
    assert "joint limit of panda_joint1" in result.reason
    q = result.waypoints[-1].q
    assert q is not None and -0.1 <= q[0] <= 0.1


def test_bad_inputs_raise(checker, reach_robot) -> None:
    with pytest.raises(ValueError, match="q_start"):
        checker.check(grasp_action(0.5, 0.0, 0.05), np.zeros(3))
    action = grasp_action(0.5, 0.0, 0.05)
    action.waypoints[0] = ("post_grasp", dataclasses.replace(tool((0.5, 0.0, 0.35), DOWN), frame="camera"))
    with pytest.raises(ValueError, match="frame 'camera'"):
        checker.check(action, reach_robot.arm.home)


def test_needs_the_robot_backend() -> None:
    with pytest.raises(PluginError, match="needs the robot backend's arm model"):
        IkChecker(IkConfig(), BuildContext(seed=0))
