"""``tcf-bench bench=state``: state generation against its own query floor, per backend.

For each scene size and seed a clutter scene is captured with the configured sensor and
perceived with the configured segmenter once (not timed). Then, per collision backend:

* ``repetitions`` cold state generations (the per-checker shape cache emptied before each, so
  every object's shapes are built, from the hull triangles perception keeps on the model: what
  a fresh capture costs) give the median time of each family
  (``setup``, ``on``, ``block_grasp``, ``block_push``) and of the whole generation;
* as many warm ones (the objects' shapes already cached: a hull seen before, bit for bit);
* one generation through a recording proxy lists every narrow-phase query it made; replaying
  exactly that list (``query_repetitions`` times, median) gives the *query floor*: what the
  queries alone cost, i.e. the number of queries x the measured cost of one.

Times are read from ``bench.clock``: ``thread`` (default), the calling thread's CPU time,
which other processes on a shared machine do not inflate, or ``wall``. Reported per backend
and size (medians over seeds x repetitions): the totals, the floor, their
ratio, the collide / distance counts and their cost each, and over the sizes the growth
exponent of the cold total (least-squares slope of log time against log perceived objects).
Sizes that would be denser than ``max_density`` objects per m^2 in the scene's placement region
get that region grown about its centre to that density (32 objects do not fit the default one).
"""

from __future__ import annotations

import logging
import math
import statistics
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, List

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tcf.bench.common import capture_clutter, format_table
from tcf.errors import ConfigError
from tcf.perception.config import PerceptionConfig
from tcf.perception.pipeline import perceive
from tcf.progress import progress
from tcf.registry import BuildContext, get_registry, to_dataclass
from tcf.state.config import StateConfig
from tcf.state.generator import generate_state
from tcf.state.predicates import clear_shape_cache

log = logging.getLogger("tcf.bench")
FAMILIES = ("setup", "on", "block_grasp", "block_push", "total")  # each kind times its actions with its facts
# The acceptance of issue 20 item 2, checked on the figures (not asserted: timings are noisy).
TARGET_MS_AT_8 = 10.0
TARGET_FLOOR_RATIO = 5.0
TARGET_EXPONENT = 1.5


@dataclass
class StateBenchConfig:
    """Sizes, seeds, repetitions, the collision backends to compare and the scene density cap."""

    name: str = "state"
    sizes: List[int] = field(default_factory=lambda: [4, 8, 16, 32])
    seeds: List[int] = field(default_factory=lambda: [0, 1, 2])
    repetitions: int = 5
    collision: List[str] = field(default_factory=lambda: ["coal", "fcl"])
    query_repetitions: int = 5  # replays of the recorded query list per scene (median)
    # thread: this thread's CPU time (what the code costs, whatever else runs on the machine); wall: wall-clock
    clock: str = "thread"
    max_density: float = 130.0  # objects per m^2 of the placement region (the default region holds 16)


class RecordingChecker:
    """A collision checker that forwards to ``inner`` and lists every narrow-phase query.

    ``calls`` holds ``(kind, a, pose_a, b, pose_b)`` with kind ``"collide"`` or ``"distance"``
    (batched calls are listed pair by pair). Shapes are the inner checker's own.
    """

    def __init__(self, inner: Any) -> None:
        self.inner = inner
        self.calls: list[tuple[str, Any, Any, Any, Any]] = []
        for optional in ("convex_like", "convex_mesh", "convex_like_many", "convex_meshes"):  # shape builders the state generator uses when present
            if hasattr(inner, optional):
                setattr(self, optional, getattr(inner, optional))

    def convex(self, vertices: np.ndarray) -> Any:
        """The inner checker's shape of (N, 3) vertices (m, own frame)."""
        return self.inner.convex(vertices)

    def collide(self, a: Any, pose_a: Any, b: Any, pose_b: Any) -> bool:
        """The inner ``collide``, recorded."""
        self.calls.append(("collide", a, pose_a, b, pose_b))
        return self.inner.collide(a, pose_a, b, pose_b)

    def distance(self, a: Any, pose_a: Any, b: Any, pose_b: Any) -> float:
        """The inner ``distance`` (m), recorded."""
        self.calls.append(("distance", a, pose_a, b, pose_b))
        return self.inner.distance(a, pose_a, b, pose_b)

    def collide_many(self, pairs: list) -> np.ndarray:
        """The inner ``collide_many``, recorded pair by pair."""
        self.calls.extend(("collide", *p) for p in pairs)
        return self.inner.collide_many(pairs)

    def distance_many(self, pairs: list) -> np.ndarray:
        """The inner ``distance_many`` (m), recorded pair by pair."""
        self.calls.extend(("distance", *p) for p in pairs)
        return self.inner.distance_many(pairs)


CLOCKS = {"thread": time.thread_time, "wall": time.perf_counter}


def replay_seconds(checker: Any, calls: list, repetitions: int, clock: Any = time.perf_counter) -> dict[str, float]:
    """Median seconds (by ``clock``) of replaying ``calls`` through ``checker``: all of them, the collides, the distances."""
    out = {}
    for kind in ("all", "collide", "distance"):
        sub = [(getattr(checker, c[0]), *c[1:]) for c in calls if kind in ("all", c[0])]
        batches = []
        for _ in range(max(1, repetitions)):
            t0 = clock()
            for fn, a, pa, b, pb in sub:
                fn(a, pa, b, pb)
            batches.append(clock() - t0)
        out[kind] = statistics.median(batches)
    return out


def growth_exponent(sizes: list[float], seconds: list[float]) -> float:
    """Least-squares slope of log(seconds) against log(sizes); nan with fewer than two sizes."""
    pts = [(math.log(n), math.log(t)) for n, t in zip(sizes, seconds) if n > 0 and t > 0]
    if len(pts) < 2:
        return math.nan
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def _scene_config(cfg: DictConfig, size: int, max_density: float) -> DictConfig:
    """``cfg`` with the clutter region grown about its centre when ``size`` objects would be denser than ``max_density``."""
    lo = np.asarray(cfg.scene.clutter.region_min, float)
    hi = np.asarray(cfg.scene.clutter.region_max, float)
    area = float(np.prod(hi - lo))
    if size / area <= max_density:
        return cfg
    scale = math.sqrt(size / (max_density * area))
    centre, half = (lo + hi) / 2.0, (hi - lo) / 2.0 * scale
    copy = OmegaConf.create(OmegaConf.to_container(cfg, resolve=False))
    OmegaConf.set_struct(copy, False)
    copy.scene.clutter.region_min = [float(v) for v in centre - half]
    copy.scene.clutter.region_max = [float(v) for v in centre + half]
    log.info("bench state: %d objects: clutter region grown x%.2f to %s..%s (%.0f objects/m^2)", size, scale,
             copy.scene.clutter.region_min, copy.scene.clutter.region_max, max_density)
    return copy


def _check(bench: StateBenchConfig) -> None:
    problems = []
    if not bench.sizes or any(int(n) < 2 for n in bench.sizes):
        problems.append(f"bench.sizes must list object counts >= 2, got {list(bench.sizes)}")
    if not bench.seeds:
        problems.append("bench.seeds is empty")
    if bench.repetitions < 1 or bench.query_repetitions < 1:
        problems.append("bench.repetitions and bench.query_repetitions must be >= 1")
    if not bench.collision:
        problems.append("bench.collision is empty")
    if bench.clock not in CLOCKS:
        problems.append(f"bench.clock must be one of {', '.join(CLOCKS)}, got {bench.clock!r}")
    if not bench.max_density > 0:
        problems.append(f"bench.max_density must be positive (objects/m^2), got {bench.max_density}")
    if problems:
        raise ConfigError("; ".join(problems), "fix the bench.* values named (e.g. bench.sizes=[4,8])")


def run(cfg: DictConfig, bench: StateBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the printable table and the JSON-ready figures (seconds, counts)."""
    _check(bench)
    clock = CLOCKS[bench.clock]
    registry = get_registry()
    pcfg = to_dataclass(cfg.perception, PerceptionConfig)
    scfg = to_dataclass(cfg.state, StateConfig)
    segmenter = registry.create("segmenter", cfg.segmenter, BuildContext(seed=int(cfg.seed)))
    checkers = {name: registry.create("collision", {"name": name}, BuildContext()) for name in bench.collision}
    samples: dict[tuple[str, int], dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    per_scene: dict[tuple[str, int], dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    objects_seen: dict[int, list[int]] = defaultdict(list)
    for size in progress(bench.sizes, total=len(bench.sizes), desc="tcf-bench state", unit="size", cfg=cfg, work=True):
        scene_cfg = _scene_config(cfg, int(size), bench.max_density)
        for seed in bench.seeds:
            scene = capture_clutter(scene_cfg, int(size), int(seed))
            perception = perceive(scene.capture.cloud, segmenter, pcfg, seed=int(seed))
            objects, plane = perception.objects, perception.plane
            objects_seen[size].append(len(objects))
            log.info("bench state: %d objects, seed %d: %d perceived", size, seed, len(objects))
            if len(objects) < 2:
                continue
            for name, checker in checkers.items():
                key = (name, size)
                totals = []
                for _ in range(bench.repetitions):
                    clear_shape_cache(checker)
                    result = generate_state(objects, plane, checker, scfg, clock=clock)
                    for fam in FAMILIES:
                        samples[key][fam].append(result.timings.get(fam, 0.0))
                    totals.append(result.timings["total"])
                for _ in range(bench.repetitions):  # the shapes of the last cold run are cached
                    samples[key]["warm"].append(generate_state(objects, plane, checker, scfg, clock=clock).timings["total"])
                recorder = RecordingChecker(checker)  # its own (empty) shape cache: a cold run
                recorded = generate_state(objects, plane, recorder, scfg)
                if len(recorder.calls) != recorded.narrow_phase_queries:
                    log.warning("bench state: %s made %d queries, counted %d", name, len(recorder.calls),
                                recorded.narrow_phase_queries)
                floor = replay_seconds(checker, recorder.calls, bench.query_repetitions, clock)
                n_collide = sum(1 for c in recorder.calls if c[0] == "collide")
                n_distance = len(recorder.calls) - n_collide
                scene_figs = per_scene[key]
                scene_figs["queries"].append(len(recorder.calls))
                scene_figs["collide"].append(n_collide)
                scene_figs["distance"].append(n_distance)
                scene_figs["floor_s"].append(floor["all"])
                scene_figs["ratio"].append(statistics.median(totals) / floor["all"] if floor["all"] > 0 else math.inf)
                if n_collide:
                    scene_figs["collide_s"].append(floor["collide"] / n_collide)
                if n_distance:
                    scene_figs["distance_s"].append(floor["distance"] / n_distance)

    figures, rows = [], []
    for (name, size), fams in sorted(samples.items()):
        med = {fam: statistics.median(v) for fam, v in fams.items()}
        sc = per_scene[(name, size)]
        entry = {
            "collision": name,
            "objects": size,
            "perceived_objects_median": statistics.median(objects_seen[size]),
            "median_s": {f: med[f] for f in FAMILIES},
            "warm_total_s": med["warm"],
            "query_floor_s": statistics.median(sc["floor_s"]),
            "total_over_floor": statistics.median(sc["ratio"]),
            "narrow_phase_queries_median": statistics.median(sc["queries"]),
            "collide_queries_median": statistics.median(sc["collide"]),
            "distance_queries_median": statistics.median(sc["distance"]),
            "one_collide_s": statistics.median(sc["collide_s"]) if sc["collide_s"] else None,
            "one_distance_s": statistics.median(sc["distance_s"]) if sc["distance_s"] else None,
            "samples": len(fams["total"]),
            "scenes": len(sc["queries"]),
        }
        figures.append(entry)
        rows.append([name, size, entry["perceived_objects_median"], *[med[f] * 1000 for f in FAMILIES],
                     med["warm"] * 1000, entry["query_floor_s"] * 1000, entry["total_over_floor"],
                     entry["narrow_phase_queries_median"],
                     (entry["one_collide_s"] or math.nan) * 1e6, (entry["one_distance_s"] or math.nan) * 1e6])
    growth = {}
    for name in checkers:
        mine = [f for f in figures if f["collision"] == name]
        growth[name] = growth_exponent([f["perceived_objects_median"] for f in mine], [f["median_s"]["total"] for f in mine])
    acceptance = _acceptance(figures, growth)
    table = format_table(
        ["collision", "objects", "perceived", *[f"{f} ms" for f in FAMILIES], "warm ms", "floor ms", "total/floor",
         "queries", "collide us", "distance us"], rows)
    lines = [f"seconds by the {bench.clock} clock" + (" (CPU time of this thread)" if bench.clock == "thread" else ""),
             table, "", "growth exponent of the cold total over sizes " + ", ".join(str(s) for s in bench.sizes) + ": "
             + ", ".join(f"{n} {g:.2f}" for n, g in growth.items())]
    lines += [f"{k}: {'yes' if v['met'] else 'no'} ({v['figure']})" for k, v in acceptance.items()]
    return {"table": "\n".join(lines),
            "figures": {"clock": bench.clock, "state_generation": figures, "growth_exponent": growth,
                        "acceptance": acceptance}}


def _acceptance(figures: list[dict], growth: dict[str, float]) -> dict[str, dict]:
    """The issue's targets on these figures: coal at 8 objects, the floor ratio at 8 and 16, the exponent."""
    out: dict[str, dict] = {}
    at = {(f["collision"], f["objects"]): f for f in figures}
    if ("coal", 8) in at:
        ms = at[("coal", 8)]["median_s"]["total"] * 1000
        out[f"coal at 8 objects <= {TARGET_MS_AT_8:g} ms"] = {"met": ms <= TARGET_MS_AT_8, "figure": f"{ms:.1f} ms"}
    for (name, size), f in sorted(at.items()):
        if size in (8, 16):
            r = f["total_over_floor"]
            out[f"{name} at {size} objects <= {TARGET_FLOOR_RATIO:g}x the query floor"] = {
                "met": r <= TARGET_FLOOR_RATIO, "figure": f"{r:.1f}x"}
    for name, g in growth.items():
        if not math.isnan(g):
            out[f"{name} growth exponent <= {TARGET_EXPONENT:g}"] = {"met": g <= TARGET_EXPONENT, "figure": f"{g:.2f}"}
    return out
