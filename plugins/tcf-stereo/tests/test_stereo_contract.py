"""The stereo sensor on the PyBullet robot backend (textured scenes): the sensor contract for both
matchers. Skipped only when tcf_pybullet is not installed."""

from __future__ import annotations

from typing import Callable, Iterator

import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)

from tcf.registry import BuildContext, discover  # noqa: E402
from tcf.testing.sensor_contract import SensorContract  # noqa: E402
from tcf_stereo.config import StereoConfig  # noqa: E402
from tcf_stereo.sensor import StereoSensor  # noqa: E402

pytestmark = [pytest.mark.stereo, pytest.mark.pybullet, pytest.mark.render]


@pytest.fixture(scope="module")
def pybullet_robot() -> Iterator[object]:
    """One PyBullet world (textures on, the default) for the module."""
    registry = discover()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    yield robot
    robot.close()


class TestStereoContractSgbm(SensorContract):
    @pytest.fixture
    def robot(self, pybullet_robot):  # type: ignore[no-untyped-def]
        return pybullet_robot

    @pytest.fixture
    def sensor_factory(self) -> Callable[[int], StereoSensor]:
        return lambda seed: discover().create("sensor", StereoConfig(matcher="sgbm"), BuildContext(seed=seed))


class TestStereoContractBm(TestStereoContractSgbm):
    @pytest.fixture
    def sensor_factory(self) -> Callable[[int], StereoSensor]:
        return lambda seed: discover().create("sensor", StereoConfig(matcher="bm"), BuildContext(seed=seed))
