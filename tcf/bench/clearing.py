"""``tcf-bench bench=clearing``: table-clearing episodes over scene sets, sizes, seeds and strategies.

One job runs one episode (:func:`tcf.loop.run_episode`) in its Hydra job folder and writes
``clearing_job.json`` (its parameters, ``summary.json``'s metrics and the per-iteration
timings). A sweep (``tcf-bench -m bench=clearing ...`` or ``experiment=NAME``, with any
Hydra launcher) is aggregated by :class:`AggregateCallback` at the end of the multirun, or on
demand with ``bench.aggregate=SWEEP_DIR``, into ``results.csv`` (one row per episode),
``results.md`` (mean +- std per strategy and size, like the thesis's Table 7.1, and the
thesis's numbers beside ours for ``bench.reference=thesis_table_7_1``), the plots
``actions_vs_objects.png``, ``completion_rate.png``, ``time_per_iteration.png`` (Fig. 7.7), and
``results.html`` (:mod:`tcf.report.sweep`: the tables, the plots and a link to each job's
``report.html``).

Scene sets (``bench.scene_set``):

- ``clutter`` / ``packed``: the seeded clutter generator (tcf.scenes.clutter) or the packed
  blocks generator (tcf.scenes.packed) with ``bench.num_objects`` objects and the run's ``seed``
  (the ``scene`` group's ``clutter`` / ``packed`` parameters);
- ``scene``: the composed ``scene`` as it is (e.g. ``scene=thesis_fig_7_8``);
- a named set shipped in ``tcf/scenes/data/<name>/`` (``thesis_fig_7_1``), or any folder of
  scene files (``bench.scene_set=/path/to/my_scenes``): the ``bench.arrangement``-th file
  (sorted by name) among those with ``bench.num_objects`` objects (all files when 0).

Resuming: a job whose folder already holds a ``clearing_job.json`` with the same parameters
is not rerun (``bench.resume=false`` reruns it), unless that job raised. Experiments put every
job in a folder named after its overrides, so rerunning an interrupted sweep redoes only the
unfinished and the failed jobs.

Dying workers: with ``bench.isolate=true`` (the default) the episode runs in a child process
(:mod:`tcf.bench.isolated`); when that process dies (a segfault, ``os.abort()``, an out-of-memory
kill; ``faults.abort_at_iteration`` is the test fault) the job fails with the signal as its
reason and the sweep goes on, on every launcher. ``clearing_job.json`` records where the job
ran (``worker``: host, pid, Ray node id, SLURM job id; the job's JSON line has it too) and what
the episode's process used (``resources``: ``wall_s``, ``cpu_s``, ``peak_rss_mb``).

Failed episodes: a job that raises (a time limit such as ``sensor.render_timeout``, a backend
error, a bad scene) still writes ``summary.json`` (``stop_reason`` ``error: ...``) and a
``clearing_job.json`` with its ``error``, then fails (the sweep goes on; ``tcf.app``). An
episode stopped by ``loop.episode_time_limit`` (``stop_reason`` ``time_limit``) is failed too.
``results.csv`` gives every row a ``status`` (``ok`` / ``failed``) and its ``failure``;
``results.md`` counts the failed episodes per row, lists them with their reasons, and takes the
means over the episodes that did not fail (the completion rate is over all of them: a failed
episode did not complete).

Times are wall-clock seconds unless called ``sim``; the thesis's subsystems are
perception = capture + perception + state generation, planning = planning + reachability
(the IK of the first action), execution (its real robot time; ours simulated and wall-clock).
"""

from __future__ import annotations

import csv
import json
import logging
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Sequence

from omegaconf import DictConfig, OmegaConf

from tcf.app import HydraCallback
from tcf.bench.common import clutter_config, format_table
from tcf.errors import ConfigError
from tcf.evaluation.episode import METRICS, SUBSYSTEMS
from tcf.trace import write_json_atomic

log = logging.getLogger("tcf.bench")

JOB_FILE = "clearing_job.json"
#: Scene sets drawn by a scene generator with ``bench.num_objects`` and the run's seed.
GENERATED_SETS = ("clutter", "packed")

#: Thesis Table 7.1 (mean +- sample std over the trials of Fig. 7.1 that finished correctly).
THESIS_TABLE_7_1: dict[int, dict[str, tuple[float, float] | float]] = {
    3: {"actions": (4.33, 0.58), "perception": (8.05, 0.88), "planning": (7.64, 4.42), "execution": (108.70, 11.79),
        "total": (124.40, 10.50), "backtracks": 0.67},
    4: {"actions": (7.0, 1.73), "perception": (14.62, 3.82), "planning": (19.84, 16.8), "execution": (170.73, 33.43),
        "total": (205.2, 37.53), "backtracks": 2.0},
    5: {"actions": (8.0, 1.0), "perception": (17.97, 2.26), "planning": (12.62, 1.74), "execution": (194.21, 14.05),
        "total": (224.81, 16.73), "backtracks": 0.0},
    6: {"actions": (9.67, 1.53), "perception": (28.88, 4.11), "planning": (28.38, 12.10), "execution": (243.19, 42.61),
        "total": (300.46, 50.69), "backtracks": 3.0},
    7: {"actions": (12.0, 3.46), "perception": (45.67, 12.77), "planning": (81.58, 36.52), "execution": (292.26, 53.59),
        "total": (419.5, 100.71), "backtracks": 1.0},
}
REFERENCES = ("thesis_table_7_1",)


@dataclass
class ClearingBenchConfig:
    """One clearing episode of a sweep, and how the sweep is aggregated."""

    name: str = "clearing"
    experiment: str = "clearing"  # label written into every row (experiment/*.yaml sets it)
    scene_set: str = "clutter"  # clutter | packed | scene | a named set in tcf/scenes/data | a folder of scene files
    num_objects: int = 5  # clutter size; for file sets, pick files with this many objects (0: any)
    arrangement: int = 0  # index among the file set's scenes with num_objects objects
    resume: bool = True  # keep a finished job's result instead of rerunning it
    aggregate: Optional[str] = None  # only aggregate this sweep folder (no episode)
    reference: Optional[str] = None  # thesis_table_7_1: the thesis's numbers beside ours in results.md
    plots: bool = True
    # A scene object's name (ground truth, e.g. `yellow` in thesis_fig_7_8): also report the actions
    # executed before it reached the bin (`actions_to_target`; empty when it never did).
    target_object: Optional[str] = None
    # Run the episode in a child process (tcf.bench.isolated): a crash in it (segfault, abort,
    # out-of-memory kill) fails this job, not the launcher's worker and with it the sweep.
    isolate: bool = True


# --- one job -----------------------------------------------------------------------------------


def scene_set_dir(scene_set: str) -> Path:
    """The folder of a file scene set: a path, or a set shipped in ``tcf/scenes/data/``."""
    from tcf.scenes.resolve import SCENE_DATA_DIR, _start_dir

    path = Path(scene_set).expanduser()
    for candidate in ([path] if path.is_absolute() else [_start_dir() / path, SCENE_DATA_DIR / path]):
        if candidate.is_dir():
            return candidate.resolve()
    shipped = sorted(p.name for p in SCENE_DATA_DIR.iterdir() if p.is_dir()) if SCENE_DATA_DIR.is_dir() else []
    raise ConfigError(
        f"bench.scene_set {scene_set!r} is neither clutter, scene, a shipped set nor a folder",
        f"use clutter, scene, one of {', '.join(shipped) or 'none'}, or the path of a folder of scene .yaml files",
    )


def scene_files(folder: Path, num_objects: int = 0) -> list[Path]:
    """The scene files of ``folder`` (sorted by name) with ``num_objects`` objects (any when 0)."""
    from tcf.scenes.resolve import load_scene_file

    files = sorted(folder.glob("*.yaml")) + sorted(folder.glob("*.yml"))
    if num_objects <= 0:
        return files
    return [f for f in files if len(load_scene_file(f, seed=0).objects) == num_objects]


def base_params(cfg: DictConfig, bcfg: ClearingBenchConfig) -> dict[str, Any]:
    """The job's parameters that do not depend on the scene set (all a failed job may have)."""
    return {
        "experiment": bcfg.experiment, "strategy": str(cfg.strategy.name), "scene_set": bcfg.scene_set,
        "seed": int(cfg.seed), "planner": str(cfg.planner.name), "robot": str(cfg.robot.name),
        "collision": str(cfg.collision.name), "reachability": str(cfg.reachability.name),
        "segmenter": str(cfg.segmenter.name), "sensor": str(cfg.sensor.name),
    }


def job_config(cfg: DictConfig, bcfg: ClearingBenchConfig) -> tuple[DictConfig, dict[str, Any]]:
    """The episode's config (its ``scene`` set from the scene set) and the job's parameters."""
    params = base_params(cfg, bcfg)
    if bcfg.scene_set in GENERATED_SETS:
        if bcfg.num_objects < 1:
            raise ConfigError(f"bench.num_objects must be >= 1 for the {bcfg.scene_set} set, got {bcfg.num_objects}",
                              "give e.g. bench.num_objects=5")
        episode = clutter_config(cfg, bcfg.num_objects, int(cfg.seed), generator=bcfg.scene_set)
        params.update(num_objects=bcfg.num_objects, arrangement=None)
    elif bcfg.scene_set == "scene":
        episode = cfg
        params.update(num_objects=None, arrangement=None)
    else:
        folder = scene_set_dir(bcfg.scene_set)
        files = scene_files(folder, bcfg.num_objects)
        if not 0 <= bcfg.arrangement < len(files):
            raise ConfigError(
                f"scene set {folder} has {len(files)} scene(s) with {bcfg.num_objects} objects; "
                f"bench.arrangement={bcfg.arrangement} is out of range",
                f"give bench.arrangement from 0 to {len(files) - 1}" if files else "give another bench.num_objects",
            )
        episode = OmegaConf.create(OmegaConf.to_container(cfg, resolve=False))
        OmegaConf.set_struct(episode, False)
        episode.scene.file = str(files[bcfg.arrangement])
        params.update(num_objects=bcfg.num_objects or None, arrangement=bcfg.arrangement)
    return episode, params


def _iteration_times(trace_path: Path) -> list[dict[str, float]]:
    """Per iteration, wall-clock seconds per subsystem (from ``trace.json``)."""
    try:
        iterations = json.loads(trace_path.read_text()).get("iterations", [])
    except (OSError, ValueError):
        return []
    out = []
    for rec in iterations:
        t = rec.get("timings", {})
        out.append({k: round(float(t.get(k, 0.0) or 0.0), 4) for k in SUBSYSTEMS})
    return out


def actions_to_target(trace_path: Path, target: str | None) -> int | None:
    """Actions executed before the scene object ``target`` was first seen in the bin (ground truth), or None."""
    if not target:
        return None
    try:
        iterations = json.loads(trace_path.read_text()).get("iterations", [])
    except (OSError, ValueError):
        return None
    acted = 0
    for rec in iterations:
        if rec.get("truth", {}).get("places", {}).get(target) == "bin":
            return acted
        acted += 1 if rec.get("action") else 0
    return None


def run(cfg: DictConfig, bcfg: ClearingBenchConfig) -> dict[str, Any]:
    """One episode (or, with ``bench.aggregate``, the aggregation of a sweep folder)."""
    from tcf.app import run_dir_of_job
    from tcf.bench.isolated import run_episode_isolated, worker_identity
    from tcf.cli.run import failed_summary, run_episode_recorded

    if bcfg.reference is not None and bcfg.reference not in REFERENCES:
        raise ConfigError(f"unknown bench.reference {bcfg.reference!r}", f"use one of {', '.join(REFERENCES)} or null")
    if bcfg.aggregate:
        out = aggregate(Path(bcfg.aggregate), bcfg.reference, bcfg.plots)
        return {"table": out["table"], "figures": {k: v for k, v in out.items() if k != "table"}}
    run_dir = run_dir_of_job()
    job_path = run_dir / JOB_FILE
    params = {**base_params(cfg, bcfg), "num_objects": bcfg.num_objects or None, "arrangement": None}
    worker = worker_identity()
    log.info("clearing: job on %s", ", ".join(f"{k} {v}" for k, v in worker.items()))
    try:
        episode_cfg, params = job_config(cfg, bcfg)
        if bcfg.resume and job_path.is_file():
            try:
                previous = json.loads(job_path.read_text())
            except ValueError:
                previous = {}
            if previous.get("params") == params and not previous.get("error"):
                log.info("clearing: %s already finished (bench.resume=true): not rerun", run_dir)
                return _job_output(previous, skipped=True)
        resources: dict[str, float] = {}
        if bcfg.isolate:
            summary, resources = run_episode_isolated(episode_cfg, run_dir)
        else:
            summary = run_episode_recorded(episode_cfg, run_dir).to_dict()
    except Exception as exc:
        # Recorded as a failed episode (results.csv / results.md), then raised: the sweep reports
        # the job as failed and goes on (tcf.app), a single run exits non-zero.
        from tcf.cli.run import write_missing_report

        write_missing_report(cfg, run_dir)  # a child process that died wrote none
        record = {"params": params, "scene": _scene_name(run_dir), "summary": failed_summary(run_dir, exc),
                  "iterations": _iteration_times(run_dir / "trace.json"), "target_object": bcfg.target_object,
                  "actions_to_target": None, "error": f"{type(exc).__name__}: {exc}", "worker": worker}
        write_json_atomic(job_path, record)
        raise
    record = {"params": params, "scene": _scene_name(run_dir), "summary": summary,
              "iterations": _iteration_times(run_dir / "trace.json"),
              "target_object": bcfg.target_object,
              "actions_to_target": actions_to_target(run_dir / "trace.json", bcfg.target_object), "worker": worker,
              "resources": resources}
    write_json_atomic(job_path, record)
    done = len(list(run_dir.parent.glob(f"*/{JOB_FILE}")))
    log.info("clearing: job finished (%d finished in %s)", done, run_dir.parent)
    return _job_output(record, skipped=False)


def _scene_name(run_dir: Path) -> str:
    import yaml

    try:
        return str((yaml.safe_load((run_dir / "scene.yaml").read_text()) or {}).get("name", ""))
    except (OSError, yaml.YAMLError):
        return ""


def _job_output(record: dict[str, Any], skipped: bool) -> dict[str, Any]:
    p, s = record["params"], record["summary"]
    m = s["metrics"]
    header = ["strategy", "scene", "objects", "completion", "removed", "grasps", "pushes", "backtracks", "seconds"]
    row = [p["strategy"], record.get("scene", ""), s["objects_initial"], m["completion"], m["objects_removed"],
           m["grasps"], m["pushes"], m["backtracks"], round(float(s["times"].get("total", 0.0)), 1)]
    figures = {**p, "scene": record.get("scene", ""), "objects": s["objects_initial"], "skipped": skipped,
               "stop_reason": s["stop_reason"], **m, "worker": record.get("worker", {})}
    return {"table": format_table(header, [row]), "figures": figures}


# --- aggregation -------------------------------------------------------------------------------


#: Stop reasons of an episode that failed rather than ended by its rules (besides ``error: ...``).
FAILED_STOPS = ("time_limit",)


def failure_of(record: dict[str, Any]) -> str:
    """Why a clearing job's episode failed ("" when it did not): its error, or a time-limit stop."""
    if record.get("error"):
        return str(record["error"])
    stop = str(record.get("summary", {}).get("stop_reason", ""))
    if stop.startswith("error") or stop in FAILED_STOPS:
        detail = record.get("summary", {}).get("stop_detail")
        return f"{stop}: {detail}" if detail else stop
    return ""


def row_of(record: dict[str, Any], job_dir: Path) -> dict[str, Any]:
    """One ``results.csv`` row: parameters, status (``ok`` / ``failed`` and why), metrics and times of one episode."""
    p, s = record["params"], record["summary"]
    m, t, st = s["metrics"], s["times"], s.get("sim_times", {})
    failure = failure_of(record)
    row: dict[str, Any] = {**p, "scene": record.get("scene", ""), "objects": s["objects_initial"],
                           "status": "failed" if failure else "ok", "failure": failure}
    row.update({k: m.get(k) for k in METRICS})  # .get: a record written before a metric was added
    row.update(stop_reason=s["stop_reason"], iterations=s["iterations"],
               actions_to_target=record.get("actions_to_target"))
    for k in SUBSYSTEMS:
        row[f"time_{k}"] = float(t.get(k, 0.0))
    row["time_total"] = float(t.get("total", 0.0))
    row["sim_execution"] = float(st.get("execution", s.get("sim_time", 0.0)))
    row["job_dir"] = str(job_dir)
    return row


def job_records(sweep_dir: Path) -> list[tuple[Path, dict[str, Any]]]:
    """(job folder, ``clearing_job.json``) of every finished clearing job under ``sweep_dir``, by path."""
    out = []
    for path in sorted(Path(sweep_dir).rglob(JOB_FILE)):
        try:
            out.append((path.parent, json.loads(path.read_text())))
        except (OSError, ValueError) as exc:
            log.warning("skipping %s: %s", path, exc)
    return out


def collect(sweep_dir: Path) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """(rows, their records) of every finished clearing job under ``sweep_dir``."""
    pairs = job_records(sweep_dir)
    return [row_of(record, folder) for folder, record in pairs], [record for _, record in pairs]


def mean_std(values: Sequence[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (ddof 1, as Table 7.1; 0 for one value); NaN when empty."""
    vals = [float(v) for v in values if v is not None]
    if not vals:
        return math.nan, math.nan
    return statistics.fmean(vals), (statistics.stdev(vals) if len(vals) > 1 else 0.0)


def fmt(ms: tuple[float, float], digits: int = 2) -> str:
    """``mean +- std`` (``-`` when there is no value)."""
    m, s = ms
    return "-" if math.isnan(m) else f"{m:.{digits}f} ± {s:.{digits}f}"


def _group_key(row: dict[str, Any]) -> tuple:
    objects = row["num_objects"] if row.get("num_objects") is not None else row["objects"]
    return (row["strategy"], row["planner"], row["robot"], int(objects), str(row.get("scene_set") or ""))


def summarize(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per (strategy, planner, robot, objects, scene set): episodes, failed episodes, completion rate and mean +- std of the metrics.

    The completion rate is over every episode (a failed one did not complete); the means are
    over the episodes that did not fail (a crashed or cut-off episode's counts are partial).
    """
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for row in rows:
        groups.setdefault(_group_key(row), []).append(row)
    out = []
    for key in sorted(groups, key=lambda k: (k[4], k[3], str(k[0]), str(k[1]), str(k[2]))):
        g = groups[key]
        measured = [r for r in g if r.get("status", "ok") == "ok"]
        entry: dict[str, Any] = {"strategy": key[0], "planner": key[1], "robot": key[2], "objects": key[3], "scene_set": key[4],
                                 "episodes": len(g), "failed": len(g) - len(measured),
                                 "completion_rate": sum(bool(r["completion"]) for r in g) / len(g)}
        for k in (*(k for k in METRICS if k != "completion"), "iterations", "time_total", "sim_execution",
                  "actions_to_target"):
            entry[k] = mean_std([r[k] for r in measured])
        for k in SUBSYSTEMS:
            entry[f"time_{k}"] = mean_std([r[f"time_{k}"] for r in measured])
        # The thesis's subsystems, over the episodes that finished correctly (Table 7.1's rule).
        ok = [r for r in measured if r["completion"]]
        entry["completed"] = len(ok)
        entry["t71"] = {
            "actions": mean_std([r["actions"] for r in ok]),
            "perception": mean_std([r["time_capture"] + r["time_perception"] + r["time_state"] for r in ok]),
            "planning": mean_std([r["time_planning"] + r["time_reachability"] for r in ok]),
            "execution": mean_std([r["time_execution"] for r in ok]),
            "execution_sim": mean_std([r["sim_execution"] for r in ok]),
            "total": mean_std([r["time_total"] for r in ok]),
            "backtracks": mean_std([r["backtracks"] for r in ok]),
        }
        out.append(entry)
    return out


def _varying(summary: list[dict[str, Any]], key: str) -> bool:
    return len({e[key] for e in summary}) > 1


def markdown(summary: list[dict[str, Any]], reference: str | None, sweep_dir: Path,
             failed: list[dict[str, Any]] | None = None) -> str:
    """``results.md``: the strategies table, Table 7.1 in our numbers, the thesis's beside them, and
    the ``failed`` rows (``results.csv`` rows with ``status`` failed) with their reasons."""
    extra = [k for k in ("scene_set", "planner", "robot") if _varying(summary, k)]
    lines = [f"# Table clearing results: {sweep_dir}", "",
             f"{sum(e['episodes'] for e in summary)} episodes, {sum(e['failed'] for e in summary)} failed. "
             "Mean ± sample std over the episodes of each row that did not fail (the completion rate counts "
             "failed episodes as not completed); times are wall-clock seconds, `sim exec` simulated seconds. "
             "Metrics are defined in the README.", ""]
    head = ["objects", "strategy", *extra, "episodes", "failed", "completion", "removed", "actions", "grasps", "pushes",
            "grasp success", "efficiency", "backtracks", "replans", "lost", "total [s]",
            *(["actions to target"] if any(not math.isnan(e["actions_to_target"][0]) for e in summary) else [])]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for e in summary:
        cells = [str(e["objects"]), e["strategy"], *[str(e[k]) for k in extra], str(e["episodes"]), str(e["failed"]),
                 f"{100 * e['completion_rate']:.0f}%", fmt(e["objects_removed"]), fmt(e["actions"]), fmt(e["grasps"]),
                 fmt(e["pushes"]), fmt(e["grasp_success_rate"]), fmt(e["action_efficiency"]), fmt(e["backtracks"]),
                 fmt(e["replans"]), fmt(e["objects_lost"]), fmt(e["time_total"], 1)]
        if head[-1] == "actions to target":
            cells.append(fmt(e["actions_to_target"]))
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "## Table 7.1 (episodes that finished correctly: every object in the bin)", "",
              "Thesis subsystems: perception = capture + perception + state generation; planning = planning + "
              "reachability (IK); execution wall-clock (ours: simulation compute) and simulated (the thesis: a real arm).", ""]
    head = ["objects", "strategy", *extra, "completed", "actions", "perception [s]", "planning [s]", "execution [s]",
            "sim execution [s]", "total [s]", "backtracks"]
    if reference == "thesis_table_7_1":
        head += ["thesis actions", "thesis perception [s]", "thesis planning [s]", "thesis execution [s]",
                 "thesis total [s]", "thesis backtracks"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for e in summary:
        t = e["t71"]
        cells = [str(e["objects"]), e["strategy"], *[str(e[k]) for k in extra], f"{e['completed']}/{e['episodes']}",
                 fmt(t["actions"]), fmt(t["perception"]), fmt(t["planning"]), fmt(t["execution"]),
                 fmt(t["execution_sim"]), fmt(t["total"]), fmt(t["backtracks"])]
        if reference == "thesis_table_7_1":
            ref = THESIS_TABLE_7_1.get(e["objects"])
            if ref:
                cells += [fmt(ref[k]) for k in ("actions", "perception", "planning", "execution", "total")]  # type: ignore[arg-type]
                cells.append(f"{ref['backtracks']:.2f}")
            else:
                cells += ["-"] * 6
        lines.append("| " + " | ".join(cells) + " |")
    if failed:
        lines += ["", "## Failed episodes", "",
                  "Not in the means above: a time limit or an error ended them (the job's folder has its "
                  "summary.json, and error.txt when it raised).", "",
                  "| job | strategy | objects | seed | failure |", "|---|---|---|---|---|"]
        for r in failed:
            job = Path(str(r["job_dir"]))
            try:
                job = job.relative_to(sweep_dir)
            except ValueError:
                pass
            reason = " ".join(str(r["failure"]).split()).replace("|", "\\|")
            lines.append(f"| {job} | {r['strategy']} | {r.get('num_objects') or r['objects']} | {r['seed']} | {reason} |")
    return "\n".join(lines) + "\n"


def plot(rows: list[dict[str, Any]], records: list[dict[str, Any]], summary: list[dict[str, Any]], out_dir: Path) -> list[str]:
    """The three plots (PNG, matplotlib's Agg backend); returns their file names."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    written = []
    strategies = sorted({e["strategy"] for e in summary})
    # One series per strategy, and per scene set when the sweep has several (experiment=density).
    series = sorted({(e["scene_set"], e["strategy"]) for e in summary})
    label = {k: (k[1] if not _varying(summary, "scene_set") else f"{k[0]}: {k[1]}") for k in series}
    fig, ax = plt.subplots(figsize=(6, 4))
    for key in series:
        es = [e for e in summary if (e["scene_set"], e["strategy"]) == key]
        xs = [e["objects"] for e in es]
        ax.errorbar(xs, [e["actions"][0] for e in es], yerr=[e["actions"][1] for e in es], marker="o", capsize=3,
                    label=label[key])
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("objects")
    ax.set_ylabel("actions per episode (mean ± std)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "actions_vs_objects.png", dpi=120)
    plt.close(fig)
    written.append("actions_vs_objects.png")

    fig, ax = plt.subplots(figsize=(6, 4))
    sizes = sorted({e["objects"] for e in summary})
    width = 0.8 / max(len(series), 1)
    for k, key in enumerate(series):
        rate = {e["objects"]: e["completion_rate"] for e in summary if (e["scene_set"], e["strategy"]) == key}
        xs = [x + (k - (len(series) - 1) / 2) * width for x in sizes if x in rate]
        values = [100 * rate[x] for x in sizes if x in rate]
        # A 0 % bar is drawn 1 % high (and labelled): a measured zero must not look like no run.
        bars = ax.bar(xs, [max(v, 1.0) for v in values], width, label=label[key])
        ax.bar_label(bars, labels=[f"{v:.0f}%" for v in values], fontsize=7, padding=1)
    ax.set_xticks(sizes)
    ax.set_xlabel("objects")
    ax.set_ylabel("completion rate [%]")
    ax.set_ylim(0, 112)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out_dir / "completion_rate.png", dpi=120)
    plt.close(fig)
    written.append("completion_rate.png")

    # Fig. 7.7: mean seconds per subsystem at each iteration, one panel per strategy.
    fig, axes = plt.subplots(1, len(strategies), figsize=(5 * len(strategies), 4), squeeze=False)
    for ax, s in zip(axes[0], strategies):
        its = [rec.get("iterations", []) for rec, row in zip(records, rows) if row["strategy"] == s]
        n_it = max((len(i) for i in its), default=0)
        bottom = [0.0] * n_it
        for sub in SUBSYSTEMS:
            means = []
            for j in range(n_it):
                vals = [i[j][sub] for i in its if len(i) > j]
                means.append(statistics.fmean(vals) if vals else 0.0)
            ax.bar(range(n_it), means, bottom=bottom, label=sub)
            bottom = [b + m for b, m in zip(bottom, means)]
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(f"{s}: time per iteration")
        ax.set_xlabel("iteration")
        ax.set_ylabel("wall-clock s (mean over episodes)")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "time_per_iteration.png", dpi=120)
    plt.close(fig)
    written.append("time_per_iteration.png")
    return written


def aggregate(sweep_dir: Path, reference: str | None = None, plots: bool = True) -> dict[str, Any]:
    """Write ``results.csv``, ``results.md`` and the plots of the clearing jobs under ``sweep_dir``.

    Returns ``table`` (results.md's text), ``episodes``, ``failed`` (``job_dir`` and ``failure`` of
    each failed episode), ``results_csv``, ``results_md``, ``plots`` and ``groups`` (per strategy
    and size: episodes, failed, completion rate, mean actions).
    """
    sweep_dir = Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise ConfigError(f"sweep folder {sweep_dir} does not exist", "give the folder of a tcf-bench -m bench=clearing run")
    rows, records = collect(sweep_dir)
    if not rows:
        raise ConfigError(f"no {JOB_FILE} under {sweep_dir}", "run a sweep first: tcf-bench -m bench=clearing ...")
    csv_path = sweep_dir / "results.csv"
    with csv_path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    summary = summarize(rows)
    failed = [r for r in rows if r["status"] == "failed"]
    md = markdown(summary, reference, sweep_dir, failed)
    md_path = sweep_dir / "results.md"
    md_path.write_text(md)
    written = plot(rows, records, summary, sweep_dir) if plots else []
    from tcf.report.sweep import write_sweep_results

    html_path = write_sweep_results(sweep_dir, [Path(str(r["job_dir"])) for r in rows], md,
                                    [sweep_dir / p for p in written], title=f"tcf-bench clearing sweep: {sweep_dir.name}")
    groups = [{"strategy": e["strategy"], "scene_set": e["scene_set"], "planner": e["planner"], "robot": e["robot"],
               "objects": e["objects"],
               "episodes": e["episodes"], "failed": e["failed"], "completion_rate": round(e["completion_rate"], 4),
               "actions_mean": None if math.isnan(e["actions"][0]) else round(e["actions"][0], 3),
               **({} if math.isnan(e["actions_to_target"][0]) else
                  {"actions_to_target_mean": round(e["actions_to_target"][0], 3)})} for e in summary]
    return {"table": md, "episodes": len(rows), "failed": [{"job_dir": r["job_dir"], "failure": r["failure"]} for r in failed],
            "results_csv": str(csv_path), "results_md": str(md_path), "results_html": str(html_path),
            "plots": [str(sweep_dir / p) for p in written], "groups": groups}


def _quiet_ray() -> None:
    """Shut a local Ray down before the aggregate is printed: Ray forwards the jobs' output to the
    driver asynchronously, and lines arriving later would follow the result line."""
    import sys

    ray = sys.modules.get("ray")
    if ray is not None and ray.is_initialized():
        ray.shutdown()


class AggregateCallback(HydraCallback):  # type: ignore[misc]
    """Hydra callback (conf/bench.yaml): after a ``tcf-bench -m`` sweep, aggregate its clearing jobs.

    Runs in the launching process with every launcher (basic, joblib, ray, submitit); prints
    the aggregate table and, as the last stdout line, its JSON. A sweep without clearing
    jobs is left alone.
    """

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from tcf.app import emit_result

        sweep_dir = Path(str(config.hydra.sweep.dir))
        if not sweep_dir.is_dir() or not any(sweep_dir.rglob(JOB_FILE)):
            return
        bench = config.get("bench") or {}
        try:
            out = aggregate(sweep_dir, bench.get("reference"), bool(bench.get("plots", True)))
        except Exception as exc:  # never turn a finished sweep into a crash
            log.error("clearing: could not aggregate %s: %s", sweep_dir, exc)
            return
        _quiet_ray()
        print(out["table"])
        log.info("clearing: aggregated %d episodes into %s", out["episodes"], out["results_md"])
        emit_result({"command": "tcf-bench", "bench": "clearing", "aggregate": True,
                     **{k: v for k, v in out.items() if k != "table"}, "run_dir": str(sweep_dir.resolve())})
