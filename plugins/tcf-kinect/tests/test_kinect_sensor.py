"""The Kinect sensor without an engine: config, entry point, mount geometry, the sensor
contract and the box-top acceptance on an exact ray-casting renderer (kinect_analytic_world)."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from typing import Callable

import numpy as np
import pytest

from tcf.errors import ConfigError
from tcf.interfaces.sensor import DepthSensor
from tcf.registry import BuildContext, discover
from tcf.testing.sensor_contract import SensorContract, default_contract_scene
from tcf_kinect.config import KinectConfig
from tcf_kinect.sensor import KinectSensor, create

from kinect_analytic_world import AnalyticWorld
from kinect_box_top import measure_box_top, single_box_scene

pytestmark = pytest.mark.kinect


# --- registration -------------------------------------------------------------------------
def test_entry_point_registers_the_kinect() -> None:
    registry = discover()
    assert not [b for b in registry.broken if b.plugin == "kinect"], registry.broken
    spec = registry.get("sensor", "kinect")
    assert spec.factory == "tcf_kinect.sensor:create"
    assert spec.config is KinectConfig
    assert spec.distribution == "tcf-kinect"
    assert registry.missing_imports(spec) == []
    sensor = registry.create("sensor", KinectConfig(), BuildContext(seed=1))
    assert isinstance(sensor, KinectSensor) and isinstance(sensor, DepthSensor)
    # A mapping (as Hydra gives) is validated into the schema.
    quiet = registry.create("sensor", {"name": "kinect", "noise": False}, BuildContext(seed=1))
    assert quiet.config.noise is False
    with pytest.raises(ConfigError):
        registry.create("sensor", {"name": "kinect", "nosie": False}, BuildContext(seed=1))


def test_plugin_module_imports_nothing_heavy() -> None:
    code = (
        "import sys, tcf_kinect.plugin; "
        "bad = [m for m in ('tcf_kinect.sensor', 'tcf_kinect.noise', 'pybullet', 'open3d') if m in sys.modules]; "
        "print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr


def test_config_is_a_structured_config() -> None:
    from omegaconf import OmegaConf

    node = OmegaConf.structured(KinectConfig)
    assert node.name == "kinect" and list(node.position) == [0.9014760, -0.0594, 0.725172]
    assert OmegaConf.to_object(OmegaConf.merge(node, {"max_range": 3.0})).max_range == 3.0


@pytest.mark.parametrize(
    "change",
    [{"min_range": 5.0}, {"look_at": [0.9014760, -0.0594, 0.725172]}, {"edge_dropout_prob": 1.5}, {"position": [0, 0]}],
)
def test_impossible_config_is_a_config_error(change: dict) -> None:
    with pytest.raises(ConfigError):
        create(dataclasses.replace(KinectConfig(), **change), BuildContext())


# --- mount geometry -----------------------------------------------------------------------
def test_mount_pose_intrinsics_and_view_of_the_clutter_region() -> None:
    sensor = create(KinectConfig(), BuildContext())
    cfg, k = sensor.config, sensor.intrinsics
    np.testing.assert_allclose(sensor.pose.translation, cfg.position)
    assert (sensor.pose.frame, sensor.pose.child) == ("world", "kinect")
    np.testing.assert_allclose(k.fov_deg, (58.5, 46.6))
    assert k.fx == pytest.approx(571.4, abs=0.1)
    # OpenCV: the optical axis (z) points at look_at; the image's up (-y) follows cfg.up.
    axis = sensor.pose.rotation[:, 2]
    target = np.asarray(cfg.look_at) - np.asarray(cfg.position)
    np.testing.assert_allclose(axis, target / np.linalg.norm(target), atol=1e-9)
    assert -sensor.pose.rotation[:, 1] @ np.asarray(cfg.up) > 0.8
    assert np.linalg.det(sensor.pose.rotation) == pytest.approx(1.0)
    # The whole clutter region, up to 0.15 m above the table, is in view and in range.
    corners = np.array([[x, y, z] for x in (0.38, 0.66) for y in (-0.22, 0.22) for z in (0.0, 0.15)])
    cam = sensor.pose.inverse().apply(corners)
    u = k.fx * cam[:, 0] / cam[:, 2] + k.cx
    v = k.fy * cam[:, 1] / cam[:, 2] + k.cy
    assert ((u > 10) & (u < k.width - 10) & (v > 10) & (v < k.height - 10)).all(), (u, v)
    assert (cam[:, 2] > cfg.min_range).all() and (cam[:, 2] < cfg.max_range).all()


def test_noise_free_capture_is_exact() -> None:
    world = AnalyticWorld()
    world.load_scene(default_contract_scene())
    capture = create(KinectConfig(noise=False), BuildContext()).capture(world)
    truth = capture.truth
    np.testing.assert_array_equal(capture.depth, truth.depth)
    table = [i for i, n in truth.body_names.items() if n == "table"][0]
    on_table = (truth.segmentation.reshape(-1) == table) & capture.cloud.finite_mask()
    np.testing.assert_allclose(capture.cloud.xyz[on_table, 2], 0.0, atol=2e-6)
    assert set(capture.timings) == {"render", "materials", "noise", "cloud"}


# --- the contract on the analytic renderer ---------------------------------------------------
class TestKinectContractAnalytic(SensorContract):
    @pytest.fixture
    def robot(self) -> AnalyticWorld:
        return AnalyticWorld()

    @pytest.fixture
    def sensor_factory(self) -> Callable[[int], KinectSensor]:
        return lambda seed: create(KinectConfig(), BuildContext(seed=seed))


class TestKinectContractAnalyticNoiseFree(SensorContract):
    sensor_is_noisy = False
    table_height_tol = 1e-5
    table_normal_tol_deg = 1e-3

    @pytest.fixture
    def robot(self) -> AnalyticWorld:
        return AnalyticWorld()

    @pytest.fixture
    def sensor_factory(self) -> Callable[[int], KinectSensor]:
        return lambda seed: create(KinectConfig(noise=False), BuildContext(seed=seed))


# --- acceptance on the analytic renderer ---------------------------------------------------
BOXES = [
    pytest.param([0.06, 0.04, 0.08], [0.52, 0.0], 0.3, id="tall-box-centre"),
    pytest.param([0.05, 0.05, 0.03], [0.40, -0.15], 0.0, id="flat-box-far-corner"),
]


@pytest.mark.parametrize("size, xy, yaw", BOXES)
def test_box_top_height_within_noise_bound(size: list[float], xy: list[float], yaw: float) -> None:
    scene = single_box_scene(size, xy, yaw)
    world = AnalyticWorld()
    world.load_scene(scene)
    exact = measure_box_top(world, create(KinectConfig(noise=False), BuildContext()), scene)
    assert abs(exact.error) < 1e-5
    top = measure_box_top(world, create(KinectConfig(), BuildContext(seed=1)), scene)
    assert top.bound < 0.002  # ~1.1-1.5 mm at 0.75-0.85 m: the Kinect measures this box to ~1 mm
    assert abs(top.error) <= top.bound, (top, top.error)


# --- errors ------------------------------------------------------------------------------
class _BrokenRenderer:
    """A backend whose renderer raises an engine error, or returns the wrong image size."""

    def __init__(self, wrong_size: bool) -> None:
        self.wrong_size = wrong_size

    def render(self, camera):  # type: ignore[no-untyped-def]
        if not self.wrong_size:
            raise RuntimeError("engine crashed")
        from tcf.camera import RenderedFrame

        return RenderedFrame(np.zeros((4, 4, 3), np.uint8), np.ones((4, 4), np.float32),
                             np.zeros((4, 4), np.int32), {}, camera)


@pytest.mark.parametrize("wrong_size", [False, True])
def test_render_failures_are_sensor_errors(wrong_size: bool) -> None:
    from tcf.errors import SensorError

    with pytest.raises(SensorError):
        create(KinectConfig(), BuildContext()).capture(_BrokenRenderer(wrong_size))  # type: ignore[arg-type]
