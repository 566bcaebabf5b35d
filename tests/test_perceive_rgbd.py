"""`tcf-perceive` on a user's capture, as a user runs it: an RGB-D pair, millimetres, a crop, bad files,
and perceive -> plan in two commands.

The capture is a simulated Kinect frame of three boxes written the way `tcf` writes its first capture
(rgb.png, depth.png in millimetres, capture.json with the intrinsics and the camera pose); the
"equivalent organized PCD" is the same depth back-projected by tcf's own pinhole model
(:func:`tcf.camera.depth_to_points`, not open3d's) and written in the camera frame.
"""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.render]


@pytest.fixture(scope="module")
def capture_dir(tmp_path_factory):
    from tcf.camera import depth_to_points
    from tcf.cloud import PointCloud
    from tcf.evaluation.labelled import write_labelled_pcd
    from tcf.pipeline import write_capture
    from tcf.registry import BuildContext, discover
    from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
    from tcf_kinect.config import KinectConfig
    from tcf_pybullet.config import PybulletConfig

    out = tmp_path_factory.mktemp("capture")
    registry = discover()
    robot = registry.create("robot", PybulletConfig(), BuildContext(seed=0))
    boxes = [ObjectSpec(name=f"box{k}", shape="box", size=[0.05, 0.05, 0.06], position=[x, y, 0.03],
                        color=c)
             for k, (x, y, c) in enumerate([(0.45, -0.12, [0.9, 0.2, 0.2, 1]), (0.55, 0.1, [0.2, 0.8, 0.2, 1]),
                                            (0.7, -0.02, [0.2, 0.3, 0.9, 1])])]
    try:
        robot.load_scene(SceneSpec("three_boxes", TableSpec(), BinSpec(), boxes))
        cap = registry.create("sensor", KinectConfig(), BuildContext(seed=0)).capture(robot)
    finally:
        robot.close()
    record = write_capture(cap, out)
    (out / "extrinsics.txt").write_text("\n".join(" ".join(repr(v) for v in row) for row in record["extrinsics"]["matrix"]))
    mm = cv2.imread(str(out / "depth.png"), cv2.IMREAD_UNCHANGED)
    depth = np.where(mm > 0, mm * 0.001, np.nan)
    xyz = depth_to_points(depth, cap.intrinsics)
    cam = PointCloud(xyz, "camera", cap.rgb.reshape(-1, 3), shape=depth.shape)
    none = np.full(len(xyz), -1)
    write_labelled_pcd(out / "organized.pcd", cam, none, np.zeros(len(xyz), bool))
    write_labelled_pcd(out / "organized_mm.pcd", PointCloud(xyz * 1000.0, "camera", cam.rgb, shape=depth.shape),
                       none, np.zeros(len(xyz), bool))
    return out


def _objects(run_dir):
    record = json.loads((run_dir / "perception.json").read_text())
    return record, sorted((o["num_points"], tuple(np.round(o["centroid"], 3))) for o in record["objects"])


def test_rgbd_pair_gives_the_objects_of_the_equivalent_organized_pcd(capture_dir, tmp_path, tcf_cli) -> None:
    d = capture_dir
    pair = tcf_cli("tcf-perceive", f"input.color={d / 'rgb.png'}", f"input.depth={d / 'depth.png'}",
                   f"input.intrinsics={d / 'capture.json'}", f"input.extrinsics={d / 'extrinsics.txt'}",
                   f"output_dir={tmp_path / 'pair'}")
    assert pair.returncode == 0, pair.stderr
    pcd = tcf_cli("tcf-perceive", f"input={d / 'organized.pcd'}", "input.frame=camera",
                  f"input.extrinsics={d / 'extrinsics.txt'}", f"output_dir={tmp_path / 'pcd'}")
    assert pcd.returncode == 0, pcd.stderr
    rec_pair, objs_pair = _objects(tmp_path / "pair")
    rec_pcd, objs_pcd = _objects(tmp_path / "pcd")
    assert rec_pair["input"]["depth_scale"] == 0.001 and rec_pair["input"]["frame"] == "camera"
    assert len(objs_pair) == 3 and objs_pair == objs_pcd
    labels_pair, labels_pcd = np.load(tmp_path / "pair" / "labels.npy"), np.load(tmp_path / "pcd" / "labels.npy")
    assert labels_pair.shape == (480 * 640,) and (labels_pair == labels_pcd).mean() > 0.999
    overlay = cv2.imread(str(tmp_path / "pair" / "overlay.png"))
    assert overlay.shape == (480, 640, 3)
    rgb = cv2.imread(str(d / "rgb.png"))
    obj = labels_pair.reshape(480, 640) > 0
    assert np.abs(overlay[obj].astype(int) - rgb[obj]).mean() > 20  # the segments are tinted
    assert pair.result["warnings"] == []


def test_millimetre_cloud_needs_and_takes_input_scale(capture_dir, tmp_path, tcf_cli) -> None:
    d = capture_dir
    bad = tcf_cli("tcf-perceive", f"input={d / 'organized_mm.pcd'}", "input.frame=camera", f"output_dir={tmp_path / 'a'}")
    assert bad.returncode != 0 and "looks like millimetres" in bad.stderr
    ok = tcf_cli("tcf-perceive", f"input={d / 'organized_mm.pcd'}", "input.frame=camera", "input.scale=0.001",
                 f"input.extrinsics={d / 'extrinsics.txt'}", f"output_dir={tmp_path / 'b'}")
    assert ok.returncode == 0, ok.stderr
    record, objs = _objects(tmp_path / "b")
    assert record["input"]["scale"] == 0.001 and len(objs) == 3
    # the plane is given in the input (camera) frame, in metres: the Kinect is 0.725 m above the table
    assert record["plane"]["frame"] == "camera" and 0.6 < record["plane"]["coefficients"][3] < 0.75


def test_crop_keeps_the_objects_inside_the_box(capture_dir, tmp_path, tcf_cli) -> None:
    """A world-frame box over the table's x >= 0.5 half: the box at x = 0.45 is cut away, the other two stay."""
    out = tcf_cli("tcf-perceive", f"input={capture_dir / 'cloud.ply'}", "input.crop=[0.5,-0.6,-0.1,1.2,0.6,0.5]",
                  f"output_dir={tmp_path}")
    assert out.returncode == 0, out.stderr
    record, objs = _objects(tmp_path)
    assert len(objs) == 2 and all(c[0] > 0.5 for _, c in objs)
    labels = np.load(tmp_path / "labels.npy")
    import open3d as o3d

    xyz = np.asarray(o3d.io.read_point_cloud(str(capture_dir / "cloud.ply"), remove_nan_points=False).points)
    with np.errstate(invalid="ignore"):
        outside = xyz[:, 0] < 0.5
    assert labels.shape == (len(xyz),) and (labels[outside] == -1).all()


@pytest.mark.parametrize(
    "case, args, words",
    [
        ("missing-intrinsics", ["input.depth={d}/depth.png"], ["comes without intrinsics", "input.intrinsics=FILE"]),
        ("size-mismatch", ["input.depth={d}/depth.png", "input.color={d}/small.png", "input.intrinsics={d}/capture.json"],
         ["is 320x240 and the depth image", "640x480", "register the depth"]),
        ("unknown-depth-format", ["input.depth={d}/depth.jp2", "input.intrinsics={d}/capture.json"],
         ["unknown depth image format .jp2", ".png, .tif, .tiff, .npy, .exr"]),
        ("crop-leaves-nothing", ["input={d}/cloud.ply", "input.crop=[5,5,5,6,6,6]"],
         ["input.crop=[5.0, 5.0, 5.0, 6.0, 6.0, 6.0] leaves no point", "widen the box"]),
    ],
)
def test_bad_input_is_one_line_and_a_nonzero_exit(capture_dir, tmp_path, tcf_cli, case, args, words) -> None:
    d = capture_dir
    if not (d / "small.png").exists():
        cv2.imwrite(str(d / "small.png"), np.zeros((240, 320, 3), np.uint8))
        (d / "depth.jp2").write_bytes((d / "depth.png").read_bytes())
    out = tcf_cli("tcf-perceive", *[a.format(d=d) for a in args], f"output_dir={tmp_path}")
    assert out.returncode == 2, out.stderr
    lines = [line for line in out.stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("tcf-perceive: error:")]
    assert len(errors) == 1 and "Traceback" not in out.stderr, out.stderr
    for word in words:
        assert word in errors[0], (word, errors[0])


def test_perceive_then_plan(capture_dir, tmp_path, tcf_cli) -> None:
    perceived = tcf_cli("tcf-perceive", f"input={capture_dir / 'cloud.ply'}", f"output_dir={tmp_path / 'p'}")
    assert perceived.returncode == 0, perceived.stderr
    state = json.loads((tmp_path / "p" / "state.json").read_text())
    assert state["objects"] == ["o0", "o1", "o2"]
    planned = tcf_cli("tcf-plan", f"state={tmp_path / 'p' / 'state.json'}", f"hydra.run.dir={tmp_path / 'plan'}")
    assert planned.returncode == 0, planned.stderr
    assert planned.result["status"] == "solved" and len(planned.result["plan"]) == 3
    assert all(step.startswith("(grasp") for step in planned.result["plan"])  # three free boxes: three grasps
