"""``tcf-bench bench=perception``: stage times of perception on a 640x480 simulated frame.

One seeded clutter scene per seed is captured with the configured sensor; each segmenter
then perceives every frame ``repetitions`` times. Reported per segmenter: the median of the
stages of :func:`tcf.perception.pipeline.perceive` (``tabletop``: table plane, hull and
prism; ``filter``: outlier removal; ``segment``; ``model``; ``total``) over seeds x
repetitions, and the objects found.
"""

from __future__ import annotations

import logging
import statistics
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, List

from omegaconf import DictConfig

from tcf.bench.common import capture_clutter, format_table
from tcf.perception.config import PerceptionConfig
from tcf.perception.pipeline import perceive
from tcf.registry import BuildContext, get_registry, to_dataclass

log = logging.getLogger("tcf.bench")
STAGES = ("tabletop", "filter", "segment", "model", "total")


@dataclass
class PerceptionBenchConfig:
    """Scene size, seeds, repetitions and the segmenters to compare."""

    name: str = "perception"
    num_objects: int = 8
    seeds: List[int] = field(default_factory=lambda: [0, 1, 2])
    repetitions: int = 5
    segmenters: List[str] = field(default_factory=lambda: ["euclidean", "lccp"])


def run(cfg: DictConfig, bench: PerceptionBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the JSON-ready figures (seconds)."""
    registry = get_registry()
    pcfg = to_dataclass(cfg.perception, PerceptionConfig)
    frames = [capture_clutter(cfg, bench.num_objects, seed) for seed in bench.seeds]
    rows, figures = [], []
    for name in bench.segmenters:
        segmenter = registry.create("segmenter", {"name": name}, BuildContext(seed=int(cfg.seed)))
        times: dict[str, list[float]] = defaultdict(list)
        found = []
        for frame in frames:
            for _ in range(bench.repetitions):
                result = perceive(frame.capture.cloud, segmenter, pcfg, seed=frame.seed)
                for stage in STAGES:
                    times[stage].append(result.timings.get(stage, 0.0))
            found.append(len(result.objects))
        med = {stage: statistics.median(v) for stage, v in times.items()}
        figures.append({"segmenter": name, "median_s": med, "objects_found": found,
                        "points": len(frames[0].capture.cloud), "samples": len(times["total"])})
        rows.append([name, *[med[s] * 1000 for s in STAGES], found])
        log.info("bench perception: %s total %.1f ms", name, med["total"] * 1000)
    table = format_table(["segmenter", *[f"{s} ms" for s in STAGES], "objects found"], rows)
    return {"table": f"{bench.num_objects}-object clutter, 640x480 frames, seeds {list(bench.seeds)}\n" + table,
            "figures": {"perception": figures, "scene_objects": bench.num_objects}}
