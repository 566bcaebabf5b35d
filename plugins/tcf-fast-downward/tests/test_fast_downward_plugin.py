"""The fast_downward backend: registration, invocation, statuses, time limit, timings."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("up_fast_downward")

from tcf_fast_downward.config import FastDownwardConfig  # noqa: E402
from tcf_fast_downward.planner import FastDownwardPlanner, create, default_driver  # noqa: E402

from tcf.errors import ConfigError  # noqa: E402
from tcf.testing.planner_contract import thesis_fig_4_32_state  # noqa: E402
from tcf.planning.random_states import random_state  # noqa: E402
from tcf.symbolic import PlanResult  # noqa: E402
from tcf.planning.semantics import validate_plan  # noqa: E402
from tcf.registry import discover, to_dataclass  # noqa: E402

pytestmark = pytest.mark.fast_downward


def test_entry_point_registers_the_backend() -> None:
    registry = discover(autoload=True)
    spec = registry.get("planner", "fast_downward")
    assert spec.factory == "tcf_fast_downward.planner:create"
    assert spec.config is FastDownwardConfig
    assert spec.distribution == "tcf-fast-downward"
    assert not registry.missing_imports(spec)
    assert isinstance(registry.create("planner", {"name": "fast_downward"}), FastDownwardPlanner)


def test_entry_module_imports_nothing_heavy() -> None:
    code = (
        "import sys, tcf_fast_downward.plugin, tcf_fast_downward.config; "
        "print('unified_planning' in sys.modules, 'up_fast_downward' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_the_driver_ships_with_up_fast_downward() -> None:
    driver = default_driver()
    assert driver.name == "fast-downward.py" and driver.is_file()
    assert (driver.parent / "builds" / "release" / "bin" / "downward").is_file()


def test_command_line() -> None:
    p = create(FastDownwardConfig(time_limit=2.5, memory_limit_mb=512))
    cmd = p.command(Path("d.pddl"), Path("p.pddl"), Path("sas_plan"), Path("out.sas"))
    assert cmd[:2] == [sys.executable, str(default_driver())]
    assert cmd[cmd.index("--overall-time-limit") + 1] == "4s"  # whole CPU seconds, one above: a backstop
    assert cmd[cmd.index("--overall-memory-limit") + 1] == "512M"
    assert cmd[-3:] == ["--search-options", "--search", "astar(blind())"]
    alias = create(FastDownwardConfig(search="lama-first")).command(Path("d"), Path("p"), Path("s"), Path("o"))
    assert alias[alias.index("--alias") + 1] == "lama-first" and "--search" not in alias


def test_invalid_config_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="time_limit must be positive"):
        to_dataclass({"name": "fast_downward", "time_limit": 0}, FastDownwardConfig)
    with pytest.raises(ConfigError, match="search is empty"):
        FastDownwardConfig(search=" ")


def test_workdir_files_and_temporary_dir_removed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import tempfile

    state = thesis_fig_4_32_state()
    result = create(FastDownwardConfig()).plan(state, workdir=tmp_path / "work")
    assert result.status == "solved"
    work = tmp_path / "work"
    assert {p.name for p in work.iterdir()} >= {"domain.pddl", "problem.pddl", "planner.log", "sas_plan"}
    assert "astar(blind())" in (work / "planner.log").read_text()
    assert not (work / "output.sas").exists()
    # A private temporary folder: other processes' planner runs (pytest-xdist workers) use the shared one.
    private = tmp_path / "tmp"
    private.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(private))
    create(FastDownwardConfig()).plan(state)
    assert list(private.iterdir()) == []


def test_timings_split_translate_search_python() -> None:
    result = create(FastDownwardConfig()).plan(thesis_fig_4_32_state())
    assert isinstance(result, PlanResult)
    t = result.timings
    assert set(t) >= {"write", "subprocess", "translate", "search", "overhead", "python", "total"}
    assert t["translate"] + t["search"] <= t["subprocess"] + 1e-3
    assert t["subprocess"] <= t["total"] and result.time == t["total"]


@pytest.mark.parametrize("search", ["astar(hmax())", "lama-first"])
def test_other_searches(search: str) -> None:
    state = thesis_fig_4_32_state()
    result = create(FastDownwardConfig(search=search)).plan(state)
    assert result.status == "solved"
    assert validate_plan(state, result.plan) == result.cost
    if search == "astar(hmax())":  # admissible: optimal
        assert result.cost == 6


@pytest.mark.parametrize(
    ("search", "strips", "words"),
    [
        ("astar(lmcut())", False, "planner.strips=true"),  # LM-cut: no conditional effects or axioms
        ("astar(nosuchheuristic())", False, "check planner.search"),
        ("no-such-alias", False, "unknown alias"),
    ],
)
def test_failures_are_status_error_with_the_output(search: str, strips: bool, words: str) -> None:
    result = create(FastDownwardConfig(search=search, strips=strips)).plan(thesis_fig_4_32_state())
    assert result.status == "error" and result.plan is None
    assert words in result.output.splitlines()[0]
    assert len(result.output.splitlines()) > 1  # Fast Downward's own output follows


@pytest.mark.slow
def test_time_limit_is_enforced() -> None:
    state = random_state(14, 1)  # blind search needs > 10 s here
    limit = 1.0
    t0 = time.perf_counter()
    result = create(FastDownwardConfig(time_limit=limit)).plan(state)
    elapsed = time.perf_counter() - t0
    assert result.status == "timeout", result.output[:500]
    assert elapsed < limit + 2.0
    assert "planner.time_limit" in result.output


def test_timeout_kills_the_whole_process_group(tmp_path: Path) -> None:
    from tcf_fast_downward.planner import run_limited

    # A child that starts a grandchild (as the driver starts the translator and the search).
    code = (
        "import os, subprocess, sys, time; open(sys.argv[1], 'w').write(str(os.getpgid(0))); "
        "subprocess.Popen(['sleep', '60']); time.sleep(60)"
    )
    pgid_file = tmp_path / "pgid"
    t0 = time.perf_counter()
    returncode, _, wall = run_limited([sys.executable, "-c", code, str(pgid_file)], tmp_path, 0.5)
    assert returncode is None and time.perf_counter() - t0 < 2.0 and wall >= 0.5
    pgid = int(pgid_file.read_text())
    deadline = time.time() + 5.0
    while time.time() < deadline:  # the orphaned grandchild is reaped by init shortly after SIGKILL
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)
    pytest.fail(f"process group {pgid} still alive after the timeout")
