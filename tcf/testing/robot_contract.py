"""The contract every robot backend passes (:class:`tcf.interfaces.robot.RobotBackend`).

Use it from a backend's tests by subclassing and providing a fresh backend as the fixture
``robot`` (the suite closes nothing itself; the fixture should close the backend)::

    import pytest
    from tcf.testing.robot_contract import RobotContract

    class TestMyRobotContract(RobotContract):
        @pytest.fixture
        def robot(self):
            backend = make_my_backend()
            yield backend
            backend.close()

The tests only use the Protocol's methods, so any engine (PyBullet, SAPIEN, ...) runs the
same suite. A backend that cannot promise bit-identical replays sets
``deterministic = False`` (with ``determinism_reason``), which turns that test into an
``xfail`` as DESIGN.md asks. Frames: ``world`` is the robot base frame, z up; the scenes
below sit on the thesis table in front of the arm (table top at z = 0).
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np
import pytest

from tcf.camera import CameraSpec, Intrinsics, RenderedFrame
from tcf.errors import RobotError
from tcf.interfaces.robot import ArmModel, RobotBackend, TrajectoryResult
from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

RESERVED_NAMES = {"table", "bin", "robot"}


def small_scene() -> SceneSpec:
    """One box, one cylinder and a box stacked on the first box, on the default table (m, world)."""
    return SceneSpec(
        name="contract_small",
        table=TableSpec(),
        bin=BinSpec(),
        objects=[
            ObjectSpec("o0", "box", [0.06, 0.06, 0.04], [0.50, -0.10, 0.02], color=[0.8, 0.2, 0.2, 1.0]),
            ObjectSpec("o1", "cylinder", [0.06, 0.06, 0.10], [0.55, 0.12, 0.05], color=[0.2, 0.7, 0.2, 1.0],
                       material="transparent"),
            ObjectSpec("o2", "box", [0.04, 0.04, 0.03], [0.50, -0.10, 0.055], color=[0.2, 0.3, 0.8, 1.0]),
        ],
    )


def other_scene() -> SceneSpec:
    """A different scene (other names and places) to check that loading replaces the previous one."""
    return SceneSpec(
        name="contract_other",
        table=TableSpec(),
        bin=BinSpec(),
        objects=[ObjectSpec("p0", "box", [0.05, 0.05, 0.05], [0.62, 0.0, 0.025])],
    )


def down_camera(height: float = 1.0, xy: tuple[float, float] = (0.65, 0.0), size: tuple[int, int] = (96, 72)) -> CameraSpec:
    """An OpenCV camera ``height`` m above the table point ``xy``, looking straight down (z = -z_world)."""
    # x_cam = -y_world, y_cam = -x_world, z_cam = -z_world: a proper rotation (det = +1).
    rotation = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    pose = Pose(rotation, [xy[0], xy[1], height], "world", "camera")
    w, h = size
    return CameraSpec(Intrinsics.from_fov(w, h, 70.0, 55.0), pose, near=0.05, far=5.0)


def _assert_pose_near(pose: Pose, spec: ObjectSpec, tol: float) -> None:
    """The object's position is within ``tol`` m of its spec and it stayed upright (z axis)."""
    assert pose.frame == "world", f"{spec.name}: pose frame is {pose.frame!r}, not 'world'"
    assert pose.child == spec.name, f"{spec.name}: pose child is {pose.child!r}"
    err = np.linalg.norm(pose.translation - np.asarray(spec.position))
    assert err < tol, f"{spec.name}: settled {err * 1000:.1f} mm from its spec position"
    spec_z = Pose.from_rpy(np.zeros(3), spec.rpy).rotation[:, 2]
    assert float(pose.rotation[:, 2] @ spec_z) > 0.995, f"{spec.name}: tipped over"


class RegisteredRobot:
    """The ``robot`` fixture of the robot suites: the backend named by ``backend`` (:mod:`tcf.testing`)."""

    #: The registered backend to test (``backend = "NAME"``) instead of a ``robot`` fixture of one's own.
    backend: str | None = None
    backend_config: dict = {}

    @pytest.fixture
    def robot(self) -> Iterator[RobotBackend]:
        """The backend named by ``backend``, built through the registry and closed after the test."""
        from tcf.testing import contract_backend

        robot = contract_backend(self, "robot")
        yield robot
        robot.close()


class RobotContract(RegisteredRobot):
    """Backend-agnostic tests of the RobotBackend contract; needs a fixture ``robot`` (or ``backend = "NAME"``)."""

    deterministic: bool = True
    determinism_reason: str = ""
    pose_tolerance: float = 0.005  # settled objects stay this close to their spec (m)
    joint_tolerance: float = 0.02  # a reached configuration is this close (rad)
    width_tolerance: float = 0.002  # gripper widths (m)

    # --- interface and model ----------------------------------------------------------
    def test_implements_protocol(self, robot: RobotBackend) -> None:
        assert isinstance(robot, RobotBackend)
        assert isinstance(robot.arm, ArmModel)

    def test_arm_model_sanity(self, robot: RobotBackend) -> None:
        arm = robot.arm
        assert Path(arm.urdf_path).is_file(), f"urdf_path {arm.urdf_path!r} does not exist"
        n = len(arm.joint_names)
        assert n >= 6 and len(set(arm.joint_names)) == n
        for name in ("lower", "upper", "home"):
            assert np.asarray(getattr(arm, name)).shape == (n,), f"arm.{name} needs {n} values"
        assert np.all(arm.lower < arm.upper), "joint limits are not ordered"
        assert np.all(arm.home >= arm.lower) and np.all(arm.home <= arm.upper), "home is outside the limits"
        assert arm.ee_link, "ee_link is empty"
        assert arm.tool_offset.frame in ("", arm.ee_link), "tool_offset must be expressed in ee_link"
        assert np.allclose(arm.tool_offset.rotation @ arm.tool_offset.rotation.T, np.eye(3), atol=1e-6)
        g = arm.gripper
        assert 0.0 <= g.closing_width < g.opening_width
        assert robot.joint_positions().shape == (n,)

    def test_close_is_idempotent(self, robot: RobotBackend) -> None:
        robot.close()
        robot.close()

    # --- scenes -----------------------------------------------------------------------
    def test_load_scene_poses_near_spec(self, robot: RobotBackend) -> None:
        scene = small_scene()
        robot.load_scene(scene)
        poses = robot.object_poses()
        assert set(poses) == {o.name for o in scene.objects}
        for spec in scene.objects:
            _assert_pose_near(poses[spec.name], spec, self.pose_tolerance)
        # The stacked box rests on the bottom one.
        assert poses["o2"].translation[2] > poses["o0"].translation[2] + 0.03

    def test_load_scene_puts_arm_home_and_resets_time(self, robot: RobotBackend) -> None:
        robot.load_scene(small_scene())
        assert np.abs(robot.joint_positions() - robot.arm.home).max() < self.joint_tolerance
        assert robot.sim_time == pytest.approx(0.0, abs=1e-9)
        robot.step(0.1)
        assert robot.sim_time == pytest.approx(0.1, abs=0.02)

    def test_reload_replaces_scene(self, robot: RobotBackend) -> None:
        robot.load_scene(small_scene())
        robot.step(0.05)
        other = other_scene()
        robot.load_scene(other)
        poses = robot.object_poses()
        assert set(poses) == {"p0"}, f"objects of the previous scene survived: {sorted(poses)}"
        _assert_pose_near(poses["p0"], other.objects[0], self.pose_tolerance)
        assert robot.sim_time == pytest.approx(0.0, abs=1e-9)

    # --- motion -----------------------------------------------------------------------
    def _nearby(self, robot: RobotBackend, delta: float = 0.15) -> np.ndarray:
        arm = robot.arm
        signs = np.where(np.arange(len(arm.home)) % 2 == 0, 1.0, -1.0)
        return np.clip(arm.home + delta * signs, arm.lower + 0.01, arm.upper - 0.01)

    def test_trajectory_reaches_nearby_configuration(self, robot: RobotBackend) -> None:
        robot.load_scene(small_scene())
        before = robot.object_poses()
        tool_before = robot.tool_pose()
        goal = self._nearby(robot)
        result = robot.execute_trajectory(goal[None, :], 1.0)
        assert isinstance(result, TrajectoryResult)
        assert result.reached, result.message
        assert result.final_error < self.joint_tolerance
        assert result.duration >= 1.0 - 1e-6
        assert np.abs(robot.joint_positions() - goal).max() < self.joint_tolerance
        tool = robot.tool_pose()
        assert tool.frame == "world"
        assert np.linalg.norm(tool.translation - tool_before.translation) > 0.01, "the tool did not move"
        # The arm moved in free space: the objects stayed where they were.
        for name, pose in robot.object_poses().items():
            assert np.linalg.norm(pose.translation - before[name].translation) < 0.002

    def test_trajectory_through_waypoints(self, robot: RobotBackend) -> None:
        robot.load_scene(other_scene())
        home = robot.arm.home
        goal = self._nearby(robot, 0.1)
        waypoints = np.stack([home + (goal - home) * s for s in (0.3, 0.7, 1.0)])
        result = robot.execute_trajectory(waypoints, 1.5)
        assert result.reached, result.message
        assert np.abs(robot.joint_positions() - goal).max() < self.joint_tolerance
        back = robot.execute_trajectory(home[None, :], 1.5)
        assert back.reached, back.message

    def test_gripper_open_close(self, robot: RobotBackend) -> None:
        robot.load_scene(other_scene())
        g = robot.arm.gripper
        opened = robot.set_gripper(g.opening_width)
        assert opened == pytest.approx(g.opening_width, abs=self.width_tolerance)
        assert robot.gripper_width() == pytest.approx(opened, abs=1e-6)
        closed = robot.set_gripper(0.0)
        assert -self.width_tolerance <= closed <= self.width_tolerance
        half = robot.set_gripper(0.5 * (g.closing_width + g.opening_width))
        assert half == pytest.approx(0.5 * (g.closing_width + g.opening_width), abs=self.width_tolerance)
        # Requests outside the range are clipped to it.
        assert robot.set_gripper(1.0) <= g.opening_width + self.width_tolerance
        assert robot.set_gripper(-1.0) >= -self.width_tolerance

    def test_step_advances_time(self, robot: RobotBackend) -> None:
        robot.load_scene(other_scene())
        t0 = robot.sim_time
        robot.step(0.25)
        assert robot.sim_time - t0 == pytest.approx(0.25, abs=0.02)

    def test_set_object_pose_places_the_object_at_rest(self, robot: RobotBackend) -> None:
        robot.load_scene(other_scene())
        name, pose = sorted(robot.object_poses().items())[0]
        yaw = 0.4
        c, s = np.cos(yaw), np.sin(yaw)
        turned = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ pose.rotation
        target = Pose(turned, pose.translation + np.array([0.0, 0.02, 0.0]), "world", name)
        robot.set_object_pose(name, target)
        robot.step(0.3)
        moved = robot.object_poses()[name]
        assert np.linalg.norm(moved.translation - target.translation) < self.pose_tolerance
        assert np.linalg.norm(moved.rotation - target.rotation) < 0.05
        with pytest.raises(RobotError):
            robot.set_object_pose("no_such_object", target)

    def test_determinism(self, robot: RobotBackend) -> None:
        if not self.deterministic:
            pytest.xfail(self.determinism_reason or "backend does not promise deterministic replays")

        def run() -> tuple[dict[str, np.ndarray], np.ndarray, float]:
            robot.load_scene(small_scene())
            robot.execute_trajectory(self._nearby(robot, 0.1)[None, :], 0.5)
            width = robot.set_gripper(0.0)
            robot.set_gripper(robot.arm.gripper.opening_width)
            robot.step(0.2)
            poses = {n: p.matrix for n, p in robot.object_poses().items()}
            return poses, robot.joint_positions(), width

        a, b = run(), run()
        assert set(a[0]) == set(b[0])
        for name in a[0]:
            np.testing.assert_array_equal(a[0][name], b[0][name], err_msg=f"{name} differs between replays")
        np.testing.assert_array_equal(a[1], b[1])
        assert a[2] == b[2]

    # --- rendering ----------------------------------------------------------------------
    @pytest.mark.render
    def test_render_shapes_and_types(self, robot: RobotBackend) -> None:
        scene = small_scene()
        robot.load_scene(scene)
        cam = down_camera()
        frame = robot.render(cam)
        assert isinstance(frame, RenderedFrame)
        h, w = cam.intrinsics.height, cam.intrinsics.width
        assert frame.rgb.shape == (h, w, 3) and frame.rgb.dtype == np.uint8
        assert frame.depth.shape == (h, w) and frame.depth.dtype == np.float32
        assert frame.segmentation.shape == (h, w) and frame.segmentation.dtype == np.int32
        assert frame.camera == cam

        seg, depth = frame.segmentation, frame.depth
        ids = set(np.unique(seg).tolist())
        assert ids <= set(frame.body_names) | {-1}, "segmentation holds ids missing from body_names"
        names = {o.name for o in scene.objects}
        assert set(frame.body_names.values()) <= names | RESERVED_NAMES
        materials = {o.name: o.material for o in scene.objects} | {"table": scene.table.material}
        for body_id, name in frame.body_names.items():
            if name in materials:
                assert frame.body_materials.get(body_id) == materials[name], f"material tag of {name} lost"
        visible = {frame.body_names[i] for i in ids if i != -1}
        assert "table" in visible
        assert {"o1", "o2"} <= visible, f"unoccluded objects missing from the picture: {visible}"
        hit = seg != -1
        assert np.all(np.isfinite(depth[hit])), "depth is NaN on a body"
        assert np.all(np.isnan(depth[~hit])), "depth is not NaN on the background"
        assert np.all((depth[hit] >= cam.near) & (depth[hit] <= cam.far))

    @pytest.mark.render
    def test_render_table_depth(self, robot: RobotBackend) -> None:
        robot.load_scene(other_scene())
        cam = down_camera(height=0.9, xy=(0.80, 0.25))  # an empty part of the table
        frame = robot.render(cam)
        h, w = frame.depth.shape
        centre = (h // 2, w // 2)
        assert frame.body_names[int(frame.segmentation[centre])] == "table"
        table_height = TableSpec().height
        assert float(frame.depth[centre]) == pytest.approx(0.9 - table_height, abs=0.003)
