"""One ``tcf-bench -m bench=clearing`` sweep on every launcher, as a user runs it (issue 19).

The sweep: 4 tiny jobs (``seed=0,1`` x ``faults.abort_at_iteration=-1,0``: a 2-object clutter,
one iteration), of which jobs #1 and #3 abort their episode's process at its first capture
(``os.abort()``, as a segfault or an out-of-memory kill ends a process). On the basic launcher,
joblib, a real two-node Ray cluster on this machine (``ray start --head`` and a second ``ray
start --address=...``, loopback addresses and free ports, stopped at teardown) and submitit's
local mode:

- the two aborting jobs are failed rows of ``results.csv`` with their reason (SIGABRT), the
  other two ran, the aggregate is written, the sweep ends with ``2 of 4 sweep jobs failed``
  and exit 1;
- ``results.csv`` is the same on every launcher, timings (and the job folders' paths) aside;
- on the Ray cluster, every job records the Ray node it ran on, and both nodes ran jobs;
- rerunning the sweep (``bench.resume=true``, the default) reruns the failed and the missing
  jobs only.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Iterator

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.ik]

TINY = ("bench=clearing", "bench.num_objects=2", "bench.plots=false", "loop.max_iterations=1", "loop.images=false",
        "output.images=false", "output.cloud=false")
SWEEP = ("seed=0,1", "faults.abort_at_iteration=-1,0")  # jobs #1 and #3 abort
ABORTING = {"1", "3"}


BIN = Path(sys.executable).parent


def run_sweep(cli: Callable[..., Any], sweep: Path, *launcher: str, timeout: float = 600) -> Any:
    """The 4-job sweep into ``sweep`` with the given launcher overrides (``cli``: the tcf_cli fixture)."""
    return cli("tcf-bench", "-m", *TINY, *SWEEP, *launcher, f"hydra.sweep.dir={sweep}",
               env={"RAY_USAGE_STATS_ENABLED": "0"}, timeout=timeout)


def comparable_rows(sweep: Path) -> list[dict[str, str]]:
    """``results.csv`` without the timings, the job folder as its name in the sweep."""
    rows = []
    for row in csv.DictReader((sweep / "results.csv").open()):
        row = {k: v for k, v in row.items() if not k.startswith("time_")}
        row["job_dir"] = str(Path(row["job_dir"]).relative_to(sweep))
        rows.append(row)
    return sorted(rows, key=lambda r: r["job_dir"])


def check_sweep(out: Any, sweep: Path) -> list[dict[str, str]]:
    """The documented outcome of the sweep; returns its comparable rows."""
    assert out.returncode == 1, out.stderr[-3000:]
    errors = [line for line in out.stderr.splitlines() if line.startswith("tcf-bench: error:")]
    assert errors and errors[-1].startswith("tcf-bench: error: 2 of 4 sweep jobs failed"), out.stderr[-3000:]
    assert "Traceback" not in out.stderr
    assert out.result is not None and out.result["aggregate"] is True and out.result["episodes"] == 4
    rows = comparable_rows(sweep)
    assert (sweep / "results.md").is_file() and "4 episodes, 2 failed" in (sweep / "results.md").read_text()
    assert {r["job_dir"] for r in rows if r["status"] == "failed"} == ABORTING
    for r in rows:
        if r["job_dir"] in ABORTING:
            assert r["failure"].startswith("EpisodeProcessDied: the episode's process was killed by SIGABRT"), r
        else:
            assert r["status"] == "ok" and r["stop_reason"] == "iteration_cap" and r["iterations"] == "1", r
    assert not (sweep / ".tcf_sweep").exists()  # the jobs' reports were read and removed
    return rows


def job_records(sweep: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in sweep.glob("*/clearing_job.json")}


@pytest.fixture(scope="module")
def basic_sweep(tcf_cli_module, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict[str, str]]]:
    """The sweep on the basic launcher (one job after the other): the reference."""
    sweep = tmp_path_factory.mktemp("basic") / "sweep"
    return sweep, check_sweep(run_sweep(tcf_cli_module, sweep), sweep)


def test_basic_launcher_survives_dying_episodes(basic_sweep: tuple[Path, list[dict[str, str]]]) -> None:
    sweep, rows = basic_sweep
    records = job_records(sweep)
    assert all(r["worker"]["pid"] and r["worker"]["host"] for r in records.values())
    assert "os.abort" in (sweep / "1" / "tcf-bench.log").read_text()  # the child logged into the job's log
    assert "Traceback" in (sweep / "1" / "error.txt").read_text()


def test_joblib_survives_dying_episodes_with_the_same_results(tcf_cli, basic_sweep, tmp_path: Path) -> None:
    sweep = tmp_path / "joblib"
    rows = check_sweep(run_sweep(tcf_cli, sweep, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2"), sweep)
    assert rows == basic_sweep[1]


def test_submitit_local_survives_dying_episodes_with_the_same_results(tcf_cli, basic_sweep, tmp_path: Path) -> None:
    sweep = tmp_path / "submitit"
    rows = check_sweep(run_sweep(tcf_cli, sweep, "hydra/launcher=submitit_local", "hydra.launcher.timeout_min=10"), sweep)
    assert rows == basic_sweep[1]
    assert all(r["worker"].get("submitit_job_id") for r in job_records(sweep).values())


def _free_ports(n: int) -> list[int]:
    """``n`` distinct free TCP ports on 127.0.0.1 (held open together, so they differ)."""
    socks = []
    try:
        for _ in range(n):
            s = socket.socket()
            s.bind(("127.0.0.1", 0))
            socks.append(s)
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


def _node_args(ports: list[int]) -> list[str]:
    """The per-node ports of ``ray start`` (all chosen, none of Ray's fixed defaults)."""
    return ["--node-ip-address=127.0.0.1", "--num-cpus=1", "--object-store-memory=80000000", "--disable-usage-stats",
            f"--node-manager-port={ports[0]}", f"--object-manager-port={ports[1]}",
            f"--dashboard-agent-listen-port={ports[2]}", f"--dashboard-agent-grpc-port={ports[3]}",
            f"--runtime-env-agent-port={ports[4]}", f"--metrics-export-port={ports[5]}",
            "--worker-port-list=" + ",".join(map(str, ports[6:]))]


def _stop(procs: list[subprocess.Popen]) -> None:
    """Stop the ``ray start --block`` processes and every process of their sessions (by process group id)."""
    for proc in procs:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + 5  # `ray start --block` often needs a SIGKILL anyway
    for proc in procs:
        try:
            proc.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass
    for proc in procs:  # what SIGTERM left (raylet, workers, the episodes they started)
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(timeout=10)


@pytest.fixture(scope="module")
def ray_cluster() -> Iterator[tuple[str, set[str]]]:
    """A Ray head and a worker node on 127.0.0.1 (1 CPU each): (its address, the two node ids); always stopped."""
    ray = str(BIN / "ray")
    temp = Path(tempfile.mkdtemp(prefix="tcfray", dir="/tmp"))  # short: Ray's socket paths live under it
    ports = _free_ports(2 + 2 * 22)
    address = f"127.0.0.1:{ports[0]}"
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    env.pop("RAY_ADDRESS", None)
    procs: list[subprocess.Popen] = []
    logs = [temp / "head.log", temp / "worker.log"]
    try:
        head = [ray, "start", "--head", "--block", f"--port={ports[0]}", f"--ray-client-server-port={ports[1]}",
                "--include-dashboard=false", f"--temp-dir={temp}", *_node_args(ports[2:24])]
        worker = [ray, "start", "--block", f"--address={address}", *_node_args(ports[24:46])]
        for cmd, log in zip((head, worker), logs):
            procs.append(subprocess.Popen(cmd, stdout=log.open("w"), stderr=subprocess.STDOUT, env=env,
                                          start_new_session=True))
            wait_for = time.monotonic() + 120
            while "Ray runtime started" not in log.read_text():
                assert procs[-1].poll() is None, f"{cmd[1:3]} exited: {log.read_text()[-2000:]}"
                assert time.monotonic() < wait_for, f"Ray did not start within 120 s: {log.read_text()[-2000:]}"
                time.sleep(0.5)
        probe = ("import ray, time, json\n"
                 f"ray.init(address='{address}', logging_level='ERROR')\n"
                 "t = time.monotonic()\n"
                 "while len([n for n in ray.nodes() if n['Alive']]) < 2 and time.monotonic() - t < 60: time.sleep(0.5)\n"
                 "print(json.dumps(sorted(n['NodeID'] for n in ray.nodes() if n['Alive'])))\n")
        out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, timeout=120)
        nodes = set(json.loads(out.stdout.strip().splitlines()[-1])) if out.returncode == 0 else set()
        assert len(nodes) == 2, f"the Ray cluster has {len(nodes)} live node(s): {out.stderr[-2000:]}"
        yield address, nodes
    finally:
        _stop(list(reversed(procs)))
        shutil.rmtree(temp, ignore_errors=True)


def test_ray_cluster_two_nodes_survives_dying_episodes_with_the_same_results(
        tcf_cli, basic_sweep, ray_cluster: tuple[str, set[str]], tmp_path: Path) -> None:
    address, nodes = ray_cluster
    sweep = tmp_path / "ray"
    out = run_sweep(tcf_cli, sweep, "hydra/launcher=ray", f"hydra.launcher.ray.init.address={address}",
                    "+hydra.launcher.ray.remote.scheduling_strategy=SPREAD", timeout=900)
    rows = check_sweep(out, sweep)
    assert rows == basic_sweep[1]
    ran_on = {job: r["worker"].get("ray_node_id") for job, r in job_records(sweep).items()}
    assert set(ran_on) == {"0", "1", "2", "3"} and set(ran_on.values()) == nodes, ran_on


def test_resume_reruns_only_the_failed_and_the_missing_jobs(tcf_cli, basic_sweep, tmp_path: Path) -> None:
    sweep = tmp_path / "resumed"
    shutil.copytree(basic_sweep[0], sweep)
    (sweep / "0" / "clearing_job.json").unlink()  # as if job #0 had been interrupted
    before = job_records(sweep)
    out = run_sweep(tcf_cli, sweep)
    rows = check_sweep(out, sweep)
    assert rows == basic_sweep[1]  # job #0 ran again (its record is back), the same episode
    assert (out.stdout + out.stderr).count("not rerun") == 1  # job #2 only
    after = job_records(sweep)
    assert after["2"] == before["2"]  # kept as it was
    assert {k: after[k]["worker"]["pid"] for k in ("1", "3")} != {k: before[k]["worker"]["pid"] for k in ("1", "3")}


def test_slurm_preset_composes_with_the_settings_a_user_changes(tcf_cli) -> None:
    out = tcf_cli("tcf-bench", *TINY, "hydra/launcher=slurm", "hydra.launcher.partition=cpu",
                      "hydra.launcher.timeout_min=20", "hydra.launcher.cpus_per_task=2",
                      "hydra.launcher.array_parallelism=8", "--cfg", "hydra", "-p", "hydra.launcher")
    assert out.returncode == 0, out.stderr[-2000:]
    assert "hydra_submitit_launcher.submitit_launcher.SlurmLauncher" in out.stdout
    for line in ("partition: cpu", "timeout_min: 20", "cpus_per_task: 2", "array_parallelism: 8", "mem_gb: 2"):
        assert line in out.stdout.splitlines(), (line, out.stdout)


def test_ray_preset_leaves_the_object_store_to_a_running_cluster(tcf_cli) -> None:
    local = tcf_cli("tcf-bench", "hydra/launcher=ray", "--cfg", "hydra", "-p", "hydra.launcher.ray.init", "--resolve")
    cluster = tcf_cli("tcf-bench", "hydra/launcher=ray", "hydra.launcher.ray.init.address=127.0.0.1:1",
                          "--cfg", "hydra", "-p", "hydra.launcher.ray.init", "--resolve")
    assert local.returncode == 0 and cluster.returncode == 0, local.stderr + cluster.stderr
    assert "object_store_memory: 78643200" in local.stdout and "object_store_memory: null" in cluster.stdout
    assert "deprecated" not in local.stderr + cluster.stderr


def test_a_bad_override_of_one_job_stops_the_sweep_before_any_job_runs(tcf_cli, tmp_path: Path) -> None:
    # Hydra's sweeper composes every job's config before it launches any (on every launcher): a
    # typo in one value is one line naming it, and no episode ran for nothing.
    sweep = tmp_path / "bad"
    out = tcf_cli("tcf-bench", "-m", *TINY, "seed=0,1", "loop.max_iterations=1,abc", f"hydra.sweep.dir={sweep}")
    assert out.returncode == 1
    errors = [line for line in out.stderr.splitlines() if line.startswith("tcf-bench: error:")]
    assert errors == [errors[0]] and "bad override 'loop.max_iterations=abc'" in errors[0] and "fix:" in errors[0]
    assert not list(sweep.glob("*/clearing_job.json"))
