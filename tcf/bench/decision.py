"""``tcf-bench bench=decision``: the per-iteration decision latency by stage, beside the thesis's.

Decision latency is the wall-clock time of one iteration of the loop from the start of the
capture to the decided first action (checked for reachability, or none found): ``capture``
(the sensor's render), ``perception`` (table, filter, segmentation, models), ``state``
(symbolic state generation), ``checks`` (the physical pre-checks' set-up for the scene),
``planning`` (every planner call) and ``reachability`` (every check of an action), last
resorts included; ``other`` is what the loop spends between them (records, the bin's
footprint), and ``total`` is the latency itself (the trace's ``decision_latency``). The
execution of the action is not part of it. ``cpu`` is the CPU time of the process over the
same span (``decision_cpu``, all its threads): on a machine shared with other work the
wall-clock stages grow with the load, the CPU time much less so.

For each scene size of ``bench.sizes`` and each seed of ``bench.seeds`` one clutter episode
(``bench.scene_set``: the seeded clutter or packed generator) runs in this process with the
configured backends (:func:`tcf.loop.run_episode`, no images written) until its own stop or
``bench.max_iterations``; its ``trace.json`` gives each iteration's stage times. Reported per
size: the medians per stage over every iteration that reached a decision (its 90th percentile
for the total), and the same over the first iterations only (the whole scene on the table). A
small untimed episode runs first (``bench.warmup``) so that the one-time costs of a process
(imports, the first IK model) are not counted as a decision's.

The thesis's per-iteration figures are Table 7.1's subsystem times per episode divided by the
episode's actions: perception (capture, perception and state generation) and planning
(planning and the IK of the first action), at 3 to 7 objects. Times are wall-clock seconds
in the figures, milliseconds in the table.
"""

from __future__ import annotations

import json
import logging
import math
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional

from omegaconf import DictConfig

from tcf.bench.clearing import GENERATED_SETS, THESIS_TABLE_7_1
from tcf.bench.common import clutter_config, format_table
from tcf.errors import ConfigError
from tcf.progress import progress

log = logging.getLogger("tcf.bench")

#: The stages of one decision, in the loop's order (seconds in ``trace.json``'s ``timings``).
STAGES = ("capture", "perception", "state", "checks", "planning", "reachability")
#: The thesis's two subsystems of a decision, as sums of our stages.
THESIS_SIDES = {"perception": ("capture", "perception", "state"), "planning": ("checks", "planning", "reachability")}


@dataclass
class DecisionBenchConfig:
    """Scene sizes, seeds and the episodes' length."""

    name: str = "decision"
    sizes: List[int] = field(default_factory=lambda: [5, 10])
    seeds: List[int] = field(default_factory=lambda: [0, 1, 2])
    scene_set: str = "clutter"  # clutter | packed: the seeded generator of the episodes' scenes
    max_iterations: Optional[int] = None  # per episode; None: the loop's own limits (the table cleared, ...)
    warmup: bool = True  # one untimed 2-object iteration first (a process's one-time costs)


def iteration_stages(record: dict[str, Any]) -> dict[str, float] | None:
    """Seconds per stage of one ``trace.json`` iteration record, with ``other`` and ``total``; None
    when the iteration reached no decision (a failed capture, the table clear, an error before it).

    The decisions a last resort superseded (``record[key]["first_decision"]``) were made in the
    same iteration: their planning and reachability times are added to the final decision's.
    """
    timings = record.get("timings") or {}
    if "decision_latency" not in timings:
        return None
    out = {stage: float(timings.get(stage, 0.0) or 0.0) for stage in STAGES}
    for value in record.values():
        first = value.get("first_decision") if isinstance(value, dict) else None
        if isinstance(first, dict):
            for stage in ("planning", "reachability"):
                out[stage] += float((first.get("timings") or {}).get(stage, 0.0) or 0.0)
    out["total"] = float(timings["decision_latency"])
    out["cpu"] = float(timings.get("decision_cpu", out["total"]))
    out["other"] = max(0.0, out["total"] - sum(out[s] for s in STAGES))
    return out


def percentile(values: list[float], q: float) -> float:
    """The ``q``-th percentile (0..100) of ``values``, linear between the closest ranks."""
    ordered = sorted(values)
    pos = (len(ordered) - 1) * q / 100.0
    lo, hi = math.floor(pos), math.ceil(pos)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (pos - lo)


def summarize(samples: list[dict[str, float]]) -> dict[str, Any]:
    """Medians (s) per stage, the thesis's two sides and ``total``'s 90th percentile over ``samples``."""
    keys = (*STAGES, "other", "total", "cpu")
    med = {k: statistics.median(s[k] for s in samples) for k in keys}
    sides = {side: statistics.median(sum(s[k] for k in parts) for s in samples) for side, parts in THESIS_SIDES.items()}
    return {"iterations": len(samples), "median_s": med, "thesis_sides_median_s": sides,
            "total_p90_s": percentile([s["total"] for s in samples], 90),
            "objects_seen_median": statistics.median(s["objects"] for s in samples)}


def thesis_per_iteration() -> dict[int, dict[str, float]]:
    """Thesis Table 7.1 per iteration (s): each subsystem's mean time per episode / its mean actions."""
    out = {}
    for n, row in THESIS_TABLE_7_1.items():
        actions = row["actions"][0]  # type: ignore[index]
        out[n] = {"perception": row["perception"][0] / actions, "planning": row["planning"][0] / actions}  # type: ignore[index]
    return out


def _episode_config(cfg: DictConfig, bench: DecisionBenchConfig, size: int, seed: int,
                    max_iterations: Optional[int]) -> DictConfig:
    """The configured run on the seeded ``bench.scene_set`` scene, without images."""
    episode = clutter_config(cfg, size, seed, bench.scene_set)
    episode.loop.images = False
    episode.loop.max_iterations = max_iterations
    for key in ("images", "cloud", "report", "animation"):  # no files (nor their rendering) in the episodes
        if key in episode.output:
            episode.output[key] = False
    return episode


def run_episodes(cfg: DictConfig, bench: DecisionBenchConfig, out_dir: Path) -> dict[int, dict[str, Any]]:
    """Run the episodes; per size, the stage samples of every decided iteration and the episodes' stops."""
    from tcf.loop import run_episode
    from tcf.registry import get_registry

    registry = get_registry()
    if bench.warmup:
        run_episode(_episode_config(cfg, bench, 2, 0, 1), out_dir / "warmup", registry)
    results: dict[int, dict[str, Any]] = {}
    for size in progress(bench.sizes, total=len(bench.sizes), desc="tcf-bench decision", unit="size", cfg=cfg, work=True):
        res = results[size] = {"samples": [], "first": [], "stops": {}, "errors": [], "undecided": 0}
        for seed in bench.seeds:
            run_dir = out_dir / f"{bench.scene_set}_{size:02d}_seed{seed}"
            try:
                summary = run_episode(_episode_config(cfg, bench, size, seed, bench.max_iterations), run_dir, registry)
                stop = summary.stop_reason
            except Exception as exc:  # the iterations it finished are in its trace: counted, said
                stop = "error"
                res["errors"].append(f"seed {seed}: {type(exc).__name__}: {exc}")
                log.warning("bench decision: %d objects, seed %d raised %s: %s", size, seed, type(exc).__name__, exc)
            res["stops"][stop] = res["stops"].get(stop, 0) + 1
            iterations = json.loads((run_dir / "trace.json").read_text()).get("iterations", [])
            for rec in iterations:
                stages = iteration_stages(rec)
                if stages is None:
                    res["undecided"] += 1
                    continue
                stages["objects"] = len(rec.get("objects", []))
                res["samples"].append(stages)
                if rec.get("iteration") == 0:
                    res["first"].append(stages)
            log.info("bench decision: %d objects, seed %d: %d iterations, %s", size, seed, len(iterations), stop)
    return results


def run(cfg: DictConfig, bench: DecisionBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the table and the JSON-ready figures (seconds)."""
    from tcf.app import run_dir_of_job

    if bench.scene_set not in GENERATED_SETS:
        raise ConfigError(f"bench.scene_set {bench.scene_set!r} is not a generated scene set",
                          f"use bench.scene_set={' or '.join(GENERATED_SETS)}")
    if not bench.sizes or min(bench.sizes) < 1 or not bench.seeds:
        raise ConfigError(f"bench.sizes {list(bench.sizes)} / bench.seeds {list(bench.seeds)} give no episode",
                          "give object counts >= 1 and at least one seed, e.g. bench.sizes=[5,10] bench.seeds=[0,1,2]")
    results = run_episodes(cfg, bench, run_dir_of_job() / "episodes")
    rows, figures = [], []
    for size, res in results.items():
        entry: dict[str, Any] = {"objects": size, "episodes": len(bench.seeds), "stops": res["stops"],
                                 "undecided_iterations": res["undecided"], "errors": res["errors"]}
        for key, samples in (("all", res["samples"]), ("first", res["first"])):
            if not samples:
                entry[key] = None
                continue
            entry[key] = s = summarize(samples)
            rows.append([size, "all" if key == "all" else "first", s["iterations"], s["objects_seen_median"],
                         *[s["median_s"][k] * 1000 for k in (*STAGES, "other", "total")], s["total_p90_s"] * 1000,
                         s["median_s"]["cpu"] * 1000])
        figures.append(entry)
    header = ["objects", "over", "n", "seen", *[f"{k} ms" for k in (*STAGES, "other")], "total ms", "p90 ms", "cpu ms"]
    table = (f"decision latency per iteration (capture -> decided first action), medians; {bench.scene_set} scenes, "
             f"seeds {list(bench.seeds)}, {cfg.segmenter.name} / {cfg.collision.name} / {cfg.planner.name} / "
             f"{cfg.reachability.name}\n" + format_table(header, rows))
    thesis = thesis_per_iteration()
    side_rows = []
    for entry in figures:
        if entry["all"]:
            sides = entry["all"]["thesis_sides_median_s"]
            side_rows.append([f"tcf {entry['objects']}", sides["perception"], sides["planning"]])
    side_rows += [[f"thesis {n}", v["perception"], v["planning"]] for n, v in thesis.items()]
    table += ("\n\nper iteration beside the thesis (Table 7.1 / its actions): perception = capture + perception + "
              "state, planning = checks + planning + reachability (ours: medians)\n"
              + format_table(["objects", "perception s", "planning s"], side_rows))
    return {"table": table,
            "figures": {"decision": figures, "sizes": list(bench.sizes), "seeds": list(bench.seeds),
                        "scene_set": bench.scene_set,
                        "median_total_ms": {e["objects"]: round(e["all"]["median_s"]["total"] * 1000, 1)
                                            for e in figures if e["all"]},
                        "median_cpu_ms": {e["objects"]: round(e["all"]["median_s"]["cpu"] * 1000, 1)
                                          for e in figures if e["all"]},
                        "thesis_per_iteration_s": {n: {k: round(v, 3) for k, v in t.items()} for n, t in thesis.items()},
                        "backends": {k: str(cfg[k].name) for k in ("robot", "sensor", "segmenter", "collision",
                                                                   "planner", "reachability", "strategy")}}}
