"""Progress (issue 18 item 5) as a user sees it: a 4-job ``tcf-bench -m`` sweep shows k/N finished,
the failures so far and an ETA on a terminal (a pseudo-terminal here), and nothing when stderr is
not a terminal (CI logs) or with ``output.progress=false``. The counting is unit-tested.
"""

from __future__ import annotations

import fcntl
import json
import os
import pty
import select
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from tcf import progress

BIN = Path(sys.executable).parent
# Four cheap jobs: state generation of 2-object clutter scenes, one seed, one backend.
SWEEP = ("-m", "bench=state", "bench.sizes=[2]", "bench.seeds=[0]", "bench.repetitions=1", "bench.collision=[coal]",
         "bench.query_repetitions=10", "seed=0,1,2,3")


def run_on_a_terminal(args: list[str], cwd: Path, timeout: float = 600) -> tuple[int, str, str]:
    """Run ``args`` with stderr on a pseudo-terminal; (exit code, what the terminal showed, stdout)."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 160, 0, 0))  # 40 rows, 160 columns
    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    with open(cwd / "stdout.txt", "wb") as out:
        proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=out, stderr=slave, cwd=cwd, env=env)
    os.close(slave)
    shown = bytearray()
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 0.5)
            if ready:
                try:
                    data = os.read(master, 65536)
                except OSError:  # EIO: the child closed the terminal
                    break
                if not data:
                    break
                shown += data
            elif proc.poll() is not None:
                break
        code = proc.wait(timeout=max(deadline - time.monotonic(), 1))
    finally:
        os.close(master)
        if proc.poll() is None:
            proc.kill()
    return code, shown.decode("utf-8", "replace"), (cwd / "stdout.txt").read_text()


@pytest.mark.slow
def test_four_job_sweep_shows_progress_on_a_terminal(tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    code, shown, stdout = run_on_a_terminal([str(BIN / "tcf-bench"), *SWEEP, f"hydra.sweep.dir={sweep}"], tmp_path)
    assert code == 0, shown[-3000:]
    assert "4/4 jobs finished" in shown and "0 failed" in shown, shown[-3000:]
    assert "0/4 jobs finished" in shown  # the bar is up before the first job ends
    assert "<" in shown  # elapsed<remaining: the ETA
    assert "jobs finished" not in stdout  # stdout keeps its result lines only
    assert json.loads(stdout.strip().splitlines()[-1])["bench"] == "state"


@pytest.mark.slow
def test_no_progress_when_stderr_is_not_a_terminal(tcf_cli, tmp_path: Path) -> None:
    out = tcf_cli("tcf-bench", *SWEEP, f"hydra.sweep.dir={tmp_path / 'sweep'}", timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "jobs finished" not in out.stderr and "jobs finished" not in out.stdout


def test_progress_is_off_with_output_progress_false_or_without_a_terminal() -> None:
    class Tty:
        def isatty(self) -> bool:
            return True

    on = OmegaConf.create({"output": {"progress": True}})
    off = OmegaConf.create({"output": {"progress": False}})
    assert progress.enabled(on, Tty()) and not progress.enabled(off, Tty())
    assert not progress.enabled(on, open(os.devnull, "w"))  # noqa: SIM115 - a file is no terminal


def test_sweep_size_is_the_cartesian_product() -> None:
    cfg = OmegaConf.create({"hydra": {"sweeper": {"params": {"bench.num_objects": "3,5"}},
                                      "overrides": {"task": ["seed=0,1,2", "strategy=symbolic"]}}})
    assert progress.sweep_size(cfg) == 6


def test_sweep_progress_counts_reports_and_failures(tmp_path: Path, monkeypatch) -> None:
    """The bar counts the jobs' report files as they appear (any launcher writes them into the sweep folder)."""
    monkeypatch.setattr(sys, "stderr", open(os.devnull, "w"))  # noqa: SIM115 - tqdm writes somewhere
    bar = progress.SweepProgress(tmp_path, total=3, desc="test", poll=0.01).start()
    (tmp_path / "0.json").write_text(json.dumps({"job": 0, "failed": False}))
    (tmp_path / "1.json").write_text(json.dumps({"job": 1, "failed": True}))
    deadline = time.monotonic() + 10
    while bar.finished < 2 and time.monotonic() < deadline:
        time.sleep(0.02)
    bar.stop()
    assert bar.finished == 2 and sum(bar._seen.values()) == 1


def test_a_benchmark_shows_its_rows_on_a_terminal(tmp_path: Path) -> None:
    """A single benchmark run (no sweep) counts its own work: here bench=planning's two rows."""
    args = [str(BIN / "tcf-bench"), "bench=planning", "bench.sizes=[3,4]", "bench.subgoal_sizes=[]", "bench.states=1",
            "bench.planners=[native]", f"hydra.run.dir={tmp_path / 'run'}"]
    code, shown, stdout = run_on_a_terminal(args, tmp_path)
    assert code == 0, shown[-3000:]
    assert "tcf-bench planning: 2/2 rows finished" in shown, shown[-3000:]
    assert "tcf-bench planning: 0/2 rows finished" in shown  # counted when a row is done, not when it starts
    assert json.loads(stdout.strip().splitlines()[-1])["bench"] == "planning"
