"""Physical interaction in SAPIEN: friction grasps, slipping, pushing, the tool frame, fallen objects."""

from __future__ import annotations

import numpy as np
import pytest
import sapien
from sapien_helpers import move_tool, one_box_scene

from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_sapien.backend import create
from tcf_sapien.config import SapienConfig

pytestmark = pytest.mark.sapien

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


@pytest.fixture
def robot():
    """Physics only (no renderer needed for these tests)."""
    backend = create(SapienConfig(render=False))
    yield backend
    backend.close()


def test_friction_grasp_lifts_box(robot) -> None:
    robot.load_scene(one_box_scene(BOX))
    width, before, after = _grasp_and_lift(robot)
    # The fingers stopped on the box (a closing command ends wider than asked).
    assert width == pytest.approx(BOX, abs=0.002)
    assert after[2] - before[2] == pytest.approx(0.20, abs=0.005), f"box z {before[2]:.3f} -> {after[2]:.3f}"
    # It is still between the fingers, at the closing point.
    tool = robot.tool_pose()
    assert np.linalg.norm(tool.inverse().apply(after)[:2]) < 0.005
    assert robot.gripper_width() == pytest.approx(BOX, abs=0.002)
    # Opening drops it back onto the table.
    robot.set_gripper(robot.arm.gripper.opening_width)
    robot.step(1.0)
    assert robot.object_poses()["o0"].translation[2] < BOX, "the box stuck to the open fingers"


def test_friction_grasp_slips_with_weak_fingers() -> None:
    """Friction, not glue: 2 * mu * F below the weight (2 * 0.9 * 3 N < 9.8 N) drops a 1 kg box."""
    robot = create(SapienConfig(render=False, gripper_force=3.0))
    try:
        robot.load_scene(one_box_scene(BOX, mass=1.0))
        move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
        move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
        robot.set_gripper(0.0)
        move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 1.0)
        assert robot.object_poses()["o0"].translation[2] < BOX, "the box came up although friction cannot hold it"
    finally:
        robot.close()


def test_fingers_are_coupled_and_limited_to_the_opening(robot) -> None:
    """The fingers move together (the URDF's mimic joint) and open to opening_width at most."""
    robot.load_scene(one_box_scene(BOX, xy=(0.6, 0.2)))
    assert robot.set_gripper(1.0) == pytest.approx(robot.arm.gripper.opening_width, abs=0.001)
    robot.set_gripper(0.03)
    q = robot.articulation.get_qpos()[-2:]
    assert q[0] == pytest.approx(q[1], abs=2e-4)
    assert robot.gripper_width() == pytest.approx(0.03, abs=0.001)


def test_tool_frame_is_between_the_pads(robot) -> None:
    """A centred grasp touches the box with both fingers, +-width/2 along tool y, at the tool height."""
    robot.load_scene(one_box_scene(BOX))
    move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
    move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
    robot.set_gripper(0.0)
    box = robot.object_entity("o0")
    points, links = [], set()
    for contact in robot.sapien_scene.physx_system.get_contacts():
        names = {b.entity.name for b in contact.bodies}
        if box.name in names and names & {"panda_leftfinger", "panda_rightfinger"}:
            links |= names - {box.name}
            points += [np.asarray(p.position, float) for p in contact.points]
    assert links == {"panda_leftfinger", "panda_rightfinger"}
    local = robot.tool_pose().inverse().apply(np.array(points))
    assert local[:, 1].min() < 0 < local[:, 1].max()  # one pad on each side along tool y
    assert np.abs(local[:, 1]) == pytest.approx(BOX / 2, abs=0.002)  # on the box's faces
    lo, hi = robot._pad_span
    assert np.all(np.abs(local[:, 2]) <= (hi - lo) / 2 + 1e-3), "contacts outside the pads' height"
    assert robot.arm.tool_offset.translation == pytest.approx([0.0, 0.0, 0.1034], abs=5e-4)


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
    expected = x_end + robot.arm.gripper.finger_width / 2 + BOX / 2
    assert end[0] - start[0] > 0.05
    assert end[0] == pytest.approx(expected, abs=0.006)
    assert abs(end[1] - start[1]) < 0.01 and end[2] == pytest.approx(BOX / 2, abs=0.002)


def test_objects_below_the_table_leave_the_scene(robot) -> None:
    """An object off the table's edge falls and is removed once 0.5 m below the top."""
    off = ObjectSpec("o9", "box", [0.04, 0.04, 0.04], [1.2, 0.0, 0.02])  # beyond the far edge (x = 1.05)
    robot.load_scene(SceneSpec("fall", TableSpec(), BinSpec(), [ObjectSpec("o0"), off]))
    robot.step(0.5)
    assert set(robot.object_poses()) == {"o0"}


def test_mesh_object_is_centred_on_its_bounding_box(robot, tmp_path) -> None:
    """A unit cube mesh with its origin at a corner, scaled by size, rests where its spec says."""
    corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    obj = tmp_path / "cube.obj"
    obj.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners)
                   + "".join(f"f {a} {b} {c} {d}\n" for a, b, c, d in faces))
    spec = ObjectSpec("m0", "mesh", [0.04, 0.06, 0.03], [0.5, 0.1, 0.015], mesh=str(obj), mass=0.2)
    robot.load_scene(SceneSpec("mesh", TableSpec(), BinSpec(), [spec]))
    assert robot.object_poses()["m0"].translation == pytest.approx(spec.position, abs=0.003)
    body = robot.object_entity("m0").find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
    assert body.mass == pytest.approx(0.2)
