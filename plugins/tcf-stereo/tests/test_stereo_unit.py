"""The stereo sensor without an engine: registration, config, calibration accuracy against the true
rig, the calibration files and their errors, the reprojection's conventions, the camera model."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tcf.camera import CameraSpec, RenderedFrame
from tcf.errors import ConfigError, InputFileError
from tcf.interfaces.sensor import DepthSensor
from tcf.pose import Pose
from tcf.registry import BuildContext, discover
from tcf_stereo import calibration as C
from tcf_stereo.config import StereoConfig
from tcf_stereo.imaging import expose, specular_highlight
from tcf_stereo.rig import true_rig
from tcf_stereo.sensor import StereoSensor, create

pytestmark = pytest.mark.stereo


# --- registration and config ------------------------------------------------------------------
def test_entry_point_registers_the_stereo_sensor() -> None:
    registry = discover()
    assert not [b for b in registry.broken if b.plugin == "stereo"], registry.broken
    spec = registry.get("sensor", "stereo")
    assert spec.factory == "tcf_stereo.sensor:create"
    assert spec.config is StereoConfig
    assert spec.distribution == "tcf-stereo"
    assert registry.missing_imports(spec) == []
    # The interface tcf-bench bench=sensors uses: a mapping with the matcher.
    for matcher in ("bm", "sgbm"):
        sensor = registry.create("sensor", {"name": "stereo", "matcher": matcher}, BuildContext(seed=1))
        assert isinstance(sensor, StereoSensor) and isinstance(sensor, DepthSensor)
        assert sensor.config.matcher == matcher and sensor.calibration.source == "bundled"
    with pytest.raises(ConfigError):
        registry.create("sensor", {"name": "stereo", "matchr": "bm"}, BuildContext(seed=1))


def test_plugin_module_imports_nothing_heavy() -> None:
    code = (
        "import sys, tcf_stereo.plugin; "
        "bad = [m for m in ('tcf_stereo.sensor', 'tcf_stereo.calibration', 'cv2', 'pybullet', 'open3d') "
        "if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr


def test_config_is_a_structured_config() -> None:
    from omegaconf import OmegaConf

    node = OmegaConf.structured(StereoConfig)
    assert node.name == "stereo" and node.baseline == 0.13 and node.arrangement == "vertical"
    merged = OmegaConf.to_object(OmegaConf.merge(node, {"matcher": "bm", "chessboard": {"views": 12}}))
    assert merged.matcher == "bm" and merged.chessboard.views == 12


@pytest.mark.parametrize(
    "change",
    [{"matcher": "census"}, {"baseline": 0.0}, {"arrangement": "diagonal"}, {"min_range": 2.0},
     {"block_size": 4}, {"downscale": 0}, {"principal_point": [1000.0, 10.0]}, {"disparity_median": 7}],
)
def test_impossible_config_is_a_config_error(change: dict) -> None:
    with pytest.raises(ConfigError):
        create(dataclasses.replace(StereoConfig(), **change), BuildContext())


def test_the_rig_is_the_kinects_view_with_the_thesis_baseline() -> None:
    cfg = StereoConfig()
    rig = true_rig(cfg)
    # The first camera at the Kinect's mount pose (tcf-kinect defaults), the second 13 cm above it.
    np.testing.assert_allclose(rig.pose1.translation, [0.9014760, -0.0594, 0.725172])
    up_in_world = -rig.pose1.rotation[:, 1]
    np.testing.assert_allclose(rig.pose2.translation - rig.pose1.translation, 0.13 * up_in_world, atol=1e-12)
    np.testing.assert_allclose(rig.T, [0.0, 0.13, 0.0])  # OpenCV's X2 = R X1 + T, thesis T ~ (0, 12.99, 0) cm
    k = rig.intrinsics
    assert k.fx == pytest.approx(571.4, abs=0.1) and (k.cx, k.cy) == (319.5, 239.5)


# --- calibration -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "change",
    [pytest.param({}, id="default-vertical-13cm"),
     pytest.param({"arrangement": "horizontal", "baseline": 0.1, "principal_point": None}, id="horizontal-10cm")],
)
def test_calibration_recovers_the_true_rig(change: dict) -> None:
    """Thesis targets: the focal length within 1%, the baseline within 1 mm (>= 10 views)."""
    cfg = dataclasses.replace(StereoConfig(), **change)
    calib, report = C.calibrate(cfg)
    assert report.views >= 10
    assert report.rms1 < 0.2 and report.rms2 < 0.2 and report.rms_stereo < 0.2  # px
    assert report.focal_rel_error < 0.01, report
    assert report.baseline_error < 0.001, report
    assert report.translation_error < 0.002 and report.rotation_error_deg < 0.25, report
    assert report.principal_point_error_px < 3.0, report
    assert calib.vertical == (cfg.arrangement == "vertical")


def test_bundled_calibration_is_the_default_rigs() -> None:
    cfg = StereoConfig()
    calib = C.load(C.BUNDLED_DIR)
    assert calib.rig == C.rig_fingerprint(cfg) and calib.image_size == (cfg.width, cfg.height)
    report = C.compare(calib, true_rig(cfg), 0, 0.0, 0.0, 0.0, 0.0)
    assert report.focal_rel_error < 0.01 and report.baseline_error < 0.001, report
    # Another rig (another baseline) is calibrated in-process instead of using the bundled files.
    other = create(dataclasses.replace(cfg, baseline=0.1), BuildContext())
    assert other.calibration.source == "in-process" and abs(other.calibration.baseline - 0.1) < 0.001


def test_files_round_trip_and_load_into_the_sensor(tmp_path: Path) -> None:
    calib = C.load(C.BUNDLED_DIR)
    paths = C.save(calib, tmp_path)
    assert [p.name for p in paths] == ["intrinsics.yaml", "extrinsics.yaml"]
    again = C.load(tmp_path, (640, 640))
    for key in ("M1", "D1", "M2", "D2", "R", "T", "R1", "R2", "P1", "P2", "Q"):
        np.testing.assert_allclose(getattr(again, key), getattr(calib, key), rtol=1e-12, atol=1e-12)
    sensor = create(StereoConfig(calibration=str(tmp_path)), BuildContext())
    assert sensor.calibration.source == str(tmp_path)
    # A real rig's files need only M1 D1 M2 D2 (intrinsics) and R T (extrinsics): the
    # rectification is recomputed, the image size comes from the sensor's config.
    import cv2

    fs = cv2.FileStorage(str(tmp_path / "intrinsics.yaml"), cv2.FILE_STORAGE_WRITE)
    for key in ("M1", "D1", "M2", "D2"):
        fs.write(key, np.asarray(getattr(calib, key)))
    fs.release()
    fs = cv2.FileStorage(str(tmp_path / "extrinsics.yaml"), cv2.FILE_STORAGE_WRITE)
    fs.write("R", calib.R)
    fs.write("T", calib.T.reshape(3, 1))
    fs.release()
    minimal = C.load(tmp_path, (640, 640))
    np.testing.assert_allclose(minimal.P1, calib.P1, atol=1e-6)


def _bad_calibration(tmp_path: Path, case: str) -> Path:
    folder = tmp_path / case
    if case == "no-folder":
        return folder
    C.save(C.load(C.BUNDLED_DIR), folder)
    intr, extr = folder / "intrinsics.yaml", folder / "extrinsics.yaml"
    if case == "no-extrinsics":
        extr.unlink()
    elif case == "garbage":
        intr.write_text("M1: [unclosed\n")
    elif case == "missing-key":
        extr.write_text(extr.read_text().replace("R:", "Rx:", 1))
    elif case == "not-a-matrix":
        intr.write_text(intr.read_text().replace("M2: !!opencv-matrix", "M2: 3\nM2x: !!opencv-matrix", 1))
    return folder


@pytest.mark.parametrize("case", ["no-folder", "no-extrinsics", "garbage", "missing-key", "not-a-matrix"])
def test_bad_calibration_files_are_input_errors_naming_the_file(tmp_path: Path, case: str) -> None:
    folder = _bad_calibration(tmp_path, case)
    with pytest.raises(InputFileError) as info:
        create(StereoConfig(calibration=str(folder)), BuildContext())
    text = info.value.one_line()
    assert str(folder) in text and "tcf-calibrate" in text and "fix:" in text, text


def test_calibration_for_another_image_size_is_an_error(tmp_path: Path) -> None:
    C.save(C.load(C.BUNDLED_DIR), tmp_path)
    with pytest.raises(InputFileError, match="640x640"):
        create(StereoConfig(calibration=str(tmp_path), width=800), BuildContext())


# --- conventions: disparity -> depth ----------------------------------------------------------------
@pytest.mark.parametrize("arrangement, downscale", [("vertical", 1), ("vertical", 2), ("horizontal", 1)])
def test_reprojection_gives_positive_depth_f_b_over_d(arrangement: str, downscale: int) -> None:
    """With the true rig's own calibration (no estimation error), a disparity map d gives z = f b / d
    on every pixel's ray, whichever the arrangement and the downscale."""
    cfg = StereoConfig(arrangement=arrangement, downscale=downscale, principal_point=None)
    rig = true_rig(cfg)
    k = rig.intrinsics
    m = k.matrix
    d0 = np.zeros(5)
    size = (k.width, k.height)
    R1, R2, P1, P2, Q = C.rectify(m, d0, m, d0, rig.R, rig.T, size, 0.0)
    calib = C.StereoCalibration(m, d0, m, d0, rig.R, rig.T, R1, R2, P1, P2, Q, size, {}, "truth")
    sensor = StereoSensor(cfg, np.random.default_rng(0), calib)
    out = sensor.intrinsics
    fb = out.fx * cfg.baseline
    disp = np.full((out.height, out.width), fb / 0.8, np.float32)
    disp[:5] = np.nan
    pts = sensor.reproject(disp)
    assert np.isnan(pts[:5]).all()
    np.testing.assert_allclose(pts[5:, :, 2], 0.8, rtol=1e-5)
    v, u = np.mgrid[5 : out.height, 0 : out.width]
    np.testing.assert_allclose(out.fx * pts[5:, :, 0] / pts[5:, :, 2] + out.cx, u, atol=1e-3)
    np.testing.assert_allclose(out.fy * pts[5:, :, 1] / pts[5:, :, 2] + out.cy, v, atol=1e-3)


# --- the camera model ----------------------------------------------------------------------------
def _plane_frame(material: str) -> RenderedFrame:
    """A camera 1 m above a horizontal plane (world z = 0), looking straight down."""
    from tcf_stereo.rig import square_intrinsics

    k = square_intrinsics(160, 120, 60.0)
    pose = Pose.look_at([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], child="cam")
    camera = CameraSpec(k, pose, name="cam")
    depth = np.ones((k.height, k.width), np.float32)
    seg = np.zeros((k.height, k.width), np.int32)
    rgb = np.full((k.height, k.width, 3), 120, np.uint8)
    return RenderedFrame(rgb, depth, seg, {0: "o0"}, camera, {0: material})


def test_specular_highlight_saturates_only_specular_bodies() -> None:
    light = np.array([0.1, 0.0, 1.0])  # its mirror image about the plane is seen near the image centre
    shiny = specular_highlight(_plane_frame("specular"), light, shininess=40.0)
    assert shiny.max() > 0.95 and shiny.min() < 1e-3  # a localized highlight
    img = expose(_plane_frame("specular").rgb, shiny, 1.0, 1.5, 0.0, None)
    assert (img == 255).any() and (img == 120).any()
    assert not specular_highlight(_plane_frame("diffuse"), light, shininess=40.0).any()


def test_image_noise_is_seeded() -> None:
    rgb = np.full((50, 60, 3), 100, np.uint8)
    a = expose(rgb, None, 1.0, 0.0, 2.0, np.random.default_rng(3))
    b = expose(rgb, None, 1.0, 0.0, 2.0, np.random.default_rng(3))
    c = expose(rgb, None, 1.0, 0.0, 2.0, np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert abs(float(a.std()) - 2.0) < 0.2
    assert (expose(rgb, None, 3.0, 0.0, 0.0, None) == 255).all()  # gain saturates
