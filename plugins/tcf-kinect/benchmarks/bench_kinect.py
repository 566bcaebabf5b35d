"""Benchmark of the simulated Kinect: seconds per stage of a 640x480 capture.

Usage: ``python plugins/tcf-kinect/benchmarks/bench_kinect.py [--robot pybullet] [--frames 20]``.
Renders the sensor contract's scene through the robot backend and times, per frame, the
render, the material effects (tcf_kinect.materials; extra renders for transparent bodies),
the noise model (tcf_kinect.noise.apply_kinect_noise) and the back-projection to
``world``. The last line of stdout is one JSON object with the medians (ms).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from tcf.registry import BuildContext, discover
from tcf.testing.sensor_contract import default_contract_scene
from tcf_kinect.config import KinectConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="pybullet", help="robot backend that renders (default: pybullet)")
    parser.add_argument("--frames", type=int, default=20, help="captures to time (default: 20)")
    args = parser.parse_args()

    registry = discover()
    spec = registry.get("robot", args.robot)
    robot = registry.create("robot", spec.config(), BuildContext(seed=0))
    robot.load_scene(default_contract_scene())
    sensor = registry.create("sensor", KinectConfig(), BuildContext(seed=0))
    sensor.capture(robot)  # warm-up (first-call allocations)

    stages: dict[str, list[float]] = {"render": [], "materials": [], "noise": [], "cloud": []}
    frame = robot.render(sensor.camera)
    noise_only = []
    for _ in range(args.frames):
        capture = sensor.capture(robot)
        for key in stages:
            stages[key].append(capture.timings[key])
        t0 = time.perf_counter()
        sensor.measure(frame)
        noise_only.append(time.perf_counter() - t0)
    robot.close()

    result = {k: round(statistics.median(v) * 1e3, 2) for k, v in stages.items()}
    result["noise_min"] = round(min(noise_only) * 1e3, 2)
    result["frames"] = args.frames
    result["valid_fraction"] = round(float(np.isfinite(capture.depth).mean()), 3)
    result["unit"] = "ms"
    for k, v in result.items():
        print(f"{k:>15}: {v}")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
