"""Physical interaction: friction grasps, constraint grasps, pushing, the tool frame's position."""

from __future__ import annotations

import numpy as np
import pytest
from pybullet_helpers import move_tool, one_box_scene

from tcf_pybullet.backend import create
from tcf_pybullet.config import PybulletConfig

pytestmark = pytest.mark.pybullet

BOX = 0.05  # edge of the test cube (m)
# Thesis grasp pose: the closing point half a finger height (2.25 cm) below the top face.
GRASP_Z = BOX - 0.0225


def _grasp_and_lift(robot, lift: float = 0.20) -> tuple[float, np.ndarray, np.ndarray]:
    """Approach from 10 cm above, close, lift ``lift`` m; return width and object z before/after."""
    move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
    move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
    before = robot.object_poses()["o0"].translation
    width = robot.set_gripper(0.0)
    move_tool(robot, [0.5, 0.0, GRASP_Z + lift], 1.5)
    robot.step(0.5)  # hold it up for a while: it must not slip out
    return width, before, robot.object_poses()["o0"].translation


def test_friction_grasp_lifts_box(robot) -> None:
    robot.load_scene(one_box_scene(BOX))
    assert robot.cfg.grasp_mode == "friction"
    width, before, after = _grasp_and_lift(robot)
    # The fingers stopped on the box (a closing command ends wider than asked).
    assert width == pytest.approx(BOX, abs=0.002)
    assert after[2] - before[2] == pytest.approx(0.20, abs=0.005), f"box z {before[2]:.3f} -> {after[2]:.3f}"
    # It is still between the fingers, at the closing point.
    tool = robot.tool_pose()
    assert np.linalg.norm(tool.inverse().apply(after)[:2]) < 0.005
    assert robot.gripper_width() == pytest.approx(BOX, abs=0.002)


def test_friction_grasp_slips_with_weak_fingers() -> None:
    """Friction, not glue: 2 * mu * F below the weight (2 * 0.8 * 3 N < 9.8 N) drops a 1 kg box."""
    robot = create(PybulletConfig(gripper_force=3.0))
    try:
        robot.load_scene(one_box_scene(BOX, mass=1.0))
        move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
        move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
        robot.set_gripper(0.0)
        move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 1.0)
        assert robot.object_poses()["o0"].translation[2] < BOX, "the box came up although friction cannot hold it"
    finally:
        robot.close()


def test_constraint_grasp_lifts_box_and_releases() -> None:
    robot = create(PybulletConfig(grasp_mode="constraint"))
    try:
        robot.load_scene(one_box_scene(BOX))
        _, before, after = _grasp_and_lift(robot)
        assert after[2] - before[2] == pytest.approx(0.20, abs=0.005)
        robot.set_gripper(robot.arm.gripper.opening_width)
        robot.step(1.0)
        assert robot.object_poses()["o0"].translation[2] == pytest.approx(BOX / 2, abs=0.01), "not released"
    finally:
        robot.close()


def test_tool_frame_is_between_the_pads(robot) -> None:
    """The contacts of a centred grasp lie at the tool origin's height, +-width/2 along tool y."""
    import pybullet as p

    robot.load_scene(one_box_scene(BOX))
    move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
    move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
    robot.set_gripper(0.0)
    contacts = p.getContactPoints(robot.robot_body, robot.object_body("o0"), physicsClientId=robot.client_id)
    fingers = {c[3] for c in contacts}
    assert fingers == {robot.link_index("panda_leftfinger"), robot.link_index("panda_rightfinger")}
    local = robot.tool_pose().inverse().apply(np.array([c[5] for c in contacts]))  # points on the robot
    assert local[:, 1].min() < 0 < local[:, 1].max()  # one pad on each side along tool y
    assert np.abs(local[:, 1]) == pytest.approx(BOX / 2, abs=0.002)  # on the box's faces
    lo, hi = robot._pad_span
    assert np.all(np.abs(local[:, 2]) <= (hi - lo) / 2 + 1e-3), "contacts outside the pads' height"
    assert np.abs(local[:, 0]).max() < 0.011  # within the finger width across the closing direction
    # The measured offset agrees with the URDF: pads at the finger tips, 58.4 mm + 36..54 mm.
    assert robot.arm.tool_offset.translation == pytest.approx([0.0, 0.0, 0.1034], abs=5e-4)
    assert np.allclose(robot.arm.tool_offset.rotation, np.eye(3))


def test_push_moves_the_box(robot) -> None:
    """The closed gripper sweeping along +x pushes the box physically (no teleport)."""
    robot.load_scene(one_box_scene(BOX, xy=(0.5, 0.0)))
    robot.set_gripper(0.0)
    z = 0.02  # tool origin 2 cm above the table: fingertips 1.1 cm above it
    move_tool(robot, [0.43, 0.0, z + 0.10], 2.0)
    move_tool(robot, [0.43, 0.0, z], 1.0)
    start = robot.object_poses()["o0"].translation
    x_end = 0.53
    for x in np.linspace(0.45, x_end, 5):
        move_tool(robot, [x, 0.0, z], 0.4)
    end = robot.object_poses()["o0"].translation
    # The box's back face ends at the fingers' front face (half a finger width ahead of the tool).
    expected = x_end + robot.arm.gripper.finger_width / 2 + BOX / 2
    assert end[0] - start[0] > 0.05
    assert end[0] == pytest.approx(expected, abs=0.005)
    assert abs(end[1] - start[1]) < 0.01 and end[2] == pytest.approx(BOX / 2, abs=0.002)


def test_two_instances_are_independent() -> None:
    a, b = create(PybulletConfig()), create(PybulletConfig())
    try:
        a.load_scene(one_box_scene(BOX, xy=(0.5, 0.0)))
        b.load_scene(one_box_scene(BOX, xy=(0.6, 0.1)))
        a.execute_trajectory((a.arm.home + 0.1)[None, :], 0.5)
        assert np.abs(b.joint_positions() - b.arm.home).max() < 1e-3
        assert b.object_poses()["o0"].translation[:2] == pytest.approx([0.6, 0.1], abs=1e-3)
        assert a.client_id != b.client_id
    finally:
        a.close()
        b.close()
