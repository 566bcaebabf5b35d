"""``tcf``: the main Hydra app, one table-clearing episode (thesis Alg. 1).

It resolves the configured scene, loads it into the configured robot backend and runs the
decision loop (:func:`tcf.loop.run_episode`): capture, perceive, plan with backtracking,
execute, until the table is clear or a stop rule fires. It writes into the Hydra run
directory ``scene.yaml``, ``config.yaml``, the first capture (``cloud.ply``, ``rgb.png``,
``depth.png``, ``capture.json``), ``trace.json``, ``summary.json``, ``iter_NN.png``, the
planner files ``iter_NN/plan_KK/``, ``report.html`` and ``episode.gif`` (:mod:`tcf.report`). The last stdout line is a JSON object with the summary
and the run directory. An episode that raises (a time limit, a backend error) still leaves a
``summary.json`` whose ``stop_reason`` is ``error: <type>: <message>``.
"""

from __future__ import annotations

import json
import logging
import sys
import time
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from tcf.app import emit_result, hydra_app, run_dir_of_job
from tcf.signals import Terminated, stop_signals

log = logging.getLogger("tcf")


def failed_summary(run_dir: Path, exc: BaseException) -> dict:
    """``summary.json`` of an episode that raised: the loop's own when it wrote one, else a new one.

    The loop writes it (``stop_reason`` ``error: ...``, or ``terminated`` for a stop signal)
    once the robot backend is up; an error before that (the scene, the robot, the config)
    leaves none, so one is written here: every episode of a sweep has a summary saying how it
    ended.
    """
    from tcf.evaluation.episode import EpisodeSummary
    from tcf.trace import write_json_atomic

    path = Path(run_dir) / "summary.json"
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        pass
    summary = EpisodeSummary(stop_reason=f"error: {type(exc).__name__}: {exc}", run_dir=str(Path(run_dir).resolve()))
    if isinstance(exc, Terminated):
        summary.stop_reason, summary.stop_detail = "terminated", exc.name
    out = summary.to_dict()
    Path(run_dir).mkdir(parents=True, exist_ok=True)
    write_json_atomic(path, out)
    return out


def run_episode_recorded(cfg: DictConfig, run_dir: Path) -> Any:
    """:func:`tcf.loop.run_episode`, with a ``summary.json`` left behind when it raises."""
    from tcf.loop import run_episode

    # A summary from an earlier run in this folder (a rerun sweep job) must not pass for this one.
    (Path(run_dir) / "summary.json").unlink(missing_ok=True)
    try:
        return run_episode(cfg, run_dir)
    except (Exception, Terminated) as exc:
        failed_summary(run_dir, exc)
        write_missing_report(cfg, run_dir)
        raise


def write_missing_report(cfg: DictConfig, run_dir: Path) -> None:
    """``report.html`` of an episode that died before its loop wrote one (``output.report``)."""
    out = cfg.get("output")
    if (out is None or out.get("report", True)) and not (Path(run_dir) / "report.html").is_file():
        from tcf.report import write_report

        write_report(run_dir)


def episode_result(cfg: DictConfig, summary: dict, run_dir: Path, seconds: float) -> dict:
    """The result line of ``tcf``: the scene (its file as given for ``scene.file`` runs), the
    backends, the summary without its times, the wall-clock ``seconds`` and ``run_dir``."""
    scene_file = cfg.scene.get("file")
    return {
        "command": "tcf",
        "scene": str(scene_file) if scene_file else cfg.scene.name,
        "objects": summary.get("objects_initial"),
        "robot": cfg.robot.name,
        "sensor": cfg.sensor.name,
        **{k: v for k, v in summary.items() if k not in ("run_dir", "times")},
        "seconds": round(seconds, 3),
        "run_dir": str(run_dir.resolve()),
    }


def episode_task(cfg: DictConfig) -> dict:
    """Run one episode on the configured scene and print its summary.

    SIGTERM and SIGHUP end it as Ctrl-C does (:mod:`tcf.signals`): the trace with the running
    iteration and ``summary.json`` (``stop_reason`` ``terminated``) are written, the result
    line is printed, one stderr line says so, and the exit code is 128 + the signal number.
    """
    t_start = time.perf_counter()
    run_dir = run_dir_of_job()
    try:
        with stop_signals():
            summary = run_episode_recorded(cfg, run_dir).to_dict()
    except Terminated as exc:
        emit_result(episode_result(cfg, failed_summary(run_dir, exc), run_dir, time.perf_counter() - t_start))
        sys.stderr.write(f"tcf: {exc}: trace.json and summary.json (stop_reason terminated) are in {run_dir}\n")
        raise SystemExit(exc.exit_code) from None
    result = episode_result(cfg, summary, run_dir, time.perf_counter() - t_start)
    log.info("wrote %s", run_dir)
    emit_result(result)
    return result


main = hydra_app(episode_task, config_name="config", prog="tcf")


if __name__ == "__main__":
    main()
