"""``tcf-bench bench=state``: the time of state generation per predicate family and backend.

For each scene size and seed a clutter scene is captured with the configured sensor and
perceived with the configured segmenter once (not timed); then the state generation runs
``repetitions`` times per collision backend. Reported per backend and size: the median time
of each family (``on``, ``block_grasp``, ``block_push``, the shared ``setup`` and ``actions``)
and of the whole generation, the number of narrow-phase queries, and, measured in the same
run, the median time of one narrow-phase ``collide`` and ``distance`` query between two object
hulls of the scene. Medians are over seeds x repetitions.
"""

from __future__ import annotations

import logging
import statistics
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, List

from omegaconf import DictConfig

from tcf.bench.common import capture_clutter, format_table
from tcf.perception.config import PerceptionConfig
from tcf.perception.pipeline import perceive
from tcf.pose import Pose
from tcf.registry import BuildContext, get_registry, to_dataclass
from tcf.state.config import StateConfig
from tcf.state.generator import generate_state

log = logging.getLogger("tcf.bench")
FAMILIES = ("setup", "on", "block_grasp", "block_push", "total")  # each kind times its actions with its facts


@dataclass
class StateBenchConfig:
    """Sizes, seeds, repetitions and the collision backends to compare."""

    name: str = "state"
    sizes: List[int] = field(default_factory=lambda: [4, 8, 12])
    seeds: List[int] = field(default_factory=lambda: [0, 1, 2])
    repetitions: int = 7
    collision: List[str] = field(default_factory=lambda: ["coal", "fcl"])
    query_repetitions: int = 2000  # narrow-phase calls per timing batch


def _query_time(checker: Any, objects: list, repetitions: int) -> dict[str, float]:
    """Median seconds of one collide / distance call between the two first hulls (5 batches)."""
    a, b = checker.convex(objects[0].hull_vertices), checker.convex(objects[1].hull_vertices)
    ident = Pose.identity()
    out = {}
    for kind in ("collide", "distance"):
        call = getattr(checker, kind)
        batches = []
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(repetitions):
                call(a, ident, b, ident)
            batches.append((time.perf_counter() - t0) / repetitions)
        out[kind] = statistics.median(batches)
    return out


def run(cfg: DictConfig, bench: StateBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the JSON-ready figures (seconds, counts)."""
    registry = get_registry()
    pcfg = to_dataclass(cfg.perception, PerceptionConfig)
    scfg = to_dataclass(cfg.state, StateConfig)
    segmenter = registry.create("segmenter", cfg.segmenter, BuildContext(seed=int(cfg.seed)))
    checkers = {name: registry.create("collision", {"name": name}, BuildContext()) for name in bench.collision}
    samples: dict[tuple[str, int], dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    queries: dict[tuple[str, int], list[int]] = defaultdict(list)
    objects_seen: dict[int, list[int]] = defaultdict(list)
    query_time: dict[str, dict[str, list[float]]] = {n: defaultdict(list) for n in checkers}
    for size in bench.sizes:
        for seed in bench.seeds:
            scene = capture_clutter(cfg, size, seed)
            perception = perceive(scene.capture.cloud, segmenter, pcfg, seed=seed)
            objects_seen[size].append(len(perception.objects))
            log.info("bench state: %d objects, seed %d: %d perceived", size, seed, len(perception.objects))
            if len(perception.objects) < 2:
                continue
            for name, checker in checkers.items():
                for _ in range(bench.repetitions):
                    result = generate_state(perception.objects, perception.plane, checker, scfg)
                    for fam in FAMILIES:
                        samples[(name, size)][fam].append(result.timings.get(fam, 0.0))
                    queries[(name, size)].append(result.narrow_phase_queries)
                for kind, value in _query_time(checker, perception.objects, bench.query_repetitions).items():
                    query_time[name][kind].append(value)

    rows, figures = [], []
    for (name, size), fams in sorted(samples.items()):
        med = {fam: statistics.median(v) for fam, v in fams.items()}
        entry = {
            "collision": name,
            "objects": size,
            "perceived_objects_median": statistics.median(objects_seen[size]),
            "median_s": med,
            "narrow_phase_queries_median": statistics.median(queries[(name, size)]),
            "samples": len(fams["total"]),
        }
        figures.append(entry)
        rows.append([name, size, entry["perceived_objects_median"], *[med[f] * 1000 for f in FAMILIES],
                     entry["narrow_phase_queries_median"]])
    one_query = {n: {k: statistics.median(v) for k, v in q.items()} for n, q in query_time.items()}
    table = format_table(["collision", "objects", "perceived", *[f"{f} ms" for f in FAMILIES], "queries"], rows)
    qtable = format_table(["collision", "collide us", "distance us"],
                          [[n, q["collide"] * 1e6, q["distance"] * 1e6] for n, q in one_query.items()])
    return {"table": table + "\n\none narrow-phase query (median):\n" + qtable,
            "figures": {"state_generation": figures, "one_query_s": one_query}}
