"""The backend is found through the `tcf` entry point and built by the registry."""

from __future__ import annotations

import subprocess
import sys

import pytest
from omegaconf import OmegaConf

from tcf.interfaces.robot import RobotBackend
from tcf.registry import discover
from tcf_pybullet.config import PybulletConfig

pytestmark = pytest.mark.pybullet


def test_entry_point_registers_the_backend() -> None:
    registry = discover(autoload=True)
    spec = registry.get("robot", "pybullet")
    assert spec.factory == "tcf_pybullet.backend:create"
    assert spec.config is PybulletConfig
    assert set(spec.requires) == {"pybullet", "pybullet_data"}
    assert spec.distribution == "tcf-pybullet"
    assert not registry.missing_imports(spec)
    assert not [b for b in registry.broken if b.plugin == "pybullet"]


def test_registry_creates_a_working_backend() -> None:
    from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

    registry = discover(autoload=True)
    robot = registry.create("robot", PybulletConfig())
    try:
        assert isinstance(robot, RobotBackend)
        robot.load_scene(SceneSpec("s", TableSpec(), BinSpec(), [ObjectSpec()]))
        robot.step(0.1)
        assert set(robot.object_poses()) == {"o0"}
    finally:
        robot.close()


def test_config_is_omegaconf_structured() -> None:
    node = OmegaConf.structured(PybulletConfig)
    node.gripper_force = 30.0
    registry = discover(autoload=True)
    robot = registry.create("robot", OmegaConf.merge(node, {"home": [0.0, -1.6, 0.0, -2.8, 0.0, 1.2, 0.785]}))
    try:
        assert robot.cfg.gripper_force == 30.0
        assert robot.arm.home[1] == pytest.approx(-1.6)
    finally:
        robot.close()


def test_entry_module_imports_no_engine() -> None:
    code = "import sys, tcf_pybullet.plugin; print('pybullet' in sys.modules, 'pybullet_data' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]
