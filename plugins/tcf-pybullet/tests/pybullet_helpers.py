"""Helpers of the tcf-pybullet tests: one-box scenes and placing the tool with PyBullet's IK."""

from __future__ import annotations

import numpy as np
import pybullet

from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_pybullet.backend import PybulletRobot

# Tool frame pointing down (approach = -z world), closing direction along world y.
TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])


def one_box_scene(size: float = 0.05, xy: tuple[float, float] = (0.5, 0.0), mass: float = 0.1) -> SceneSpec:
    """A single cube of edge ``size`` (m) resting on the default table at ``xy`` (world)."""
    return SceneSpec(
        "one_box", TableSpec(), BinSpec(), [ObjectSpec("o0", "box", [size] * 3, [xy[0], xy[1], size / 2], mass=mass)]
    )


def ik_for_tool(robot: PybulletRobot, tool: Pose) -> np.ndarray:
    """Arm joints (rad) that put the tool frame at ``tool`` (world), by PyBullet's own IK.

    The IK is seeded with the robot's current state (calculateInverseKinematics does not
    change it). ``currentPositions`` is deliberately not passed: with it, PyBullet 3.2.7's
    solution misses the target by 5 cm.
    """
    hand = tool @ robot.arm.tool_offset.inverse()
    q = pybullet.calculateInverseKinematics(
        robot.robot_body,
        robot.link_index(robot.arm.ee_link),
        list(hand.translation),
        list(hand.quat_xyzw),
        maxNumIterations=500,
        residualThreshold=1e-7,
        physicsClientId=robot.client_id,
    )
    return np.clip(np.array(q[:7]), robot.arm.lower, robot.arm.upper)


def move_tool(robot: PybulletRobot, position: np.ndarray, duration: float = 1.0) -> None:
    """Move the tool (pointing down) to ``position`` (m, world) and check that the arm got there."""
    target = Pose(TOOL_DOWN, position, "world", "tool")
    result = robot.execute_trajectory(ik_for_tool(robot, target)[None, :], duration)
    assert result.reached, result.message
    err = np.linalg.norm(robot.tool_pose().translation - np.asarray(position))
    assert err < 0.003, f"tool {err * 1000:.1f} mm from {position}"
