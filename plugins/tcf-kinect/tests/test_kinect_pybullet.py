"""The Kinect on the real PyBullet robot backend (tcf-pybullet): the sensor contract and the
box-top acceptance test. Skipped only when tcf_pybullet is not installed."""

from __future__ import annotations

from typing import Callable, Iterator

import numpy as np
import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)

from tcf.registry import BuildContext, discover  # noqa: E402
from tcf.testing.sensor_contract import SensorContract  # noqa: E402
from tcf_kinect.config import KinectConfig  # noqa: E402
from tcf_kinect.sensor import KinectSensor  # noqa: E402

from kinect_box_top import measure_box_top, single_box_scene  # noqa: E402

pytestmark = [pytest.mark.kinect, pytest.mark.pybullet, pytest.mark.render]


def _pybullet_robot():  # type: ignore[no-untyped-def]
    registry = discover()
    spec = registry.get("robot", "pybullet")
    return registry.create("robot", spec.config(), BuildContext(seed=0))


def _kinect(seed: int, **changes: object) -> KinectSensor:
    return discover().create("sensor", KinectConfig(**changes), BuildContext(seed=seed))


@pytest.fixture(scope="module")
def pybullet_robot() -> Iterator[object]:
    """One PyBullet world for the module: every test loads its own scene into it."""
    robot = _pybullet_robot()
    yield robot
    robot.close()


class TestKinectContractPybullet(SensorContract):
    @pytest.fixture
    def robot(self, pybullet_robot):  # type: ignore[no-untyped-def]
        return pybullet_robot

    @pytest.fixture
    def sensor_factory(self) -> Callable[[int], KinectSensor]:
        return _kinect


@pytest.mark.parametrize(
    "size, xy, yaw",
    [
        pytest.param([0.06, 0.04, 0.08], [0.52, 0.0], 0.3, id="tall-box-centre"),
        pytest.param([0.05, 0.05, 0.03], [0.40, -0.15], 0.0, id="flat-box-far-corner"),
    ],
)
def test_box_top_height_within_noise_bound(pybullet_robot, size: list[float], xy: list[float], yaw: float) -> None:  # type: ignore[no-untyped-def]
    """A box of known size on the table: its top height from the Kinect cloud (the median z of
    the top-face points the renderer labels as the box, minus the table height) is within the
    noise model's bound (kinect_box_top.BoxTop.bound: about 1.3 mm at 0.77 m, 1.5 mm at 0.85 m)."""
    scene = single_box_scene(size, xy, yaw)
    pybullet_robot.load_scene(scene)
    # The renderer itself is exact to 10 um (the box settles by about 10 um: truth is its pose).
    exact = measure_box_top(pybullet_robot, _kinect(0, noise=False), scene)
    assert abs(exact.error) < 1e-5, exact
    top = measure_box_top(pybullet_robot, _kinect(1), scene)
    assert abs(top.expected - size[2]) < 5e-4  # the box stands on the table
    assert top.bound < 0.002
    assert abs(top.error) <= top.bound, (top, top.error)


def test_robot_at_home_does_not_cover_the_clutter_region(pybullet_robot) -> None:  # type: ignore[no-untyped-def]
    """With the arm at home, every pixel looking at the clutter region sees the table."""
    pybullet_robot.load_scene(single_box_scene([0.05, 0.05, 0.05], [0.52, 0.0]))
    capture = _kinect(0, noise=False).capture(pybullet_robot)
    truth = capture.truth
    xyz = capture.cloud.xyz.reshape(*truth.depth.shape, 3)
    in_region = (xyz[..., 0] > 0.38) & (xyz[..., 0] < 0.66) & (np.abs(xyz[..., 1]) < 0.22)
    robot_ids = [i for i, n in truth.body_names.items() if n == "robot"]
    assert not np.isin(truth.segmentation[in_region], robot_ids).any()
