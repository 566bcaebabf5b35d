"""Segmentation quality and speed of the ``euclidean`` and ``lccp`` segmenters on simulated clutter.

For each seed, the clutter scene :func:`tcf_segmenters.quality.quality_scene` (6-10
objects, touching pairs and stacks) is loaded into the PyBullet backend and captured by the
simulated Kinect (noise seed = scene seed). The tabletop points are the finite points the
renderer labels as objects (what the perception pipeline's prism would give, without the
table fringe); the table is the plane z = 0 of ``world``. Every segmenter gets the same
points. Scored: per object with at least 30 visible points, the IoU of its best segment;
the acceptance criterion is IoU >= 0.5 for at least 90% of the objects.

With ``--pipeline`` the points come from the perception pipeline instead
(:func:`tcf.perception.pipeline.perceive`: RANSAC table, prism, outlier filter), and the
segmenters' ids are scored over the points the pipeline handed them.

Prints one line per scene and segmenter, a summary, and as the last line a JSON object.

    .venv/bin/python plugins/tcf-segmenters/benchmarks/segmentation_quality.py [--scenes 20] [--first 0]
        [--repeat 3] [--pipeline] [--lccp key=value ...] [--euclidean key=value ...]
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from tcf.evaluation.segmentation import object_ious, tabletop_from_capture
from tcf.plane import Plane
from tcf.registry import BuildContext, discover
from tcf_segmenters.config import EuclideanConfig, LccpConfig
from tcf_segmenters.quality import quality_scene

CRITERION_IOU = 0.5
CRITERION_FRACTION = 0.9


def _overrides(pairs: list[str]) -> dict[str, object]:
    out: dict[str, object] = {}
    for pair in pairs:
        key, _, value = pair.partition("=")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def _pipeline_points(capture, top, seed: int):  # type: ignore[no-untyped-def]
    """The points the perception pipeline hands its segmenter, their ground truth and its table plane."""
    from tcf.perception.pipeline import perceive

    class _Keep:  # a segmenter that records its input and splits nothing
        def segment(self, cloud, table):  # type: ignore[no-untyped-def]
            self.cloud, self.table = cloud, table
            return np.zeros(len(cloud), np.int32)

    keep = _Keep()
    result = perceive(capture.cloud, keep, seed=seed)  # type: ignore[arg-type]
    truth = np.full(len(capture.cloud), -1, dtype=np.int64)
    truth[top.pixels] = top.truth
    return keep.cloud, truth[result.segment_indices], keep.table


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=20, help="number of scenes (seeds first..first+N-1)")
    parser.add_argument("--first", type=int, default=0, help="first scene seed")
    parser.add_argument("--repeat", type=int, default=3, help="timing repeats per frame (the minimum is kept)")
    parser.add_argument("--pipeline", action="store_true", help="take the points from tcf.perception.perceive")
    parser.add_argument("--lccp", nargs="*", default=[], metavar="KEY=VALUE", help="LccpConfig overrides")
    parser.add_argument("--euclidean", nargs="*", default=[], metavar="KEY=VALUE", help="EuclideanConfig overrides")
    args = parser.parse_args(argv)

    from tcf_kinect.config import KinectConfig
    from tcf_pybullet.config import PybulletConfig

    registry = discover()
    configs = {
        "euclidean": EuclideanConfig(**_overrides(args.euclidean)),  # type: ignore[arg-type]
        "lccp": LccpConfig(**_overrides(args.lccp)),  # type: ignore[arg-type]
    }
    segmenters = {name: registry.create("segmenter", cfg) for name, cfg in configs.items()}
    table = Plane([0.0, 0.0, 1.0, 0.0], "world")
    robot = registry.create("robot", PybulletConfig(), BuildContext(seed=0))
    ious: dict[str, list[float]] = {name: [] for name in segmenters}
    times: dict[str, list[float]] = {name: [] for name in segmenters}
    points: list[int] = []
    scenes = []
    try:
        for seed in range(args.first, args.first + args.scenes):
            scene = quality_scene(seed)
            robot.load_scene(scene)
            sensor = registry.create("sensor", KinectConfig(), BuildContext(seed=seed))
            capture = sensor.capture(robot)
            top = tabletop_from_capture(capture)
            cloud, truth, plane = top.cloud, top.truth, table
            if args.pipeline:
                cloud, truth, plane = _pipeline_points(capture, top, seed)
            points.append(len(truth))
            row = {"seed": seed, "objects": len(scene.objects), "points": len(truth)}
            for name, seg in segmenters.items():
                best = np.inf
                for _ in range(max(1, args.repeat)):
                    t0 = time.perf_counter()
                    labels = seg.segment(cloud, plane)
                    best = min(best, time.perf_counter() - t0)
                scores = object_ious(labels, truth)
                values = [s.iou for s in scores]
                ious[name] += values
                times[name].append(best)
                passed = sum(v >= CRITERION_IOU for v in values)
                row[name] = {"segments": int(labels.max() + 1), "pass": passed, "scored": len(values),
                             "mean_iou": float(np.mean(values)) if values else float("nan"), "ms": 1000 * best}
                print(f"scene {seed:3d}  {name:9s} objects {len(values):2d}  segments {labels.max() + 1:3d}  "
                      f"IoU>=0.5 {passed:2d}/{len(values):2d}  mean IoU {row[name]['mean_iou']:.3f}  "
                      f"{1000 * best:6.1f} ms  ({len(truth)} points)")
            scenes.append(row)
    finally:
        robot.close()

    summary: dict[str, object] = {
        "scenes": args.scenes,
        "first_seed": args.first,
        "points": "pipeline" if args.pipeline else "ground truth",
        "points_median": float(np.median(points)),
    }
    for name in segmenters:
        v = np.asarray(ious[name])
        t = 1000 * np.asarray(times[name])
        frac = float((v >= CRITERION_IOU).mean()) if len(v) else 0.0
        summary[name] = {
            "objects": int(len(v)),
            "fraction_iou_ge_0.5": round(frac, 4),
            "mean_iou": round(float(v.mean()), 4) if len(v) else None,
            "median_iou": round(float(np.median(v)), 4) if len(v) else None,
            "criterion_met": frac >= CRITERION_FRACTION,
            "ms_median": round(float(np.median(t)), 1),
            "ms_max": round(float(t.max()), 1),
        }
        print(f"{name:9s} objects {len(v)}  IoU>=0.5 {100 * frac:5.1f}%  mean IoU {v.mean():.3f}  "
              f"time median {np.median(t):.1f} ms, max {t.max():.1f} ms")
    print(json.dumps(summary))
    return summary


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
