"""Figures of the stereo sensor for its README: calibration errors and time per frame.

    .venv/bin/python plugins/tcf-stereo/benchmarks/bench_stereo.py [--frames 5]

Calibrates the default rig (and prints the errors against the true rig), then captures the sensor
contract's two-box scene on the PyBullet backend ``--frames`` times per matcher and downscale and
prints the median seconds per stage (render = the two cameras, imaging = highlights + noise,
rectify, match, cloud = reprojection + world transform, truth = the ground-truth render), the
valid-pixel share, the median |depth - true depth| over the valid pixels and the share of pixels
with a depth where the renderer hit nothing (false matches on the backdrop). Last line: JSON.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from tcf.registry import BuildContext, discover
from tcf.testing.sensor_contract import default_contract_scene
from tcf_stereo.calibration import calibrate
from tcf_stereo.config import StereoConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=5)
    args = parser.parse_args()
    _, report = calibrate(StereoConfig())
    cal = report.to_dict()
    print(f"calibration: {cal['views']} views, rms {cal['rms_stereo']:.3f} px, focal error "
          f"{100 * cal['focal_rel_error']:.3f}%, principal point {cal['principal_point_error_px']:.2f} px, "
          f"baseline error {1000 * cal['baseline_error']:.3f} mm, rotation error {cal['rotation_error_deg']:.3f} deg, "
          f"{cal['seconds']:.1f} s")
    registry = discover()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    robot.load_scene(default_contract_scene())
    rows = []
    try:
        for matcher in ("bm", "sgbm"):
            for downscale in (1, 2):
                sensor = registry.create("sensor", StereoConfig(matcher=matcher, downscale=downscale), BuildContext(seed=0))
                sensor.capture(robot)  # warm-up
                stages: dict[str, list[float]] = {}
                valid, err, spurious = [], [], []
                for _ in range(args.frames):
                    t0 = time.perf_counter()
                    cap = sensor.capture(robot)
                    stages.setdefault("total", []).append(time.perf_counter() - t0)
                    for k, v in cap.timings.items():
                        stages.setdefault(k, []).append(v)
                    ok = np.isfinite(cap.depth)
                    valid.append(float(ok.mean()))
                    err.append(float(np.nanmedian(np.abs(cap.depth[ok] - cap.truth.depth[ok]))))
                    spurious.append(float((ok & ~np.isfinite(cap.truth.depth)).mean()))
                row = {"matcher": matcher, "downscale": downscale, "shape": list(cap.depth.shape),
                       **{k: round(float(np.median(v)), 4) for k, v in stages.items()},
                       "valid": round(float(np.median(valid)), 3), "median_abs_error_mm": round(1000 * float(np.median(err)), 2),
                       "spurious": round(float(np.median(spurious)), 4)}
                rows.append(row)
                print(row)
    finally:
        robot.close()
    print(json.dumps({"calibration": cal, "frames": rows}))


if __name__ == "__main__":
    main()
