"""The backend is found through the `tcf` entry point, built by the registry and selectable as robot=sapien."""

from __future__ import annotations

import subprocess
import sys

import pytest
from omegaconf import OmegaConf

from tcf.interfaces.robot import RobotBackend
from tcf.registry import discover
from tcf_sapien.config import SapienConfig

pytestmark = pytest.mark.sapien


def test_entry_point_registers_the_backend() -> None:
    registry = discover(autoload=True)
    spec = registry.get("robot", "sapien")
    assert spec.factory == "tcf_sapien.backend:create"
    assert spec.config is SapienConfig
    assert set(spec.requires) == {"sapien", "pybullet_data"}
    assert spec.distribution == "tcf-sapien"
    assert not registry.missing_imports(spec)
    assert not [b for b in registry.broken if b.plugin == "sapien"]


def test_tcf_plugins_lists_it(tcf_cli) -> None:
    out = tcf_cli("tcf-plugins")
    assert out.returncode == 0, out.stderr
    rows = [p for p in out.result["plugins"] if p["kind"] == "robot" and p["name"] == "sapien"]
    assert rows and rows[0]["available"] and rows[0]["distribution"] == "tcf-sapien", rows


def test_robot_sapien_config_group_exists(tcf_cli) -> None:
    """`tcf robot=sapien` composes the SapienConfig schema (a misspelt key is an error)."""
    out = tcf_cli("tcf", "robot=sapien", "robot.gripper_force=30", "--cfg", "job")
    assert out.returncode == 0, out.stderr
    robot = OmegaConf.create(out.stdout).robot
    assert robot.name == "sapien" and robot.gripper_force == 30.0 and robot.render is True
    bad = tcf_cli("tcf", "robot=sapien", "robot.gripper_forse=30", "--cfg", "job")
    assert bad.returncode != 0 and "gripper_forse" in bad.stderr


def test_registry_creates_a_working_backend() -> None:
    from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

    registry = discover(autoload=True)
    node = OmegaConf.merge(OmegaConf.structured(SapienConfig), {"render": False, "gripper_force": 30.0})
    robot = registry.create("robot", node)
    try:
        assert isinstance(robot, RobotBackend)
        assert robot.cfg.gripper_force == 30.0
        robot.load_scene(SceneSpec("s", TableSpec(), BinSpec(), [ObjectSpec()]))
        robot.step(0.1)
        assert set(robot.object_poses()) == {"o0"}
    finally:
        robot.close()


def test_entry_module_imports_no_engine() -> None:
    code = "import sys, tcf_sapien.plugin; print('sapien' in sys.modules, 'pybullet_data' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]
