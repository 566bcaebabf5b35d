"""The example plugin's tests, the way a plugin author writes them with tcf's pytest plugin.

tcf installs a pytest plugin (``tcf.testing``, loaded automatically; ``pytest -p tcf.testing``
names it): the contract suite of a backend's kind needs only the registered name, and the
fixtures ``tcf_registry``, ``tcf_backend`` and ``tcf_cli`` build backends and run commands as a
user would. Run them after installing the plugin (``pip install examples/third_party_plugin``)::

    pytest examples/third_party_plugin/tests
"""

from __future__ import annotations

import numpy as np
import pytest

from tcf.testing import SensorContract

pytestmark = pytest.mark.ideal_depth  # the plugin registers one marker per registered backend


class TestIdealDepthContract(SensorContract):
    """sensor/ideal_depth passes the sensor contract (rendered through robot/pybullet)."""

    backend = "ideal_depth"
    backend_config = {"width": 160, "height": 120}  # smaller images, the same checks
    sensor_is_noisy = False  # exact depth: every seed gives the same cloud

    @pytest.fixture
    def depth_range(self) -> tuple[float, float]:
        """The ideal camera measures any depth in front of it (m)."""
        return 0.0, float("inf")


def test_registered_by_its_entry_point(tcf_registry) -> None:
    spec = tcf_registry.get("sensor", "ideal_depth")
    assert spec.distribution == "tcf-example-plugin"
    assert tcf_registry.missing_imports(spec) == []


def test_depth_is_exact(tcf_backend) -> None:
    """The table top (z = 0 in world) comes back at z = 0 to float precision."""
    from tcf.testing.sensor_contract import default_contract_scene

    robot = tcf_backend("robot", "pybullet")
    robot.load_scene(default_contract_scene())
    capture = tcf_backend("sensor", "ideal_depth", width=160, height=120).capture(robot)
    table = capture.truth.segmentation == next(i for i, n in capture.truth.body_names.items() if n == "table")
    z = capture.cloud.xyz.reshape(120, 160, 3)[table][:, 2]
    assert capture.cloud.frame == "world" and table.sum() > 1000
    assert np.nanmax(np.abs(z)) < 1e-3


def test_selected_on_the_command_line(tcf_cli) -> None:
    out = tcf_cli("tcf", "sensor=ideal_depth", "sensor.width=160", "--cfg", "job")
    assert out.returncode == 0, out.stderr
    assert "name: ideal_depth" in out.stdout and "width: 160" in out.stdout
