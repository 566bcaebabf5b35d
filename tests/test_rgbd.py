"""RGB-D pairs and input preparation (tcf.rgbd, tcf.perception.inputs): the parts a user's files go through.

Intrinsics in every supported layout give the same camera; depth in PNG (mm), NPY and EXR (m) gives
the same metres; open3d's back-projection agrees with tcf's own pinhole model; scale, crop and
max_depth keep organized clouds organized. The CLI runs are in tests/test_perceive_rgbd.py.
"""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from tcf.camera import Intrinsics, depth_to_points
from tcf.cloud import PointCloud
from tcf.errors import ConfigError, InputFileError
from tcf.perception.inputs import crop_box, limit_depth, load_input, scale_cloud
from tcf.rgbd import CameraModel, cloud_from_rgbd, load_rgbd, read_depth, read_intrinsics

FX, FY, CX, CY, W, H = 525.0, 526.5, 319.5, 239.25, 640, 480
DIST = [0.1, -0.05, 0.001, 0.002, 0.0]


def _check(cam: CameraModel, dist: bool = True) -> None:
    assert (cam.fx, cam.fy, cam.cx, cam.cy) == pytest.approx((FX, FY, CX, CY))
    assert (cam.width, cam.height) == (W, H)
    if dist:
        assert list(cam.distortion) == pytest.approx(DIST)


def test_intrinsics_json_yaml_open3d(tmp_path) -> None:
    (tmp_path / "k.json").write_text(json.dumps({"fx": FX, "fy": FY, "cx": CX, "cy": CY, "width": W, "height": H,
                                                 "distortion": DIST}))
    _check(read_intrinsics(tmp_path / "k.json"))
    (tmp_path / "k.yaml").write_text(f"fx: {FX}\nfy: {FY}\ncx: {CX}\ncy: {CY}\nwidth: {W}\nheight: {H}\n"
                                     f"dist_coeffs: {DIST}\n")
    _check(read_intrinsics(tmp_path / "k.yaml"))
    import open3d as o3d

    o3d.io.write_pinhole_camera_intrinsic(str(tmp_path / "o3d.json"),
                                          o3d.camera.PinholeCameraIntrinsic(W, H, FX, FY, CX, CY))
    _check(read_intrinsics(tmp_path / "o3d.json"), dist=False)


def test_intrinsics_opencv_filestorage_and_ros(tmp_path) -> None:
    fs = cv2.FileStorage(str(tmp_path / "cv.yml"), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", W)
    fs.write("image_height", H)
    fs.write("camera_matrix", np.array([[FX, 0, CX], [0, FY, CY], [0, 0, 1]]))
    fs.write("distortion_coefficients", np.array(DIST).reshape(1, 5))
    fs.release()
    _check(read_intrinsics(tmp_path / "cv.yml"))
    # camera_calibration_parsers' file (what ROS camera_info_manager writes)
    (tmp_path / "ros.yaml").write_text(
        f"image_width: {W}\nimage_height: {H}\ncamera_name: kinect\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
        f"  data: [{FX}, 0, {CX}, 0, {FY}, {CY}, 0, 0, 1]\ndistortion_model: plumb_bob\n"
        f"distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: {DIST}\n")
    _check(read_intrinsics(tmp_path / "ros.yaml"))
    # a sensor_msgs/CameraInfo message dump (ROS 2 field names)
    (tmp_path / "msg.yaml").write_text(f"height: {H}\nwidth: {W}\nd: {DIST}\nk: [{FX}, 0, {CX}, 0, {FY}, {CY}, 0, 0, 1]\n")
    _check(read_intrinsics(tmp_path / "msg.yaml"))


def test_bad_intrinsics_name_the_file(tmp_path) -> None:
    (tmp_path / "k.json").write_text(json.dumps({"f": 1}))
    with pytest.raises(InputFileError, match="k.json: no fx, fy, cx, cy") as info:
        read_intrinsics(tmp_path / "k.json")
    assert "input.intrinsics" in info.value.fix
    with pytest.raises(InputFileError, match="not found"):
        read_intrinsics(tmp_path / "nope.yaml")
    (tmp_path / "neg.json").write_text(json.dumps({"fx": -1, "fy": 1, "cx": 0, "cy": 0}))
    with pytest.raises(InputFileError, match="positive"):
        read_intrinsics(tmp_path / "neg.json")


def test_depth_formats_give_the_same_metres(tmp_path) -> None:
    import OpenEXR

    rng = np.random.default_rng(0)
    mm = rng.integers(500, 2000, size=(6, 8)).astype(np.uint16)
    mm[0, 0] = 0  # no measurement
    metres = np.where(mm > 0, mm / 1000.0, np.nan)
    cv2.imwrite(str(tmp_path / "d.png"), mm)
    np.save(tmp_path / "d.npy", metres.astype(np.float32))
    with OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                      {"Z": np.nan_to_num(metres).astype(np.float32)}) as f:
        f.write(str(tmp_path / "d.exr"))
    for name, scale in (("d.png", 0.001), ("d.npy", 1.0), ("d.exr", 1.0)):
        depth, used = read_depth(tmp_path / name)
        assert used == scale
        np.testing.assert_allclose(depth, metres, atol=1e-6, err_msg=name)
        assert np.isnan(depth[0, 0])
    depth, _ = read_depth(tmp_path / "d.png", depth_scale=0.0001)  # a 0.1 mm sensor
    assert depth[1, 1] == pytest.approx(mm[1, 1] * 1e-4)
    (tmp_path / "d.bmp").write_bytes(b"BM")
    with pytest.raises(InputFileError, match="unknown depth image format .bmp"):
        read_depth(tmp_path / "d.bmp")
    cv2.imwrite(str(tmp_path / "rgb.png"), np.zeros((6, 8, 3), np.uint8))
    with pytest.raises(InputFileError, match="not one numeric channel"):
        read_depth(tmp_path / "rgb.png")


def test_open3d_back_projection_matches_the_pinhole_model() -> None:
    rng = np.random.default_rng(1)
    depth = rng.uniform(0.5, 2.0, size=(48, 64))
    depth[5, 7] = np.nan
    rgb = rng.integers(0, 255, size=(48, 64, 3)).astype(np.uint8)
    cam = CameraModel(60.0, 61.0, 31.5, 23.0)
    cloud = cloud_from_rgbd(depth, rgb, cam)
    expected = depth_to_points(depth, Intrinsics(64, 48, 60.0, 61.0, 31.5, 23.0))
    assert cloud.frame == "camera" and cloud.shape == (48, 64)
    np.testing.assert_allclose(cloud.xyz, expected, atol=1e-6)  # float32 depth inside open3d
    assert np.isnan(cloud.xyz[5 * 64 + 7]).all()
    assert (cloud.rgb == rgb.reshape(-1, 3)).all()


def test_distortion_is_removed_before_back_projection() -> None:
    """A flat wall at 1 m seen through a distorting lens stays a flat wall at 1 m (nearest-neighbour depth)."""
    depth = np.ones((48, 64))
    cam = CameraModel(60.0, 60.0, 31.5, 23.5, distortion=(0.2, 0.0, 0.0, 0.0))
    cloud = cloud_from_rgbd(depth, None, cam)
    z = cloud.xyz[:, 2]
    assert np.nanmax(np.abs(z - 1.0)) < 1e-6
    # barrel distortion shrinks the image: the undistorted corners see no measurement
    assert np.isnan(z.reshape(48, 64)[0, 0]) and not np.isnan(z.reshape(48, 64)[24, 32])


def test_pair_size_mismatch_and_missing_intrinsics(tmp_path) -> None:
    cv2.imwrite(str(tmp_path / "d.png"), np.full((48, 64), 1000, np.uint16))
    cv2.imwrite(str(tmp_path / "c.png"), np.zeros((24, 32, 3), np.uint8))
    (tmp_path / "k.json").write_text(json.dumps({"fx": 60, "fy": 60, "cx": 31.5, "cy": 23.5}))
    with pytest.raises(InputFileError, match="32x24 and the depth image .* 64x48"):
        load_rgbd(tmp_path / "d.png", tmp_path / "k.json", tmp_path / "c.png")
    with pytest.raises(InputFileError, match="without intrinsics"):
        load_rgbd(tmp_path / "d.png", None)
    (tmp_path / "k640.json").write_text(json.dumps({"fx": 60, "fy": 60, "cx": 31.5, "cy": 23.5, "width": 640,
                                                    "height": 480}))
    with pytest.raises(InputFileError, match="for 640x480 images"):
        load_rgbd(tmp_path / "d.png", tmp_path / "k640.json")


def _grid_cloud(frame: str = "camera") -> PointCloud:
    g = np.linspace(-1.0, 1.0, 5)
    xyz = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    xyz = np.column_stack([xyz, 1.0 + xyz[:, 0]])  # z from 0 to 2 m
    return PointCloud(xyz, frame, shape=(5, 5))


def test_scale_crop_and_max_depth_keep_the_cloud_organized() -> None:
    cloud = _grid_cloud()
    mm = scale_cloud(PointCloud(cloud.xyz * 1000.0, "camera", shape=(5, 5)), 0.001)
    np.testing.assert_allclose(mm.xyz, cloud.xyz)
    cropped = crop_box(cloud, [-0.6, -2, 0, 0.6, 2, 3])
    assert cropped.shape == (5, 5) and len(cropped) == 25
    kept = cropped.finite_mask()
    assert kept.sum() == 15 and np.all(np.abs(cloud.xyz[kept, 0]) <= 0.6)
    near = limit_depth(cloud, 1.25)
    assert near.finite_mask().sum() == 15 and np.nanmax(near.xyz[:, 2]) <= 1.25
    with pytest.raises(InputFileError, match="leaves no point of the 25 finite points") as info:
        crop_box(cloud, [5, 5, 5, 6, 6, 6])
    assert "the finite points span [-1.000, -1.000, 0.000, 1.000, 1.000, 2.000]" in info.value.fix
    with pytest.raises(ConfigError, match="min < max"):
        crop_box(cloud, [1, 0, 0, 0, 1, 1])
    with pytest.raises(ConfigError, match="camera frame"):
        limit_depth(_grid_cloud("world"), 1.0)
    with pytest.raises(ConfigError, match="input.scale=-1"):
        scale_cloud(cloud, -1.0)


def test_load_input_rejects_a_file_and_a_pair_together(tmp_path) -> None:
    from omegaconf import OmegaConf

    from tcf.config import InputConfig

    inp = OmegaConf.structured(InputConfig(file="a.pcd", depth="d.png"))
    with pytest.raises(ConfigError, match="input.file and input.depth are both given"):
        load_input(inp)
    with pytest.raises(InputFileError, match="without a depth image"):
        load_input(OmegaConf.structured(InputConfig(color="c.png", intrinsics="k.json")))
