"""Sweeps survive a failed job (issue 7), run as a user runs them.

Tiny 2-job sweeps (a 2-object scene, one iteration) in which one job is made to fail by its
config: a robot model that does not exist (``robot.urdf=/nonexistent/panda.urdf``: the job
raises) or an impossible episode limit (``loop.episode_time_limit=0.001``: the episode stops by its rule).
What is documented (README "Time limits", ``tcf.app``, ``tcf.bench.clearing``):

- every job runs; a job that raises is reported as one stderr line naming its overrides, its
  folder gets ``summary.json`` (``stop_reason`` ``error: ...``) and ``error.txt``;
- ``tcf-bench``'s aggregation still runs: the failed episode is a ``failed`` row of
  ``results.csv`` with its reason, and is listed in ``results.md``;
- the sweep exits 1 when a job raised (one final line ``K of N sweep jobs failed``), 0 when
  every job returned (an episode cut by its time limit is a failed row, not a failed job);
- rerunning a ``tcf-bench`` sweep reruns the failed job only.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.ik]

QUIET = ("loop.max_iterations=1", "loop.images=false", "output.images=false", "output.cloud=false")
TINY_TCF = ("scene.num_objects=2", *QUIET)
TINY_BENCH = ("bench=clearing", "bench.num_objects=2", "bench.plots=false", *QUIET)
JOB_1_RAISES = "robot.urdf=franka_panda/panda.urdf,/nonexistent/panda.urdf"  # job 1 cannot build its robot


def rows(sweep: Path) -> list[dict[str, str]]:
    return list(csv.DictReader((sweep / "results.csv").open()))


def error_lines(stderr: str, prog: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.startswith(f"{prog}: error:")]


def test_tcf_sweep_basic_launcher_runs_past_a_job_that_raises(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    out = tcf_cli("tcf", "-m", JOB_1_RAISES, *TINY_TCF, f"hydra.sweep.dir={sweep}", timeout=600)
    assert out.returncode == 1, out.stderr[-3000:]
    errors = error_lines(out.stderr, "tcf")
    assert len(errors) == 2, errors  # the job's own line, then the sweep's
    assert errors[0].startswith("tcf: error: job #1 (") and "robot.urdf=/nonexistent/panda.urdf" in errors[0]
    assert "URDF '/nonexistent/panda.urdf' does not exist" in errors[0] and "fix:" in errors[0]
    assert errors[1].startswith("tcf: error: 1 of 2 sweep jobs failed")
    assert "Traceback" not in out.stderr

    ok = json.loads((sweep / "0" / "summary.json").read_text())
    assert ok["stop_reason"] == "iteration_cap" and ok["iterations"] == 1
    failed = json.loads((sweep / "1" / "summary.json").read_text())
    assert failed["stop_reason"].startswith("error: RobotError") and "panda.urdf" in failed["stop_reason"]
    assert "Traceback" in (sweep / "1" / "error.txt").read_text()
    # One JSON line per job on stdout, the failed one saying so, then the sweep's aggregate line.
    lines = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    assert [bool(line.get("failed")) for line in lines[:-1]] == [False, True]
    assert lines[-1]["sweep"] is True and lines[-1]["jobs"] == 2 and lines[-1]["failed"] == 1


def test_bench_sweep_joblib_records_the_failed_job_and_reruns_only_it(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "joblib"
    args = ("-m", *TINY_BENCH, JOB_1_RAISES, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
            f"hydra.sweep.dir={sweep}")
    out = tcf_cli("tcf-bench", *args, timeout=600)
    assert out.returncode == 1, out.stderr[-3000:]
    assert error_lines(out.stderr, "tcf-bench")[-1].startswith("tcf-bench: error: 1 of 2 sweep jobs failed")
    # The aggregation ran: the last stdout line is its JSON, with the failed episode.
    assert out.result["aggregate"] is True and out.result["episodes"] == 2
    assert len(out.result["failed"]) == 1 and "panda.urdf" in out.result["failed"][0]["failure"]
    table = {r["job_dir"].rsplit("/", 1)[-1]: r for r in rows(sweep)}
    assert table["0"]["status"] == "ok" and table["0"]["failure"] == ""
    assert table["1"]["status"] == "failed" and "RobotError" in table["1"]["failure"]
    assert table["1"]["stop_reason"].startswith("error: RobotError")
    md = (sweep / "results.md").read_text()
    assert "2 episodes, 1 failed" in md and "## Failed episodes" in md and "panda.urdf" in md
    assert json.loads((sweep / "1" / "summary.json").read_text())["stop_reason"].startswith("error:")

    again = tcf_cli("tcf-bench", *args, timeout=600)  # the finished job is kept, the failed one rerun
    assert again.returncode == 1
    assert (again.stderr + again.stdout).count("not rerun") == 1
    assert again.result["episodes"] == 2 and len(again.result["failed"]) == 1


def test_bench_sweep_episode_time_limit_is_a_failed_row_not_a_failed_job(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "limit"
    out = tcf_cli("tcf-bench", "-m", *TINY_BENCH, "loop.episode_time_limit=900,0.001", f"hydra.sweep.dir={sweep}",
                  timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.result["aggregate"] is True and out.result["episodes"] == 2
    table = {r["job_dir"].rsplit("/", 1)[-1]: r for r in rows(sweep)}
    assert table["0"]["status"] == "ok"
    assert table["1"]["status"] == "failed" and table["1"]["failure"].startswith("time_limit")
    assert json.loads((sweep / "1" / "summary.json").read_text())["stop_reason"] == "time_limit"
    assert "## Failed episodes" in (sweep / "results.md").read_text()
