"""The checkers are found through the `tcf` entry point and built by the registry."""

from __future__ import annotations

import subprocess
import sys

import pytest
from omegaconf import OmegaConf
from reach_helpers import grasp_action

from tcf.errors import PluginError
from tcf.interfaces.reachability import ReachabilityChecker
from tcf.registry import BuildContext, discover
from tcf_reachability.config import IkConfig, OmplConfig

pytestmark = [pytest.mark.ik, pytest.mark.pybullet]


def test_entry_point_registers_both_backends() -> None:
    registry = discover(autoload=True)
    ik = registry.get("reachability", "ik")
    assert ik.factory == "tcf_reachability.ik:create" and ik.config is IkConfig
    assert ik.requires == ("pinocchio",)
    ompl = registry.get("reachability", "ompl")
    assert ompl.factory == "tcf_reachability.motion:create" and ompl.config is OmplConfig
    assert ompl.requires == ("pinocchio", "ompl")
    assert ik.distribution == ompl.distribution == "tcf-reachability"
    assert not [b for b in registry.broken if b.plugin == "reachability"]


def test_registry_creates_the_ik_checker(reach_robot) -> None:
    registry = discover(autoload=True)
    ctx = BuildContext(seed=0, robot=reach_robot)
    ik = registry.create("reachability", IkConfig(), ctx)
    assert isinstance(ik, ReachabilityChecker)
    assert ik.check(grasp_action(0.5, 0.0, 0.05), reach_robot.arm.home).feasible
    # A Hydra-style mapping works too, validated against the schema.
    node = OmegaConf.merge(OmegaConf.structured(IkConfig), {"restarts": 2})
    assert registry.create("reachability", node, ctx).cfg.restarts == 2


@pytest.mark.ompl
def test_registry_creates_the_ompl_checker(reach_robot) -> None:
    pytest.importorskip("ompl")
    registry = discover(autoload=True)
    ctx = BuildContext(seed=0, robot=reach_robot)
    ompl = registry.create("reachability", {"name": "ompl", "planning_time": 0.5}, ctx)
    assert isinstance(ompl, ReachabilityChecker) and hasattr(ompl, "set_obstacles")
    assert ompl.check(grasp_action(0.5, 0.0, 0.05), reach_robot.arm.home).feasible


def test_factory_without_robot_backend_fails_clearly() -> None:
    registry = discover(autoload=True)
    with pytest.raises(PluginError, match="needs the robot backend's arm model"):
        registry.create("reachability", IkConfig(), BuildContext(seed=0))


def test_bad_config_values_are_config_errors() -> None:
    from tcf.errors import ConfigError

    with pytest.raises(ConfigError, match="time_limit"):
        IkConfig(time_limit=0.0)
    with pytest.raises(ConfigError, match="log_level"):
        OmplConfig(log_level="loud")


def test_entry_module_imports_no_engine() -> None:
    code = (
        "import sys, tcf_reachability.plugin; "
        "print(*[m in sys.modules for m in ('pinocchio', 'ompl', 'coal')])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False", "False"]
