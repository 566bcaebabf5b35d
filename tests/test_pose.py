"""Pose algebra and camera geometry: the frame conventions everything else relies on."""

import numpy as np
import pytest

from tcf.camera import CameraSpec, Intrinsics, cloud_from_depth, depth_to_points
from tcf.pose import Pose


def test_compose_inverse_roundtrip():
    rng = np.random.default_rng(0)
    a = Pose.from_rpy(rng.normal(size=3), rng.normal(size=3), "world", "camera")
    b = Pose.from_rpy(rng.normal(size=3), rng.normal(size=3), "camera", "o0")
    ab = a @ b
    assert (ab.frame, ab.child) == ("world", "o0")
    p = rng.normal(size=(5, 3))
    np.testing.assert_allclose(ab.apply(p), a.apply(b.apply(p)))
    np.testing.assert_allclose((ab.inverse() @ ab).matrix, np.eye(4), atol=1e-12)
    with pytest.raises(ValueError):
        _ = b @ a


def test_quat_and_dict_roundtrip():
    pose = Pose.from_rpy([0.1, 0.2, 0.3], [0.3, -0.2, 1.0], child="x")
    again = Pose.from_dict(pose.to_dict())
    np.testing.assert_allclose(again.matrix, pose.matrix, atol=1e-12)
    np.testing.assert_allclose(Pose.from_quat(pose.translation, pose.quat_xyzw).rotation, pose.rotation, atol=1e-12)


def test_look_at_is_opencv_convention():
    cam = Pose.look_at([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], up=[1.0, 0.0, 0.0])
    np.testing.assert_allclose(cam.rotation[:, 2], [0, 0, -1], atol=1e-12)  # z forward: down
    assert np.isclose(np.linalg.det(cam.rotation), 1.0)
    # image "up" (-y) points along the up hint
    np.testing.assert_allclose(-cam.rotation[:, 1], [1, 0, 0], atol=1e-12)


def test_depth_backprojection_of_a_plane():
    intr = Intrinsics.from_fov(64, 48, 58.5, 46.6)
    fov = intr.fov_deg
    assert abs(fov[0] - 58.5) < 1e-9 and abs(fov[1] - 46.6) < 1e-9
    depth = np.full((48, 64), 0.8, np.float32)
    depth[0, 0] = np.nan
    pts = depth_to_points(depth, intr)
    assert np.isnan(pts[0]).all()
    np.testing.assert_allclose(pts[1:, 2], 0.8, rtol=1e-6)
    camera = CameraSpec(intr, Pose.look_at([0.5, 0.0, 0.8], [0.5, 0.0, 0.0]))
    cloud = cloud_from_depth(depth, None, camera)
    assert cloud.shape == (48, 64) and cloud.frame == "world"
    np.testing.assert_allclose(cloud.xyz[1:, 2], 0.0, atol=1e-6)  # the plane z = 0 in world
