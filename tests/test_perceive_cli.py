"""`tcf-perceive` as a user runs it: files in, perception.json / labels.npy / pictures out.

Bad input files and clouds (missing, corrupt, empty, NaN, no plane, millimetres, huge) are
tested in tests/test_bad_input.py.
"""

from __future__ import annotations

import json

import numpy as np
import open3d as o3d
import pytest

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect]


def write_ply(path, xyz):
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(xyz, float)))
    assert o3d.io.write_point_cloud(str(path), pc)
    return path


def table_grid(step=0.004, half=0.3, noise=0.001, seed=0):
    g = np.arange(-half, half, step)
    x, y = np.meshgrid(g + 0.6, g)
    z = np.random.default_rng(seed).normal(0.0, noise, x.shape)
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


@pytest.fixture(scope="module")
def captured(tmp_path_factory, tcf_cli_module):
    """A simulated Kinect cloud of the thesis's three-object scene, written by `tcf`."""
    run = tmp_path_factory.mktemp("capture")
    out = tcf_cli_module("tcf", "scene=thesis_fig_4_32", f"hydra.run.dir={run}")
    assert out.returncode == 0, out.stderr
    return run


def test_perceive_a_captured_cloud(captured, tmp_path, tcf_cli):
    out = tcf_cli("tcf-perceive", f"input={captured / 'cloud.ply'}", f"output_dir={tmp_path}")
    assert out.returncode == 0, out.stderr
    assert out.result["run_dir"] == str(tmp_path.resolve())
    record = json.loads((tmp_path / "perception.json").read_text())
    n_file = len(o3d.io.read_point_cloud(str(captured / "cloud.ply"), remove_nan_points=False).points)
    labels = np.load(tmp_path / "labels.npy")
    assert labels.dtype == np.int32 and labels.shape == (n_file,)
    assert record["table_inliers"] == int((labels == 0).sum()) > 0.5 * n_file
    assert len(record["objects"]) >= 3
    for k, obj in enumerate(record["objects"]):
        assert obj["id"] == f"o{k}" and (labels == k + 1).sum() == obj["num_points"]
        assert set(obj["directions"]) == {"dir1", "dir2", "dir3", "dir4"}
    a, b, c, d = record["plane"]["coefficients"]
    assert c > 0.99 and abs(d) < 0.005  # the table z = 0 in world, normal up
    facts = record["predicates"]["facts"]
    assert any(f.startswith("(block_push") for f in facts)
    for key, push in record["predicates"]["pushes"].items():
        assert push["cost"] >= 1 and round(push["length"] / 0.03, 6).is_integer(), key
    for name in ("segmented.ply", "objects.png"):
        assert (tmp_path / name).is_file()


def test_perceive_in_camera_frame_with_extrinsics(captured, tmp_path, tcf_cli):
    capture = json.loads((captured / "capture.json").read_text())
    world_from_camera = np.array(capture["extrinsics"]["matrix"])
    xyz = np.asarray(o3d.io.read_point_cloud(str(captured / "cloud.ply"), remove_nan_points=False).points)
    camera_from_world = np.linalg.inv(world_from_camera)
    in_camera = xyz @ camera_from_world[:3, :3].T + camera_from_world[:3, 3]
    np.savez(tmp_path / "cam.npz", xyz=in_camera.reshape(480, 640, 3))
    extr = "[" + ",".join(f"{v:.9f}" for v in world_from_camera.ravel()) + "]"
    out = tcf_cli("tcf-perceive", f"input={tmp_path / 'cam.npz'}", "input.frame=camera",
                  f"input.extrinsics={extr}", f"output_dir={tmp_path / 'out'}")
    assert out.returncode == 0, out.stderr
    record = json.loads((tmp_path / "out" / "perception.json").read_text())
    assert record["frame"] == "camera"
    normal = np.array(record["plane"]["coefficients"][:3])
    # in the camera frame the table normal points towards the sensor (the origin)
    assert normal @ (world_from_camera[:3, :3].T @ np.array([0, 0, 1.0])) > 0.99
    assert len(record["objects"]) >= 3


def test_bare_table_is_zero_objects(tmp_path, tcf_cli):
    path = write_ply(tmp_path / "table.ply", table_grid())
    out = tcf_cli("tcf-perceive", f"input={path}", f"output_dir={tmp_path / 'out'}")
    assert out.returncode == 0, out.stderr
    assert out.result["objects"] == 0
    record = json.loads((tmp_path / "out" / "perception.json").read_text())
    assert record["objects"] == [] and record["predicates"]["facts"] == []


@pytest.mark.parametrize("suffix", [".pcd", ".xyz", ".npz"])
def test_file_formats_keep_the_point_order(captured, tmp_path, tcf_cli, suffix):
    """Every supported format gives one label per point of the file, NaN points included."""
    pc = o3d.io.read_point_cloud(str(captured / "cloud.ply"), remove_nan_points=False)
    xyz = np.asarray(pc.points)
    path = tmp_path / f"cloud{suffix}"
    if suffix == ".npz":
        np.savez(path, xyz=xyz.reshape(480, 640, 3), rgb=np.asarray(pc.colors).reshape(480, 640, 3))
    elif suffix == ".xyz":
        finite = xyz[np.isfinite(xyz).all(axis=1)]
        xyz = finite
        np.savetxt(path, finite, fmt="%.6f")
    else:
        assert o3d.io.write_point_cloud(str(path), pc)
    out = tcf_cli("tcf-perceive", f"input={path}", f"output_dir={tmp_path / 'out'}")
    assert out.returncode == 0, out.stderr
    labels = np.load(tmp_path / "out" / "labels.npy")
    assert labels.shape == (len(xyz),)
    assert (labels[~np.isfinite(xyz).all(axis=1)] == -1).all()
    assert out.result["objects"] >= 3
