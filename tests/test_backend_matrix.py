"""The contract suites over every registered robot backend and depth sensor (ids: backend names).

Each backend's own tests run its contract too; this matrix is what makes a newly registered
backend (a third party's included) go through the same checks without writing a test. A
backend whose plugin is broken fails here; one that is not installed is not registered and
so not collected. Sensors are checked on the PyBullet world (the reference renderer).
"""

from __future__ import annotations

from typing import Any, Callable, Iterator

import pytest

from tcf.registry import BuildContext, discover
from tcf.testing.contracts import RobotContract, SensorContract

REGISTRY = discover()
ROBOTS = REGISTRY.names("robot")
SENSORS = REGISTRY.names("sensor")


def _create(kind: str, name: str, seed: int = 0) -> Any:
    return REGISTRY.create(kind, REGISTRY.get(kind, name).config(), BuildContext(seed=seed))


@pytest.mark.render
class TestEveryRobot(RobotContract):
    @pytest.fixture(params=ROBOTS)
    def robot(self, request: pytest.FixtureRequest) -> Iterator[Any]:
        backend = _create("robot", request.param)
        yield backend
        backend.close()


@pytest.fixture(scope="module")
def reference_world() -> Iterator[Any]:
    if "pybullet" not in ROBOTS:
        pytest.skip("the sensor matrix renders with the pybullet robot backend: pip install -e plugins/tcf-pybullet")
    world = _create("robot", "pybullet")
    yield world
    world.close()


@pytest.mark.render
@pytest.mark.pybullet
class TestEverySensor(SensorContract):
    @pytest.fixture(params=SENSORS)
    def sensor_name(self, request: pytest.FixtureRequest) -> str:
        return request.param

    @pytest.fixture
    def robot(self, reference_world: Any) -> Any:
        return reference_world

    @pytest.fixture
    def sensor_factory(self, sensor_name: str) -> Callable[[int], Any]:
        return lambda seed: _create("sensor", sensor_name, seed)


def test_the_matrix_covers_the_shipped_backends() -> None:
    """The backends this repository ships are registered (so the matrix above runs them)."""
    assert {"pybullet", "sapien"} <= set(ROBOTS), f"robot backends registered: {ROBOTS}"
    assert {"kinect", "stereo"} <= set(SENSORS), f"depth sensors registered: {SENSORS}"
