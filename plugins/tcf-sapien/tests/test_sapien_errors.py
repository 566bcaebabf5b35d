"""Errors people can act on: no Vulkan driver, missing files, bad shapes, bad commands, a closed backend."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from tcf.errors import RobotError
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_sapien.backend import create
from tcf_sapien.config import SapienConfig

pytestmark = pytest.mark.sapien


def _scene(*objects: ObjectSpec) -> SceneSpec:
    return SceneSpec("errors", TableSpec(), BinSpec(), list(objects))


@pytest.fixture
def robot():
    backend = create(SapienConfig(render=False))
    yield backend
    backend.close()


def test_no_vulkan_driver_names_the_icd_files_and_the_fix() -> None:
    """With the Vulkan loader pointed at no driver, creating the backend says what to install."""
    code = (
        "from tcf_sapien.backend import create\n"
        "from tcf_sapien.config import SapienConfig\n"
        "from tcf.errors import RobotError\n"
        "try:\n    create(SapienConfig())\nexcept RobotError as e:\n    print(e)\n"
    )
    env = dict(os.environ, VK_ICD_FILENAMES="/nonexistent/no_driver.json")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    message = out.stdout
    assert "renderer cannot start" in message, out.stdout + out.stderr
    assert "/nonexistent/no_driver.json" in message and "ICD" in message
    assert "mesa-vulkan-drivers" in message and "make system" in message and "robot.render=false" in message


def test_render_off_says_so(robot) -> None:
    from tcf.testing.robot_contract import down_camera

    robot.load_scene(_scene(ObjectSpec("o0")))
    with pytest.raises(RobotError, match="render"):
        robot.render(down_camera())


def test_missing_mesh_names_object_and_path(robot, tmp_path) -> None:
    path = tmp_path / "no_such_mug.obj"
    mug = ObjectSpec("mug", "mesh", [1.0, 1.0, 1.0], [0.5, 0.0, 0.05], mesh=str(path))
    with pytest.raises(RobotError) as info:
        robot.load_scene(_scene(mug))
    assert "mug" in str(info.value) and str(path) in str(info.value)
    # The failed load left an empty world, not half a scene, and the backend still works.
    assert robot.object_poses() == {}
    robot.load_scene(_scene(ObjectSpec("o0")))
    assert set(robot.object_poses()) == {"o0"}


def test_bad_cylinder_and_shape(robot) -> None:
    with pytest.raises(RobotError, match="diameter"):
        robot.load_scene(_scene(ObjectSpec("c0", "cylinder", [0.05, 0.04, 0.1], [0.5, 0.0, 0.05])))
    with pytest.raises(RobotError, match="unknown shape 'sphere'"):
        robot.load_scene(_scene(ObjectSpec("s0", "sphere", [0.05, 0.05, 0.05], [0.5, 0.0, 0.05])))
    with pytest.raises(RobotError, match="reserved|twice"):
        robot.load_scene(_scene(ObjectSpec("o0"), ObjectSpec("o0", position=[0.6, 0.0, 0.025])))


def test_cylinder_stands_upright(robot) -> None:
    """SAPIEN's cylinders lie along x; the backend stands them on their axis (z) as the spec says."""
    spec = ObjectSpec("c0", "cylinder", [0.06, 0.06, 0.12], [0.5, 0.0, 0.06])
    robot.load_scene(_scene(spec))
    pose = robot.object_poses()["c0"]
    assert pose.translation == pytest.approx(spec.position, abs=0.002)  # 6 cm up: standing, not lying


def test_bad_waypoints(robot) -> None:
    with pytest.raises(RobotError, match=r"\(K, 7\)"):
        robot.execute_trajectory(np.zeros((2, 6)), 1.0)
    outside = robot.arm.home.copy()
    outside[3] = 1.0  # panda_joint4 must be <= 0
    with pytest.raises(RobotError, match="panda_joint4"):
        robot.execute_trajectory(outside[None, :], 1.0)


def test_closed_backend_raises(robot) -> None:
    robot.close()
    with pytest.raises(RobotError, match="closed"):
        robot.joint_positions()


def test_missing_urdf() -> None:
    with pytest.raises(RobotError, match="does not exist"):
        create(SapienConfig(urdf="/nonexistent/arm.urdf", render=False))


def test_bad_config_values() -> None:
    with pytest.raises(ValueError, match="opening_width"):
        SapienConfig(opening_width=0.09)
    with pytest.raises(ValueError, match="time_step"):
        SapienConfig(time_step=0.0)
