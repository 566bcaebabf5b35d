"""Every scene preset loads into the PyBullet world and stays put."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from tcf.config import CONF_DIR, register_configs
from tcf.registry import BuildContext, get_registry
from tcf.scenes.resolve import resolve_scene

pytestmark = pytest.mark.pybullet
PRESETS = sorted(p.stem for p in (Path(CONF_DIR) / "scene").glob("*.yaml"))


@pytest.fixture(scope="module")
def robot():
    registry = get_registry()
    register_configs(registry)
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config")
    backend = registry.create("robot", cfg.robot, BuildContext())
    yield backend
    backend.close()


@pytest.mark.parametrize("preset", PRESETS)
def test_preset_loads_and_settles(preset, robot):
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=[f"scene={preset}", "seed=1"])
    scene = resolve_scene(cfg.scene)
    robot.load_scene(scene)
    robot.step(1.0)  # a second of physics: a badly placed object would fall or slide
    poses = robot.object_poses()
    assert sorted(poses) == sorted(o.name for o in scene.objects)
    for obj in scene.objects:
        moved = np.linalg.norm(poses[obj.name].translation - np.asarray(obj.position))
        assert moved < 0.01, f"{preset}: {obj.name} moved {moved:.3f} m while settling"
