"""Errors people can act on: missing files, bad shapes, bad commands, a closed backend."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.errors import RobotError
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_pybullet.backend import create
from tcf_pybullet.config import PybulletConfig

pytestmark = pytest.mark.pybullet


def _scene(*objects: ObjectSpec) -> SceneSpec:
    return SceneSpec("errors", TableSpec(), BinSpec(), list(objects))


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


def test_mesh_object_is_centred_on_its_bounding_box(robot, tmp_path) -> None:
    """A unit cube mesh with its origin at a corner, scaled by size, rests where its spec says."""
    corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    obj = tmp_path / "cube.obj"
    obj.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners) + "".join(f"f {a} {b} {c} {d}\n" for a, b, c, d in faces))
    size = [0.04, 0.06, 0.03]
    spec = ObjectSpec("m0", "mesh", size, [0.5, 0.1, 0.015], mesh=str(obj))
    robot.load_scene(_scene(spec))
    pose = robot.object_poses()["m0"]
    assert pose.translation == pytest.approx(spec.position, abs=0.003)


def test_bad_cylinder_and_shape(robot) -> None:
    with pytest.raises(RobotError, match="diameter"):
        robot.load_scene(_scene(ObjectSpec("c0", "cylinder", [0.05, 0.04, 0.1], [0.5, 0.0, 0.05])))
    with pytest.raises(RobotError, match="unknown shape 'sphere'"):
        robot.load_scene(_scene(ObjectSpec("s0", "sphere", [0.05, 0.05, 0.05], [0.5, 0.0, 0.05])))
    with pytest.raises(RobotError, match="reserved|twice"):
        robot.load_scene(_scene(ObjectSpec("o0"), ObjectSpec("o0", position=[0.6, 0.0, 0.025])))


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
        create(PybulletConfig(urdf="/nonexistent/arm.urdf"))


def test_bad_grasp_mode() -> None:
    with pytest.raises(ValueError, match="grasp_mode"):
        PybulletConfig(grasp_mode="magnet")
