"""Helpers of the tcf-sapien tests: one-box scenes and placing the tool with SAPIEN's IK."""

from __future__ import annotations

import warnings

import numpy as np
import sapien

from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_sapien.backend import SapienRobot

# Tool frame pointing down (approach = -z world), closing direction along world y.
TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])


def one_box_scene(size: float = 0.05, xy: tuple[float, float] = (0.5, 0.0), mass: float = 0.1) -> SceneSpec:
    """A single cube of edge ``size`` (m) resting on the default table at ``xy`` (world)."""
    return SceneSpec(
        "one_box", TableSpec(), BinSpec(), [ObjectSpec("o0", "box", [size] * 3, [xy[0], xy[1], size / 2], mass=mass)]
    )


def ik_for_tool(robot: SapienRobot, tool: Pose) -> np.ndarray:
    """Arm joints (rad) that put the tool frame at ``tool`` (world), by SAPIEN's pinocchio IK.

    Seeded with the current configuration; only the 7 arm joints move (the fingers keep
    their values). The arm's base is at the world origin (default config).
    """
    art = robot.articulation
    model = art.create_pinocchio_model()
    hand = tool @ robot.arm.tool_offset.inverse()
    x, y, z, w = hand.quat_xyzw
    link = [lk.name for lk in art.get_links()].index(robot.arm.ee_link)
    active = [j.name for j in art.get_active_joints()]
    mask = np.array([name in robot.arm.joint_names for name in active], dtype=np.int32)
    with warnings.catch_warnings():  # SAPIEN's wrapper uses a pinocchio attribute pinocchio deprecates
        warnings.simplefilter("ignore", DeprecationWarning)
        q, ok, _ = model.compute_inverse_kinematics(
            link, sapien.Pose(hand.translation, [w, x, y, z]), initial_qpos=art.get_qpos(), active_qmask=mask,
            max_iterations=1000,
        )
    assert ok, f"IK failed for {tool.translation}"
    idx = [active.index(n) for n in robot.arm.joint_names]
    return np.clip(np.asarray(q, float)[idx], robot.arm.lower, robot.arm.upper)


def move_tool(robot: SapienRobot, position: np.ndarray, duration: float = 1.0) -> None:
    """Move the tool (pointing down) to ``position`` (m, world) and check that the arm got there."""
    target = Pose(TOOL_DOWN, position, "world", "tool")
    result = robot.execute_trajectory(ik_for_tool(robot, target)[None, :], duration)
    assert result.reached, result.message
    err = np.linalg.norm(robot.tool_pose().translation - np.asarray(position))
    assert err < 0.003, f"tool {err * 1000:.1f} mm from {position}"
