"""The commands: tcf-calibrate writes calibration files the sensor loads; a bad calibration is one
error line naming the file and the fix; a short episode with sensor=stereo clears a table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tcf_stereo import calibration as C

pytestmark = pytest.mark.stereo


def test_tcf_calibrate_writes_files_that_load(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    out_dir = tmp_path / "rig"
    out = tcf_cli("tcf-calibrate", f"output_dir={out_dir}", "sensor.chessboard.views=12", "save_views=true",
                  f"hydra.run.dir={tmp_path / 'hydra'}", timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    result = out.result
    assert result["command"] == "tcf-calibrate" and result["run_dir"] == str(out_dir.resolve())
    assert result["views"] == 12 and result["focal_rel_error"] < 0.01 and result["baseline_error_mm"] < 1.0
    assert sorted(Path(f).name for f in result["files"]) == ["extrinsics.yaml", "intrinsics.yaml"]
    assert len(list((out_dir / "views").glob("view_*_1.png"))) == 12
    report = json.loads((out_dir / "calibration.json").read_text())["report"]
    assert report["baseline_error"] < 0.001
    calib = C.load(out_dir, (640, 640))
    assert abs(calib.baseline - 0.13) < 0.001
    # The sensor loads them (through the registry, as tcf sensor=stereo sensor.calibration=DIR does).
    from tcf.registry import BuildContext, discover

    sensor = discover().create("sensor", {"name": "stereo", "calibration": str(out_dir)}, BuildContext())
    assert sensor.calibration.source == str(out_dir)


def test_tcf_calibrate_rejects_other_sensors(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    out = tcf_cli("tcf-calibrate", "sensor=kinect", f"output_dir={tmp_path}", timeout=120)
    assert out.returncode != 0
    assert out.stderr.strip().splitlines()[-1].startswith("tcf-calibrate: error: ") and "sensor=stereo" in out.stderr


def test_bad_calibration_file_is_one_error_line(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    C.save(C.load(C.BUNDLED_DIR), tmp_path)
    (tmp_path / "extrinsics.yaml").write_text("R: [not, a, matrix\n")
    out = tcf_cli("tcf-perceive", "sensor=stereo", f"sensor.calibration={tmp_path}",
                  f"output_dir={tmp_path / 'out'}", timeout=120)
    assert out.returncode != 0
    line = out.stderr.strip().splitlines()[-1]
    assert line.startswith("tcf-perceive: error: stereo calibration file ")
    assert str(tmp_path / "extrinsics.yaml") in line and "tcf-calibrate" in line, line


# Two boxes apart on the thesis table: each one is grasped into the bin.
TWO_BOXES = """\
name: stereo_two_boxes
generator: fixed
objects:
  - name: red_box
    shape: box
    size: [0.05, 0.05, 0.06]
    position: [0.50, -0.12, 0.03]
    color: [0.85, 0.15, 0.15, 1.0]
    mass: 0.1
  - name: green_box
    shape: box
    size: [0.08, 0.045, 0.05]
    position: [0.58, 0.12, 0.025]
    rpy: [0.0, 0.0, 0.5]
    color: [0.15, 0.7, 0.2, 1.0]
    mass: 0.15
"""


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.render
@pytest.mark.segmenters
def test_two_object_episode_with_stereo_clears_the_table(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
    scene = tmp_path / "two_boxes.yaml"
    scene.write_text(TWO_BOXES)
    run_dir = tmp_path / "run"
    out = tcf_cli("tcf", "sensor=stereo", f"scene.file={scene}", "planner=native", "loop.max_iterations=6",
                  f"hydra.run.dir={run_dir}", timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.result["sensor"] == "stereo"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["cleared"] is True, summary
    assert summary["objects_removed"] == 2 and not summary["objects_left"], summary
