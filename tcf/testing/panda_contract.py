"""The contract of a simulated Panda backend (:class:`tcf.sim.base.SimulatedRobot`): physical
grasps and pushes, the measured tool frame, scene and command errors people can act on.

Every engine that simulates the Panda (PyBullet, SAPIEN, ...) must grasp by friction, push
physically and place its tool frame between the pads the same way, since the planner's
gripper and push models were tuned on them. Use it from a backend's tests by subclassing and
writing the engine's three hooks::

    from tcf.testing.panda_contract import PandaErrorContract, PandaGraspContract

    class TestMyEngineGrasp(PandaGraspContract):
        def make_robot(self, **overrides):        # a fresh backend of the default config + overrides
            return create(MyConfig(**overrides))
        def ik_for_tool(self, robot, tool):       # arm joints (rad) that put the tool at `tool`
            ...                                   # (the engine's own IK, seeded with the current state)
        def finger_contacts(self, robot, name):   # URDF link names of the arm touching object `name`,
            ...                                   # and the (N, 3) contact points (m, world)

The suites make their ``robot`` fixture with ``make_robot()`` and close it. Frames: ``world``
is the robot base frame, z up, the table top at z = 0; the tool frame is ``panda_hand``'s
orientation at the closing point (:mod:`tcf.sim.panda`).
"""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np
import pytest

from tcf.errors import RobotError
from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

# Tool frame pointing down (approach = -z world), closing direction along world y.
TOOL_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
BOX = 0.05  # edge of the test cube (m)
# Thesis grasp pose: the closing point half a finger height (2.25 cm) below the top face.
GRASP_Z = BOX - 0.0225
FINGER_LINKS = {"panda_leftfinger", "panda_rightfinger"}


def one_box_scene(size: float = 0.05, xy: tuple[float, float] = (0.5, 0.0), mass: float = 0.1) -> SceneSpec:
    """A single cube of edge ``size`` (m) resting on the default table at ``xy`` (world)."""
    return SceneSpec(
        "one_box", TableSpec(), BinSpec(), [ObjectSpec("o0", "box", [size] * 3, [xy[0], xy[1], size / 2], mass=mass)]
    )


def _scene(*objects: ObjectSpec) -> SceneSpec:
    return SceneSpec("errors", TableSpec(), BinSpec(), list(objects))


def _cube_obj(path: Any) -> None:
    """Write a unit cube mesh with its origin at a corner (an .obj file) to ``path``."""
    corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    path.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners)
                    + "".join(f"f {a} {b} {c} {d}\n" for a, b, c, d in faces))


class _SimulatedPanda:
    """The hooks and fixture the suites share."""

    def make_robot(self, **overrides: Any) -> Any:
        """A fresh backend of the default config with ``overrides`` (config keys), the Panda at home."""
        raise NotImplementedError

    @pytest.fixture
    def robot(self) -> Iterator[Any]:
        backend = self.make_robot()
        yield backend
        backend.close()


class PandaErrorContract(_SimulatedPanda):
    """Errors people can act on: missing files, bad shapes, bad commands, bad config, a closed backend;
    and scene objects built as their specs say. Needs ``make_robot`` and ``object_mass``."""

    def object_mass(self, robot: Any, name: str) -> float:
        """The engine's mass (kg) of the scene object ``name``."""
        raise NotImplementedError

    def test_missing_mesh_names_object_and_path(self, robot: Any, tmp_path: Any) -> None:
        path = tmp_path / "no_such_mug.obj"
        mug = ObjectSpec("mug", "mesh", [1.0, 1.0, 1.0], [0.5, 0.0, 0.05], mesh=str(path))
        with pytest.raises(RobotError) as info:
            robot.load_scene(_scene(mug))
        assert "mug" in str(info.value) and str(path) in str(info.value)
        # The failed load left an empty world, not half a scene, and the backend still works.
        assert robot.object_poses() == {}
        robot.load_scene(_scene(ObjectSpec("o0")))
        assert set(robot.object_poses()) == {"o0"}

    def test_mesh_object_is_centred_on_its_bounding_box(self, robot: Any, tmp_path: Any) -> None:
        """A unit cube mesh with its origin at a corner, scaled by size, rests where its spec says, with its mass."""
        obj = tmp_path / "cube.obj"
        _cube_obj(obj)
        spec = ObjectSpec("m0", "mesh", [0.04, 0.06, 0.03], [0.5, 0.1, 0.015], mesh=str(obj), mass=0.2)
        robot.load_scene(_scene(spec))
        assert robot.object_poses()["m0"].translation == pytest.approx(spec.position, abs=0.003)
        assert self.object_mass(robot, "m0") == pytest.approx(0.2)

    def test_cylinder_stands_upright(self, robot: Any) -> None:
        """A cylinder stands on its axis (z), as the spec says (SAPIEN's, say, lie along x)."""
        spec = ObjectSpec("c0", "cylinder", [0.06, 0.06, 0.12], [0.5, 0.0, 0.06])
        robot.load_scene(_scene(spec))
        pose = robot.object_poses()["c0"]
        assert pose.translation == pytest.approx(spec.position, abs=0.002)  # 6 cm up: standing, not lying

    def test_bad_cylinder_and_shape(self, robot: Any) -> None:
        with pytest.raises(RobotError, match="diameter"):
            robot.load_scene(_scene(ObjectSpec("c0", "cylinder", [0.05, 0.04, 0.1], [0.5, 0.0, 0.05])))
        with pytest.raises(RobotError, match="unknown shape 'sphere'"):
            robot.load_scene(_scene(ObjectSpec("s0", "sphere", [0.05, 0.05, 0.05], [0.5, 0.0, 0.05])))
        with pytest.raises(RobotError, match="reserved|twice"):
            robot.load_scene(_scene(ObjectSpec("o0"), ObjectSpec("o0", position=[0.6, 0.0, 0.025])))

    def test_bad_waypoints(self, robot: Any) -> None:
        with pytest.raises(RobotError, match=r"\(K, 7\)"):
            robot.execute_trajectory(np.zeros((2, 6)), 1.0)
        outside = robot.arm.home.copy()
        outside[3] = 1.0  # panda_joint4 must be <= 0
        with pytest.raises(RobotError, match="panda_joint4"):
            robot.execute_trajectory(outside[None, :], 1.0)

    def test_closed_backend_raises(self, robot: Any) -> None:
        robot.close()
        with pytest.raises(RobotError, match="closed"):
            robot.joint_positions()

    def test_missing_urdf(self) -> None:
        with pytest.raises(RobotError, match="does not exist"):
            self.make_robot(urdf="/nonexistent/arm.urdf")

    def test_bad_config_values(self) -> None:
        with pytest.raises(ValueError, match="opening_width"):
            self.make_robot(opening_width=0.09)
        with pytest.raises(ValueError, match="time_step"):
            self.make_robot(time_step=0.0)


class PandaGraspContract(_SimulatedPanda):
    """Physical interaction: friction grasps, slipping, pushing, the tool frame, fallen objects,
    independent instances. Needs ``make_robot``, ``ik_for_tool`` and ``finger_contacts``."""

    push_tolerance: float = 0.005  # where a pushed box ends, against the fingers' front face (m)

    def ik_for_tool(self, robot: Any, tool: Pose) -> np.ndarray:
        """Arm joints (rad, ``arm.joint_names`` order) that put the tool frame at ``tool`` (world)."""
        raise NotImplementedError

    def finger_contacts(self, robot: Any, name: str) -> tuple[set[str], np.ndarray]:
        """URDF link names of the arm's links that touch object ``name``, and the (N, 3) contact points (m, world)."""
        raise NotImplementedError

    def move_tool(self, robot: Any, position: Any, duration: float = 1.0) -> None:
        """Move the tool (pointing down) to ``position`` (m, world) and check that the arm got there."""
        target = Pose(TOOL_DOWN, position, "world", "tool")
        result = robot.execute_trajectory(self.ik_for_tool(robot, target)[None, :], duration)
        assert result.reached, result.message
        err = np.linalg.norm(robot.tool_pose().translation - np.asarray(position))
        assert err < 0.003, f"tool {err * 1000:.1f} mm from {position}"

    def grasp_and_lift(self, robot: Any, lift: float = 0.20) -> tuple[float, np.ndarray, np.ndarray]:
        """Approach from 10 cm above, close, lift ``lift`` m; return width and object position before/after."""
        self.move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
        self.move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
        before = robot.object_poses()["o0"].translation
        width = robot.set_gripper(0.0)
        self.move_tool(robot, [0.5, 0.0, GRASP_Z + lift], 1.5)
        robot.step(0.5)  # hold it up for a while: it must not slip out
        return width, before, robot.object_poses()["o0"].translation

    def test_friction_grasp_lifts_box(self, robot: Any) -> None:
        robot.load_scene(one_box_scene(BOX))
        width, before, after = self.grasp_and_lift(robot)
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

    def test_friction_grasp_slips_with_weak_fingers(self) -> None:
        """Friction, not glue: 2 * mu * F below the weight (2 * 0.8..0.9 * 3 N < 9.8 N) drops a 1 kg box."""
        robot = self.make_robot(gripper_force=3.0)
        try:
            robot.load_scene(one_box_scene(BOX, mass=1.0))
            self.move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
            self.move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
            robot.set_gripper(0.0)
            self.move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 1.0)
            assert robot.object_poses()["o0"].translation[2] < BOX, "the box came up although friction cannot hold it"
        finally:
            robot.close()

    def test_tool_frame_is_between_the_pads(self, robot: Any) -> None:
        """A centred grasp touches the box with both fingers, +-width/2 along tool y, at the pads' height."""
        robot.load_scene(one_box_scene(BOX))
        self.move_tool(robot, [0.5, 0.0, GRASP_Z + 0.10], 2.0)
        self.move_tool(robot, [0.5, 0.0, GRASP_Z], 1.0)
        robot.set_gripper(0.0)
        links, points = self.finger_contacts(robot, "o0")
        assert links == FINGER_LINKS
        local = robot.tool_pose().inverse().apply(np.asarray(points, float))
        assert local[:, 1].min() < 0 < local[:, 1].max()  # one pad on each side along tool y
        assert np.abs(local[:, 1]) == pytest.approx(BOX / 2, abs=0.002)  # on the box's faces
        lo, hi = robot.pad_span
        assert np.all(np.abs(local[:, 2]) <= (hi - lo) / 2 + 1e-3), "contacts outside the pads' height"
        assert np.abs(local[:, 0]).max() < 0.011  # within the finger width across the closing direction
        # The measured offset agrees with the URDF: pads at the finger tips, 58.4 mm + 36..54 mm.
        assert robot.arm.tool_offset.translation == pytest.approx([0.0, 0.0, 0.1034], abs=5e-4)
        assert np.allclose(robot.arm.tool_offset.rotation, np.eye(3))

    def test_push_moves_the_box(self, robot: Any) -> None:
        """The closed gripper sweeping along +x pushes the box physically (no teleport)."""
        robot.load_scene(one_box_scene(BOX, xy=(0.5, 0.0)))
        robot.set_gripper(0.0)
        z = 0.02  # tool origin 2 cm above the table: fingertips 1.1 cm above it
        self.move_tool(robot, [0.43, 0.0, z + 0.10], 2.0)
        self.move_tool(robot, [0.43, 0.0, z], 1.0)
        start = robot.object_poses()["o0"].translation
        x_end = 0.53
        for x in np.linspace(0.45, x_end, 5):
            self.move_tool(robot, [x, 0.0, z], 0.4)
        end = robot.object_poses()["o0"].translation
        # The box's back face ends at the fingers' front face (half a finger width ahead of the tool).
        expected = x_end + robot.arm.gripper.finger_width / 2 + BOX / 2
        assert end[0] - start[0] > 0.05
        assert end[0] == pytest.approx(expected, abs=self.push_tolerance)
        assert abs(end[1] - start[1]) < 0.01 and end[2] == pytest.approx(BOX / 2, abs=0.002)

    def test_objects_below_the_table_leave_the_scene(self, robot: Any) -> None:
        """An object off the table's edge falls and is removed once 0.5 m below the top."""
        off = ObjectSpec("o9", "box", [0.04, 0.04, 0.04], [1.2, 0.0, 0.02])  # beyond the far edge (x = 1.05)
        robot.load_scene(SceneSpec("fall", TableSpec(), BinSpec(), [ObjectSpec("o0"), off]))
        robot.step(0.5)
        assert set(robot.object_poses()) == {"o0"}

    def test_two_instances_are_independent(self) -> None:
        a, b = self.make_robot(), self.make_robot()
        try:
            a.load_scene(one_box_scene(BOX, xy=(0.5, 0.0)))
            b.load_scene(one_box_scene(BOX, xy=(0.6, 0.1)))
            a.execute_trajectory((a.arm.home + 0.1)[None, :], 0.5)
            assert np.abs(b.joint_positions() - b.arm.home).max() < 1e-3
            assert b.object_poses()["o0"].translation[:2] == pytest.approx([0.6, 0.1], abs=1e-3)
        finally:
            a.close()
            b.close()
