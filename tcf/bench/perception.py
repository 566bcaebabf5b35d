"""``tcf-bench bench=perception``: stage times and quality of perception on 640x480 simulated frames.

One seeded clutter scene per seed is captured with the configured sensor; each segmenter
then perceives every frame ``repetitions`` times. Reported per segmenter, as medians over
seeds x repetitions:

- the stages of :func:`tcf.perception.pipeline.perceive` (``tabletop``: table plane, hull and
  prism; ``filter``: outlier removal; ``segment``; the post-steps ``merge_slivers``,
  ``split_color``, ``merge_color``, ``merge_occluded``; ``model``; ``total``), wall-clock;
- ``cpu``: the process CPU seconds of one call (every thread), which a loaded machine inflates
  less than the wall-clock, and the same per stage (``cpu_median_s``, a second table);
- the tabletop's own steps (``validate``, ``downsample``, ``ransac``, ``hull``, ``prism``), wall-clock
  and CPU;
- quality against the renderer's ground truth, over the whole pipeline: per object with at
  least 30 visible points, the IoU of its best segment among the final labels
  (:func:`tcf.evaluation.segmentation.object_ious`); ``iou_ge_0.5`` counts the objects at IoU >= 0.5;
- ``first_call_s``: the first perception of the process (imports and first-use set-up included).
"""

from __future__ import annotations

import logging
import statistics
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, List

import numpy as np
from omegaconf import DictConfig

from tcf.bench.common import capture_clutter, format_table
from tcf.evaluation.segmentation import object_ious, tabletop_from_capture
from tcf.perception.config import PerceptionConfig
from tcf.perception.pipeline import perceive
from tcf.progress import progress
from tcf.registry import BuildContext, get_registry, to_dataclass

log = logging.getLogger("tcf.bench")
STAGES = ("tabletop", "filter", "segment", "merge_slivers", "split_color", "model", "total")
TABLETOP_STEPS = ("validate", "downsample", "ransac", "hull", "prism")
IOU_PASS = 0.5


@dataclass
class PerceptionBenchConfig:
    """Scene size, seeds, repetitions and the segmenters to compare."""

    name: str = "perception"
    num_objects: int = 8
    seeds: List[int] = field(default_factory=lambda: [0, 1, 2])
    repetitions: int = 5
    segmenters: List[str] = field(default_factory=lambda: ["euclidean", "lccp"])


def _truth(frame: Any) -> np.ndarray:
    """(N,) ground-truth object index per input row of the frame's cloud (-1: table, background, NaN)."""
    top = tabletop_from_capture(frame.capture)
    truth = np.full(len(frame.capture.cloud), -1, dtype=np.int64)
    truth[top.pixels] = top.truth
    return truth


def run(cfg: DictConfig, bench: PerceptionBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the JSON-ready figures (seconds, IoU fractions)."""
    registry = get_registry()
    pcfg = to_dataclass(cfg.perception, PerceptionConfig)
    frames = [capture_clutter(cfg, bench.num_objects, seed) for seed in bench.seeds]
    truths = [_truth(frame) for frame in frames]
    rows, cpu_rows, figures, first_call = [], [], [], None
    for name in progress(bench.segmenters, total=len(bench.segmenters), desc="tcf-bench perception", unit="segmenter",
                         cfg=cfg, work=True):
        segmenter = registry.create("segmenter", {"name": name}, BuildContext(seed=int(cfg.seed)))
        times: dict[str, list[float]] = defaultdict(list)
        cpu: dict[str, list[float]] = defaultdict(list)
        steps: dict[str, list[float]] = defaultdict(list)
        cpu_steps: dict[str, list[float]] = defaultdict(list)
        found, ious = [], []
        for frame, truth in zip(frames, truths):
            for rep in range(bench.repetitions):
                cpu0 = time.process_time()
                result = perceive(frame.capture.cloud, segmenter, pcfg, seed=frame.seed)
                times["cpu"].append(time.process_time() - cpu0)
                if first_call is None:
                    first_call = result.timings["total"]
                for stage in STAGES:
                    times[stage].append(result.timings.get(stage, 0.0))
                    cpu[stage].append(result.cpu_timings.get(stage, 0.0))
                for step in TABLETOP_STEPS:
                    steps[step].append(result.tabletop.timings.get(step, 0.0))
                    cpu_steps[step].append(result.tabletop.cpu_timings.get(step, 0.0))
                if rep == 0:  # the same seed gives the same segments: score once
                    labels = np.where(result.labels > 0, result.labels, -1)
                    ious += [s.iou for s in object_ious(labels, truth)]
                    found.append(len(result.objects))
        med = {stage: statistics.median(v) for stage, v in times.items()}
        passed = sum(v >= IOU_PASS for v in ious)
        quality = {"objects": len(ious), "iou_ge_0.5": passed,
                   "fraction_iou_ge_0.5": round(passed / max(len(ious), 1), 4),
                   "mean_iou": round(float(np.mean(ious)), 4) if ious else None}
        cpu_med = {stage: statistics.median(v) for stage, v in cpu.items()}
        figures.append({"segmenter": name, "median_s": med, "cpu_median_s": cpu_med,
                        "tabletop_median_s": {s: statistics.median(v) for s, v in steps.items()},
                        "tabletop_cpu_median_s": {s: statistics.median(v) for s, v in cpu_steps.items()},
                        "quality": quality, "objects_found": found,
                        "points": len(frames[0].capture.cloud), "samples": len(times["total"])})
        rows.append([name, *[med[s] * 1000 for s in (*STAGES, "cpu")], f"{passed}/{len(ious)}",
                     quality["mean_iou"], found])
        cpu_rows.append([name, *[cpu_med[s] * 1000 for s in STAGES],
                         *[statistics.median(cpu_steps[s]) * 1000 for s in TABLETOP_STEPS]])
        log.info("bench perception: %s total %.1f ms (cpu %.1f ms), %d/%d objects at IoU >= 0.5", name,
                 med["total"] * 1000, med["cpu"] * 1000, passed, len(ious))
    header = ["segmenter", *[f"{s} ms" for s in (*STAGES, "cpu")], "IoU>=0.5", "mean IoU", "objects found"]
    table = format_table(header, rows)
    step_rows = [[f["segmenter"], *[f["tabletop_median_s"][s] * 1000 for s in TABLETOP_STEPS]] for f in figures]
    step_table = format_table(["segmenter", *[f"{s} ms" for s in TABLETOP_STEPS]], step_rows)
    cpu_table = format_table(["segmenter", *[f"{s} ms" for s in STAGES], *[f"tabletop {s} ms" for s in TABLETOP_STEPS]],
                             cpu_rows)
    head = (f"{bench.num_objects}-object clutter, 640x480 frames, seeds {list(bench.seeds)}, "
            f"{bench.repetitions} repetitions (medians; cpu: process CPU time per call)")
    return {"table": f"{head}\n{table}\n\ntabletop steps\n{step_table}\n\nprocess CPU per stage (every thread)\n"
                     f"{cpu_table}",
            "figures": {"perception": figures, "scene_objects": bench.num_objects,
                        "first_call_s": first_call}}
