"""Pictures against geometry: the contract of a robot backend's camera (``RobotBackend.render``).

Depth against ray casting on a tilted, rolled camera with fx != fy and an off-centre
principal point (a half-pixel convention error fails it), back-projection of a known pixel,
silhouettes of a box, segmentation names, and the arm's home pose leaving the table in view.
Use it from a backend's tests by subclassing and providing a fresh, rendering backend as the
fixture ``robot`` (closed by the fixture)::

    import pytest
    from tcf.testing.render_contract import RenderContract

    class TestMyRobotRender(RenderContract):
        @pytest.fixture
        def robot(self):
            backend = make_my_backend()
            yield backend
            backend.close()

The tests use only the Protocol's methods (``load_scene``, ``object_poses``, ``render``).
Frames: ``world`` is the robot base frame, z up; cameras are OpenCV pinholes posed in world;
depth is the z coordinate in the camera frame (m).
"""

from __future__ import annotations


import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tcf.camera import CameraSpec, Intrinsics, depth_to_points
from tcf.interfaces.robot import RobotBackend
from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.testing.robot_contract import RegisteredRobot

BOX_SIZE = np.array([0.10, 0.06, 0.05])  # the test box's edges (m)


def box_scene() -> SceneSpec:
    """One box turned 0.3 rad about z, resting on the default table at (0.55, 0.05) (m, world)."""
    box = ObjectSpec("o0", "box", list(BOX_SIZE), [0.55, 0.05, BOX_SIZE[2] / 2], [0.0, 0.0, 0.3])
    return SceneSpec("render", TableSpec(), BinSpec(), [box])


def tilted_camera() -> CameraSpec:
    """A general camera: oblique, rolled about its axis, fx != fy, principal point off centre."""
    look = Pose.look_at([0.95, -0.25, 0.70], [0.55, 0.05, 0.0])
    roll = Rotation.from_euler("z", 25.0, degrees=True).as_matrix()
    pose = Pose(look.rotation @ roll, look.translation, "world", "camera")
    return CameraSpec(Intrinsics(200, 150, 185.0, 160.0, 93.7, 81.2), pose, near=0.05, far=5.0)


def rays_world(cam: CameraSpec) -> np.ndarray:
    """(H, W, 3) world directions of the pixel-centre rays, scaled to unit z in the camera frame."""
    k = cam.intrinsics
    u, v = np.meshgrid(np.arange(k.width, dtype=float), np.arange(k.height, dtype=float))
    d = np.stack([(u - k.cx) / k.fx, (v - k.cy) / k.fy, np.ones_like(u)], axis=-1)
    return d @ cam.pose.rotation.T


class RenderContract(RegisteredRobot):
    """Backend-agnostic tests of ``render`` against geometry; needs a fixture ``robot`` that renders (or ``backend``)."""

    @pytest.mark.render
    def test_table_plane_depth_matches_ray_casting(self, robot: RobotBackend) -> None:
        robot.load_scene(box_scene())
        cam = tilted_camera()
        frame = robot.render(cam)
        table_id = next(i for i, n in frame.body_names.items() if n == "table")
        mask = frame.segmentation == table_id
        assert mask.sum() > 5000
        rays = rays_world(cam)
        # z-depth of the ray-plane intersection with the table top (rays have unit camera z).
        expected = (TableSpec().height - cam.pose.translation[2]) / rays[..., 2]
        err = np.abs(frame.depth[mask] - expected[mask])
        assert err.max() < 1e-3, f"table depth off by up to {err.max() * 1000:.2f} mm"

    @pytest.mark.render
    def test_pixel_back_projects_to_known_point(self, robot: RobotBackend) -> None:
        robot.load_scene(box_scene())
        cam = tilted_camera()
        k = cam.intrinsics
        box = robot.object_poses()["o0"]
        top_centre = box.apply([0.0, 0.0, BOX_SIZE[2] / 2])
        # The pixel nearest to the top face's centre, and the exact 3D point its centre ray hits.
        c = cam.pose.inverse().apply(top_centre)
        u, v = int(round(k.fx * c[0] / c[2] + k.cx)), int(round(k.fy * c[1] / c[2] + k.cy))
        ray = rays_world(cam)[v, u]
        normal = box.rotation[:, 2]
        s = normal @ (top_centre - cam.pose.translation) / (normal @ ray)
        known = cam.pose.translation + s * ray

        frame = robot.render(cam)
        assert frame.body_names[int(frame.segmentation[v, u])] == "o0"
        points = cam.pose.apply(depth_to_points(frame.depth, k)).reshape(k.height, k.width, 3)
        assert np.linalg.norm(points[v, u] - known) < 0.002

    @pytest.mark.render
    def test_box_pixels_back_project_onto_the_box(self, robot: RobotBackend) -> None:
        """Silhouette alignment: every box pixel's point lies on the box (a half-pixel shift fails)."""
        robot.load_scene(box_scene())
        cam = tilted_camera()
        frame = robot.render(cam)
        box_id = next(i for i, n in frame.body_names.items() if n == "o0")
        pts = cam.pose.apply(depth_to_points(frame.depth, cam.intrinsics))[frame.segmentation.reshape(-1) == box_id]
        assert len(pts) > 200
        local = np.abs(robot.object_poses()["o0"].inverse().apply(pts))
        half = BOX_SIZE / 2
        assert np.all(local <= half + 1e-3), f"box points up to {(local - half).max() * 1000:.2f} mm outside the box"
        on_surface = np.min(half - local, axis=1)
        assert on_surface.max() < 1e-3, "box points inside the box, not on its faces"

    @pytest.mark.render
    def test_segmentation_names_every_body(self, robot: RobotBackend) -> None:
        robot.load_scene(box_scene())
        cam = CameraSpec(Intrinsics.from_fov(160, 120, 80.0, 65.0), Pose.look_at([0.55, -0.1, 1.4], [0.4, -0.2, 0.0]))
        frame = robot.render(cam)
        assert set(frame.body_names.values()) == {"table", "bin", "o0", "robot"}
        for body, name in frame.body_names.items():
            assert (frame.segmentation == body).any(), f"{name} is named but not in the picture"

    @pytest.mark.render
    @pytest.mark.parametrize(
        "eye",
        [[0.55, 0.0, 1.0], [0.55, 0.0, 1.3], [0.90, -0.06, 0.725]],  # above the table; the thesis Kinect
        ids=["above-1.0m", "above-1.3m", "thesis-kinect"],
    )
    def test_home_pose_leaves_the_table_visible(self, robot: RobotBackend, eye: list[float]) -> None:
        """At home no robot pixel covers the table top, for cameras looking at (0.55, 0, 0)."""
        table = TableSpec()
        robot.load_scene(SceneSpec("empty", table, BinSpec(), []))
        cam = CameraSpec(Intrinsics.from_fov(160, 120, 57.0, 43.0), Pose.look_at(eye, [0.55, 0.0, 0.0]))  # Kinect FOV
        frame = robot.render(cam)
        robot_id = next(i for i, n in frame.body_names.items() if n == "robot") if "robot" in frame.body_names.values() else None
        if robot_id is None:
            return
        rays = rays_world(cam)
        s = (table.height - cam.pose.translation[2]) / rays[..., 2]
        hit = cam.pose.translation + s[..., None] * rays
        on_table = (
            (s > 0)
            & (np.abs(hit[..., 0] - table.center[0]) <= table.size[0] / 2)
            & (np.abs(hit[..., 1] - table.center[1]) <= table.size[1] / 2)
        )
        covered = int((on_table & (frame.segmentation == robot_id)).sum())
        assert covered == 0, f"the arm at home hides {covered} table pixels"
