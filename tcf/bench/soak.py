"""``tcf-bench bench=soak``: many seeded episodes with fault injection, in parallel: does anything crash?

A researcher runs thousands of episodes unattended. This benchmark runs ``bench.episodes``
clutter episodes (seeds ``seed .. seed + episodes - 1``; object counts cycle through
``bench.min_objects .. bench.max_objects`` so every size gets the same share) with the faults
of ``bench.fault_levels`` (a ``conf/faults/`` preset, ``realistic`` by default; ``faults.*``
given on the command line win over it; ``none`` runs fault-free) in ``bench.n_jobs`` joblib
(loky) worker processes, and reports:

* ``crashed``: episodes that ended in an exception (must be 0): the loop's stop rules, the
  capture retries and the physics checks must end every episode with a reason;
* ``cleared`` (no object left on the table) and ``completed`` (every object in the bin);
* ``stopped``: episodes by ``stop_reason``; ``objects_lost`` in total;
* ``peak_rss_mb``: the peak resident memory of each worker process (MiB, ``ru_maxrss``),
  which also shows a leak across the episodes a worker runs.

Every episode keeps its own folder (``episodes/NNN_seedS_Kobj/``: trace.json, summary.json);
``soak.csv`` gets one row per episode as it finishes, so an interrupted soak keeps its rows.
"""

from __future__ import annotations

import csv
import logging
import os
import resource
import time
import traceback
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from tcf.bench.common import clutter_config, format_table
from tcf.config import CONF_DIR
from tcf.errors import ConfigError
from tcf.faults import FaultsConfig

log = logging.getLogger("tcf.bench.soak")
CSV_FIELDS = ["episode", "seed", "objects", "crashed", "cleared", "completion", "stop_reason", "objects_removed",
              "objects_lost", "iterations", "grasps", "pushes", "faults", "seconds", "worker", "peak_rss_mb", "error",
              "run_dir"]


@dataclass
class SoakBenchConfig:
    """``bench=soak``: how many episodes, of which sizes, with which faults, on how many workers."""

    name: str = "soak"
    episodes: int = 100
    min_objects: int = 3
    max_objects: int = 8
    fault_levels: str = "realistic"  # a conf/faults/ preset; faults.* overrides on the command line win
    n_jobs: int = 2  # joblib worker processes


def fault_levels(cfg: DictConfig, preset: str) -> dict[str, Any]:
    """The ``faults`` node of the soak: ``conf/faults/<preset>.yaml`` with the command line's non-default levels on top."""
    path = CONF_DIR / "faults" / f"{preset}.yaml"
    if not path.is_file():
        options = sorted(p.stem for p in (CONF_DIR / "faults").glob("*.yaml"))
        raise ConfigError(f"unknown bench.fault_levels {preset!r}", f"use one of {', '.join(options)}")
    levels = {k: v for k, v in OmegaConf.to_container(OmegaConf.load(path)).items() if k != "defaults"}  # type: ignore[union-attr]
    defaults = FaultsConfig().__dict__
    given = OmegaConf.to_container(cfg.faults) if cfg.get("faults") is not None else {}
    levels.update({k: v for k, v in given.items() if k in defaults and v != defaults[k]})  # type: ignore[union-attr]
    return {**defaults, **levels}


def episode_plan(seed: int, bcfg: SoakBenchConfig) -> list[tuple[int, int, int]]:
    """``(episode index, seed, object count)`` of every episode: seeds consecutive, sizes cycling."""
    if bcfg.episodes < 1 or not 1 <= bcfg.min_objects <= bcfg.max_objects:
        raise ConfigError(f"bench.episodes ({bcfg.episodes}) must be >= 1 and 1 <= bench.min_objects "
                          f"({bcfg.min_objects}) <= bench.max_objects ({bcfg.max_objects})",
                          "give e.g. bench.episodes=100 bench.min_objects=3 bench.max_objects=8")
    sizes = list(range(bcfg.min_objects, bcfg.max_objects + 1))
    return [(k, seed + k, sizes[k % len(sizes)]) for k in range(bcfg.episodes)]


def run_soak_episode(config: dict[str, Any], index: int, seed: int, objects: int, run_dir: str) -> dict[str, Any]:
    """One episode in this worker process; never raises: an exception is reported as a crash."""
    from tcf.loop import run_episode

    t0 = time.perf_counter()
    row: dict[str, Any] = {"episode": index, "seed": seed, "objects": objects, "crashed": False, "error": "",
                           "worker": os.getpid(), "run_dir": run_dir}
    try:
        cfg = clutter_config(OmegaConf.create(config), objects, seed)
        summary = run_episode(cfg, Path(run_dir)).to_dict()
        row.update(cleared=summary["cleared"], completion=summary["metrics"]["completion"],
                   stop_reason=summary["stop_reason"], objects_removed=summary["objects_removed"],
                   objects_lost=summary["metrics"]["objects_lost"], iterations=summary["iterations"],
                   grasps=summary["actions"]["grasp"], pushes=summary["actions"]["push"],
                   faults=sum(summary.get("faults", {}).values()))
    except Exception as exc:  # a crash is the finding this benchmark exists for: keep it, go on
        row.update(crashed=True, cleared=False, completion=False, stop_reason="crash",
                   error=f"{type(exc).__name__}: {exc}".replace("\n", " ")[:500])
        Path(run_dir).mkdir(parents=True, exist_ok=True)
        (Path(run_dir) / "crash.txt").write_text(traceback.format_exc())
    row["seconds"] = round(time.perf_counter() - t0, 2)
    row["peak_rss_mb"] = round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1)  # KiB on Linux
    return row


def run(cfg: DictConfig, bcfg: SoakBenchConfig) -> dict[str, Any]:
    """Run the soak (see the module docstring); the table and the figures for ``tcf-bench``."""
    from joblib import Parallel, delayed

    from tcf.app import run_dir_of_job
    from tcf.progress import progress

    run_dir = run_dir_of_job()
    plan = episode_plan(int(cfg.seed), bcfg)
    base = OmegaConf.to_container(cfg, resolve=True)
    base["faults"] = fault_levels(cfg, bcfg.fault_levels)  # type: ignore[index]
    base["loop"]["images"] = False  # type: ignore[index]
    base["output"] = {"images": False, "cloud": False, "animation": False, "report": True}  # type: ignore[index]
    base["bench"] = None  # type: ignore[index]
    log.info("soak: %d episodes (%d-%d objects) with faults %s on %d workers", len(plan), bcfg.min_objects,
             bcfg.max_objects, FaultsConfig(**base["faults"]).levels() or "off", bcfg.n_jobs)  # type: ignore[arg-type,index]
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    with open(run_dir / "soak.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
        writer.writeheader()
        jobs = (delayed(run_soak_episode)(base, k, s, n, str(run_dir / "episodes" / f"{k:03d}_seed{s}_{n}obj"))
                for k, s, n in plan)
        done = Parallel(n_jobs=bcfg.n_jobs, backend="loky", return_as="generator_unordered")(jobs)
        for row in progress(done, total=len(plan), desc="soak", cfg=cfg, failed=lambda r: bool(r["crashed"])):
            rows.append(row)
            writer.writerow(row)
            fh.flush()
            log.info("soak: %d/%d episode %d (seed %d, %d objects): %s%s", len(rows), len(plan), row["episode"],
                     row["seed"], row["objects"], row["stop_reason"], f" - {row['error']}" if row["crashed"] else "")
    rows.sort(key=lambda r: r["episode"])
    return {"table": table(rows), "figures": figures(rows, time.perf_counter() - t0)}


def figures(rows: list[dict[str, Any]], seconds: float) -> dict[str, Any]:
    """The soak's figures (last-line JSON): counts, stop reasons, losses, worker memory."""
    peak: dict[int, float] = {}
    for r in rows:
        peak[r["worker"]] = max(peak.get(r["worker"], 0.0), r["peak_rss_mb"])
    return {
        "episodes": len(rows),
        "crashed": sum(r["crashed"] for r in rows),
        "cleared": sum(bool(r["cleared"]) for r in rows),
        "completed": sum(bool(r["completion"]) for r in rows),
        "stopped": dict(sorted(Counter(r["stop_reason"] for r in rows).items())),
        "objects_lost": sum(int(r.get("objects_lost") or 0) for r in rows),
        "faults_fired": sum(int(r.get("faults") or 0) for r in rows),
        "peak_rss_mb": {str(pid): mb for pid, mb in sorted(peak.items())},
        "crashes": [f"episode {r['episode']} (seed {r['seed']}): {r['error']}" for r in rows if r["crashed"]],
        "wall_seconds": round(seconds, 1),
    }


def table(rows: list[dict[str, Any]]) -> str:
    """Per object count: episodes, crashed, cleared, completed, objects lost, mean seconds."""
    out = []
    for n in sorted({r["objects"] for r in rows}):
        group = [r for r in rows if r["objects"] == n]
        out.append([n, len(group), sum(r["crashed"] for r in group), sum(bool(r["cleared"]) for r in group),
                    sum(bool(r["completion"]) for r in group), sum(int(r.get("objects_lost") or 0) for r in group),
                    sum(r["seconds"] for r in group) / len(group)])
    head = ["objects", "episodes", "crashed", "cleared", "completed", "objects lost", "mean s"]
    reasons = Counter(r["stop_reason"] for r in rows)
    return format_table(head, out) + "\n\nstop reasons: " + ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
