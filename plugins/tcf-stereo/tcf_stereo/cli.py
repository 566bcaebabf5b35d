"""``tcf-calibrate``: calibrate the configured stereo rig and write its calibration files.

``tcf-calibrate [sensor.KEY=VALUE ...] [output_dir=DIR] [save_views=true]`` renders
``sensor.chessboard.views`` chessboard view pairs of the rig ``sensor=stereo`` describes (see
:mod:`tcf_stereo.calibration`), runs ``cv2.calibrateCamera`` per camera and
``cv2.stereoCalibrate``, and writes to ``output_dir`` (default: the Hydra run directory):

- ``intrinsics.yaml``, ``extrinsics.yaml``: OpenCV FileStorage (M1 D1 M2 D2; R T R1 R2 P1 P2 Q),
  what ``tcf sensor=stereo sensor.calibration=DIR`` loads;
- ``calibration.json``: reprojection errors and the errors against the true rig (focal length,
  principal point, baseline, rotation);
- ``views/view_NN_{1,2}.png`` with ``save_views=true``.

The last stdout line is a JSON object with the key figures and the run directory; errors are one
line ``tcf-calibrate: error: ... (fix: ...)`` with a non-zero exit, as every tcf command.
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig

from tcf.app import emit_result, hydra_app, run_dir_of_job

log = logging.getLogger("tcf")
CONFIG_NAME = "tcf_calibrate"
#: ``tcf-calibrate --help`` (tcf.cli.help fills in the groups from the registry).
HELP = """\
tcf-calibrate: calibrate the simulated stereo rig of sensor=stereo (tcf-stereo). It renders
sensor.chessboard.views chessboard view pairs, runs cv2.calibrateCamera per camera and
cv2.stereoCalibrate, and writes intrinsics.yaml and extrinsics.yaml (OpenCV FileStorage, what
`tcf sensor=stereo sensor.calibration=DIR` loads) and calibration.json (reprojection errors and
the errors against the true rig); the last stdout line is a JSON summary.

Usage: tcf-calibrate [output_dir=DIR] [save_views=true] [sensor.KEY=VALUE ...]

Keys: the rig's, as in `tcf sensor=stereo` (sensor.baseline=0.13 m, sensor.arrangement=vertical|
horizontal, sensor.width=640, sensor.fov_deg=58.5) and the board's (sensor.chessboard.views=15,
sensor.chessboard.square_size=0.03 m, sensor.chessboard.seed=0: the views' poses and noise).

Examples:
  tcf-calibrate output_dir=calib                          # the default rig, into calib/
  tcf-calibrate sensor.baseline=0.10 sensor.chessboard.views=12 save_views=true
  tcf sensor=stereo sensor.calibration=calib              # an episode with that calibration
  tcf-calibrate --cfg job                                 # every key of the rig and the board

More: `tcf-calibrate --version` prints the versions; plugins/tcf-stereo/README.md."""


@dataclass
class CalibrateAppConfig:
    """``tcf-calibrate``'s config: the stereo sensor's (group ``sensor``) plus where to write."""

    defaults: List[Any] = field(
        default_factory=lambda: [
            "_self_",
            {"sensor": "stereo"},
            {"override hydra/job_logging": "tcf"},
            {"override hydra/hydra_logging": "tcf"},
        ]
    )
    seed: int = 0  # unused by the calibration (its views are seeded by sensor.chessboard.seed)
    sensor: Any = None
    output_dir: Optional[str] = None  # write here instead of the Hydra run directory
    save_views: bool = False  # also write the chessboard view pairs as PNG into <output_dir>/views
    # Hydra's settings of this command: its log file is tcf-calibrate.log; its --help.
    hydra: Any = field(default_factory=lambda: {"job": {"name": "tcf-calibrate"}, "help": {"template": HELP}})


ConfigStore.instance().store(name=CONFIG_NAME, node=CalibrateAppConfig)


def calibrate_task(cfg: DictConfig) -> dict:
    """Calibrate the configured rig, write and re-read its files, print the summary."""
    from tcf.errors import ConfigError
    from tcf.registry import to_dataclass
    from tcf_stereo.calibration import calibrate, load, save
    from tcf_stereo.config import StereoConfig

    name = cfg.sensor.get("name") if cfg.sensor is not None else None
    if name != "stereo":
        raise ConfigError(f"tcf-calibrate calibrates the stereo sensor, not sensor={name}", "use sensor=stereo")
    sensor_cfg: StereoConfig = to_dataclass(cfg.sensor, StereoConfig)
    run_dir = Path(cfg.output_dir).expanduser() if cfg.output_dir else run_dir_of_job()
    run_dir.mkdir(parents=True, exist_ok=True)
    calib, report = calibrate(sensor_cfg, save_views=run_dir / "views" if cfg.save_views else None)
    calib.source = str(run_dir)
    paths = save(calib, run_dir)
    load(run_dir, (sensor_cfg.width, sensor_cfg.height))  # what the sensor will do: must not fail
    record = {"rig": calib.rig, "image_size": list(calib.image_size), "report": report.to_dict(),
              "files": [str(p) for p in paths]}
    (run_dir / "calibration.json").write_text(json.dumps(record, indent=2) + "\n")
    log.info(
        "calibrated from %d view pairs: rms %.3f/%.3f/%.3f px, focal error %.3f%%, baseline %.2f mm (error %.3f mm), "
        "rotation error %.3f deg; wrote %s",
        report.views, report.rms1, report.rms2, report.rms_stereo, 100 * report.focal_rel_error,
        1000 * report.baseline, 1000 * report.baseline_error, report.rotation_error_deg, run_dir,
    )
    summary = {
        "command": "tcf-calibrate",
        "views": report.views,
        "rms_px": round(report.rms_stereo, 4),
        "focal_rel_error": round(report.focal_rel_error, 6),
        "principal_point_error_px": round(report.principal_point_error_px, 3),
        "baseline_m": round(report.baseline, 6),
        "baseline_error_mm": round(1000 * report.baseline_error, 4),
        "rotation_error_deg": round(report.rotation_error_deg, 4),
        "seconds": round(report.seconds, 3),
        "files": [str(p.resolve()) for p in paths],
        "run_dir": str(run_dir.resolve()),
    }
    emit_result(summary)
    return summary


main = hydra_app(calibrate_task, config_name=CONFIG_NAME, prog="tcf-calibrate")


if __name__ == "__main__":
    main()
