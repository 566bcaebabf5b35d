"""The contract every depth sensor backend must pass (backend-agnostic: Kinect, stereo, ...).

Use it by subclassing in the backend's test module and providing the fixtures::

    from tcf.testing.sensor_contract import SensorContract

    class TestMySensorContract(SensorContract):
        @pytest.fixture
        def robot(self):              # a RobotBackend that can load_scene() and render()
            ...
        @pytest.fixture
        def sensor_factory(self):     # seed -> a fresh DepthSensor built with that seed
            return lambda seed: registry.create("sensor", MyConfig(), BuildContext(seed=seed))

Optional overrides: ``sensor`` (default ``sensor_factory(0)``), ``contract_scene`` (default: a
table with two boxes in the thesis's clutter region), ``depth_range`` (default the sensor's
``depth_range`` attribute: the (min, max) z-depth in metres it measures), and the class
attributes below. Every test loads ``contract_scene`` into ``robot`` itself.

The sensor must be a simulated one: its captures carry the renderer's frame as ``truth``
(the table test selects points by the true segmentation).

What it checks, in ``world`` (robot base frame, z up, metres):
- the sensor satisfies :class:`tcf.interfaces.sensor.DepthSensor`;
- a capture is an organized cloud in ``world`` with the image's shape, colours from the RGB
  image, NaN exactly where the depth image is NaN, the depth image being the camera-frame z
  of the cloud, every finite point within the sensor's range;
- the table plane is recovered from the points the renderer's segmentation labels ``table``:
  normal within ``table_normal_tol_deg`` of +z, height within ``table_height_tol`` of the
  scene's table height;
- determinism: two sensors built with the same seed give identical clouds, capture after
  capture; a noisy sensor gives different clouds for different seeds.
"""

from __future__ import annotations

from typing import Callable, Iterator

import numpy as np
import pytest

from tcf.interfaces.robot import RobotBackend
from tcf.interfaces.sensor import Capture, DepthSensor
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec


def default_contract_scene() -> SceneSpec:
    """A table (top at z = 0) with two boxes in the clutter region x 0.38..0.66, y -0.22..0.22."""
    return SceneSpec(
        name="sensor-contract",
        table=TableSpec(),
        bin=BinSpec(),
        objects=[
            ObjectSpec(name="o0", shape="box", size=[0.06, 0.04, 0.08], position=[0.50, -0.08, 0.04]),
            ObjectSpec(
                name="o1",
                shape="box",
                size=[0.10, 0.05, 0.04],
                position=[0.58, 0.10, 0.02],
                rpy=[0.0, 0.0, 0.5],
                color=[0.2, 0.6, 0.2, 1.0],
            ),
        ],
    )


def fit_plane(points: np.ndarray, inlier_tol: float = 0.01, iterations: int = 3) -> tuple[np.ndarray, float]:
    """Least-squares plane ``n . p = h`` through (N, 3) points (m), trimmed of points farther than
    ``inlier_tol`` (m) from the previous fit; ``n`` is the unit normal with n_z >= 0.

    The trimming keeps the fit robust to the few pixels edge noise moves across an object's edge.
    """
    pts = np.asarray(points, dtype=np.float64)
    # Start from a horizontal plane at the median height: the table dominates its own pixels.
    normal, height = np.array([0.0, 0.0, 1.0]), float(np.median(pts[:, 2]))
    keep = np.abs(pts @ normal - height) < inlier_tol
    for _ in range(iterations):
        sel = pts[keep]
        centroid = sel.mean(axis=0)
        _, _, vt = np.linalg.svd(sel - centroid, full_matrices=False)
        normal = vt[2] if vt[2, 2] >= 0 else -vt[2]
        height = float(normal @ centroid)
        keep = np.abs(pts @ normal - height) < inlier_tol
    return normal, height


def _body_id(capture: Capture, name: str) -> int:
    assert capture.truth is not None, "the capture must carry the rendered frame as truth"
    ids = [i for i, n in capture.truth.body_names.items() if n == name]
    assert ids, f"the renderer's segmentation has no body named {name!r}: {capture.truth.body_names}"
    return ids[0]


class SensorContract:
    """Subclass with fixtures ``robot`` and ``sensor_factory`` (see the module docstring)."""

    #: Whether different seeds must give different clouds (False for a noise-free sensor).
    sensor_is_noisy: bool = True
    #: Allowed deviation of the recovered table normal from +z (degrees) and height (m).
    table_normal_tol_deg: float = 1.0
    table_height_tol: float = 0.003
    #: The fewest table points a capture of the contract scene must hold.
    min_table_points: int = 1000

    #: The registered sensor to test (``backend = "NAME"``; :mod:`tcf.testing`) instead of a
    #: ``sensor_factory`` fixture, its config keys overridden by ``backend_config``, rendered
    #: through the registered robot ``robot_backend`` (instead of a ``robot`` fixture).
    backend: str | None = None
    backend_config: dict = {}
    robot_backend: str = "pybullet"

    # fixtures ---------------------------------------------------------------------------
    @pytest.fixture
    def robot(self) -> Iterator[RobotBackend]:
        """The registered robot ``robot_backend``, closed after the test (skipped when not installed)."""
        from tcf.registry import get_registry
        from tcf.testing import build_backend

        if self.robot_backend not in get_registry().names("robot"):
            pytest.skip(f"the sensor contract renders through robot/{self.robot_backend}, which is not installed")
        robot = build_backend("robot", self.robot_backend)
        yield robot
        robot.close()

    @pytest.fixture
    def sensor_factory(self) -> Callable[[int], DepthSensor]:
        """``seed -> sensor``: the sensor named by ``backend``, built through the registry."""
        from tcf.testing import contract_backend

        return lambda seed: contract_backend(self, "sensor", seed)

    @pytest.fixture
    def sensor(self, sensor_factory: Callable[[int], DepthSensor]) -> DepthSensor:
        return sensor_factory(0)

    @pytest.fixture
    def contract_scene(self) -> SceneSpec:
        return default_contract_scene()

    @pytest.fixture
    def depth_range(self, sensor: DepthSensor) -> tuple[float, float]:
        if not hasattr(sensor, "depth_range"):
            raise NotImplementedError(
                "the sensor has no `depth_range` attribute: override the `depth_range` fixture"
            )
        lo, hi = sensor.depth_range  # type: ignore[attr-defined]
        return float(lo), float(hi)

    @pytest.fixture
    def capture(self, sensor: DepthSensor, robot: RobotBackend, contract_scene: SceneSpec) -> Capture:
        robot.load_scene(contract_scene)
        return sensor.capture(robot)

    # tests ------------------------------------------------------------------------------
    def test_implements_depth_sensor(self, sensor: DepthSensor) -> None:
        assert isinstance(sensor, DepthSensor)

    def test_capture_is_organized_world_cloud(self, capture: Capture) -> None:
        assert isinstance(capture, Capture)
        h, w = capture.rgb.shape[:2]
        assert capture.rgb.shape == (h, w, 3) and capture.rgb.dtype == np.uint8
        assert (capture.intrinsics.height, capture.intrinsics.width) == (h, w)
        assert capture.depth.shape == (h, w)
        assert np.issubdtype(capture.depth.dtype, np.floating)
        cloud = capture.cloud
        assert cloud.frame == "world"
        assert cloud.shape == (h, w)
        assert len(cloud) == h * w
        assert capture.pose.frame == "world"
        assert cloud.rgb is not None
        np.testing.assert_array_equal(cloud.rgb, capture.rgb.reshape(-1, 3))

    def test_nan_where_depth_is_nan(self, capture: Capture) -> None:
        xyz = capture.cloud.xyz
        nan_any = np.isnan(xyz).any(axis=1)
        # A point is valid or invalid as a whole.
        np.testing.assert_array_equal(nan_any, np.isnan(xyz).all(axis=1))
        np.testing.assert_array_equal(nan_any, np.isnan(capture.depth).reshape(-1))
        assert np.isfinite(xyz[~nan_any]).all()
        assert capture.cloud.num_valid > 0, "the capture of the contract scene has no valid point"

    def test_depth_is_camera_z_of_the_cloud(self, capture: Capture) -> None:
        valid = capture.cloud.finite_mask()
        cam = capture.pose.inverse().apply(capture.cloud.xyz[valid])
        np.testing.assert_allclose(cam[:, 2], capture.depth.reshape(-1)[valid], atol=1e-5)
        # And each point lies on its own pixel's ray.
        k = capture.intrinsics
        h, w = capture.depth.shape
        v, u = np.divmod(np.nonzero(valid)[0], w)
        np.testing.assert_allclose(k.fx * cam[:, 0] / cam[:, 2] + k.cx, u, atol=1e-3)
        np.testing.assert_allclose(k.fy * cam[:, 1] / cam[:, 2] + k.cy, v, atol=1e-3)

    def test_points_within_range(self, capture: Capture, depth_range: tuple[float, float]) -> None:
        lo, hi = depth_range
        valid = capture.cloud.finite_mask()
        z_cam = capture.pose.inverse().apply(capture.cloud.xyz[valid])[:, 2]
        assert z_cam.min() >= lo - 1e-6, f"a point at z-depth {z_cam.min():.4f} m is nearer than {lo} m"
        assert z_cam.max() <= hi + 1e-6, f"a point at z-depth {z_cam.max():.4f} m is farther than {hi} m"

    def test_timings_and_truth(self, capture: Capture) -> None:
        assert all(isinstance(v, float) and v >= 0.0 for v in capture.timings.values())
        assert capture.truth is not None
        assert capture.truth.depth.shape == capture.depth.shape
        np.testing.assert_allclose(capture.truth.camera.pose.matrix, capture.pose.matrix, atol=1e-9)

    def test_table_plane_recovered(self, capture: Capture, contract_scene: SceneSpec) -> None:
        table = _body_id(capture, "table")
        seg = capture.truth.segmentation.reshape(-1)  # type: ignore[union-attr]
        pts = capture.cloud.xyz[(seg == table) & capture.cloud.finite_mask()]
        assert len(pts) >= self.min_table_points, f"only {len(pts)} table points measured"
        normal, height = fit_plane(pts)
        tilt = np.degrees(np.arccos(np.clip(normal[2], -1.0, 1.0)))
        assert tilt <= self.table_normal_tol_deg, f"table normal {normal} is {tilt:.2f} deg off +z"
        expected = contract_scene.table.height
        assert abs(height - expected) <= self.table_height_tol, (
            f"table top measured at z = {height:.4f} m, the scene has {expected:.4f} m"
        )

    def test_objects_are_seen(self, capture: Capture, contract_scene: SceneSpec) -> None:
        seg = capture.truth.segmentation.reshape(-1)  # type: ignore[union-attr]
        valid = capture.cloud.finite_mask()
        for obj in contract_scene.objects:
            n = int(((seg == _body_id(capture, obj.name)) & valid).sum())
            assert n >= 50, f"object {obj.name} has only {n} valid points"

    def test_same_seed_same_clouds(
        self, sensor_factory: Callable[[int], DepthSensor], robot: RobotBackend, contract_scene: SceneSpec
    ) -> None:
        robot.load_scene(contract_scene)
        a, b = sensor_factory(7), sensor_factory(7)
        a1, a2 = a.capture(robot), a.capture(robot)
        b1, b2 = b.capture(robot), b.capture(robot)
        np.testing.assert_array_equal(a1.cloud.xyz, b1.cloud.xyz)
        np.testing.assert_array_equal(a2.cloud.xyz, b2.cloud.xyz)
        np.testing.assert_array_equal(a1.depth, b1.depth)
        if self.sensor_is_noisy:
            # The noise stream advances: the second capture is a new measurement.
            assert not np.array_equal(a1.depth, a2.depth, equal_nan=True)

    def test_seed_changes_only_the_noise(
        self, sensor_factory: Callable[[int], DepthSensor], robot: RobotBackend, contract_scene: SceneSpec
    ) -> None:
        """Different seeds give different measurements, unless the sensor is noise-free."""
        robot.load_scene(contract_scene)
        c1 = sensor_factory(1).capture(robot)
        c2 = sensor_factory(2).capture(robot)
        same = np.array_equal(c1.depth, c2.depth, equal_nan=True)
        assert same != self.sensor_is_noisy
