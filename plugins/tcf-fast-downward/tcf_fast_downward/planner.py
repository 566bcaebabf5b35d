"""The Fast Downward planner backend: thesis PDDL in, Fast Downward driver in a subprocess, plan out.

How Fast Downward is invoked. ``up-fast-downward`` ships a complete Fast Downward release
inside its package: the driver script ``up_fast_downward/downward/fast-downward.py``, the
translator (``downward/builds/release/bin/fast_downward/translate``, pure Python) and the
search binary (``downward/builds/release/bin/downward``). It is located with
``importlib.util.find_spec`` (no import of unified-planning) and run as::

    python fast-downward.py --plan-file sas_plan --sas-file output.sas --log-level info
        --overall-time-limit Ns [--overall-memory-limit M] [--alias A]
        domain.pddl problem.pddl [--translate-options ...] [--search-options --search CONFIG]

in the working directory (``workdir`` or a temporary one) where ``domain.pddl``,
``problem.pddl``, ``planner.log`` and the plan are kept. The driver runs the translator
(a second Python process) and then the search binary.

Time limit. Fast Downward's own limits are whole seconds of CPU time per component
(``setrlimit``), too coarse for sub-second limits and blind to waiting, so the call is
bounded by a wall-clock subprocess timeout: the planner runs in its own session and the
whole process group (driver, translator, search) is killed when it expires. FD's limit,
one second above, is the backstop if this process dies. Exit codes follow
https://www.fast-downward.org/latest/documentation/exit-codes/.
"""

from __future__ import annotations

import importlib.util
import logging
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tcf.errors import PluginUnavailableError
from tcf.planning.pddl import PddlTask, to_pddl
from tcf.planning.semantics import cost as action_cost
from tcf.registry import BuildContext
from tcf.symbolic import PlanResult, SymbolicState
from tcf_fast_downward.config import FastDownwardConfig

log = logging.getLogger(__name__)

PLANNER_NAME = "fast_downward"
ALIAS_RE = re.compile(r"[A-Za-z0-9_.+-]+\Z")  # a driver alias: one word, no parentheses
_TRANSLATE_DONE = re.compile(r"^Done! \[[\d.]+s CPU, ([\d.]+)s wall-clock\]", re.M)
_SEARCH_TOTAL = re.compile(r"\] Total time: ([\d.]+)s", re.M)
_PLAN_COST = re.compile(r"^; cost = (\d+)", re.M)

# Exit codes of the driver (driver/returncodes.py).
SOLVED_CODES = {0, 1, 2, 3}  # 1-3: a plan was found, then a limit was hit (portfolios, anytime)
UNSOLVABLE_CODES = {10, 11, 12, 13}  # 12/13: an incomplete search gave up, no plan exists it could find
TIMEOUT_CODES = {21, 23, 24}
MEMORY_CODES = {20, 22}
EXIT_MEANINGS = {
    20: "translator out of memory",
    22: "search out of memory",
    30: "translator critical error",
    31: "translator input error (the PDDL was rejected)",
    32: "search critical error",
    33: "search input error (check planner.search)",
    34: "the search configuration does not support this task (its heuristic cannot handle the "
    "domain's conditional effects or axioms: use astar(blind()) or astar(hmax()), or planner.strips=true "
    "for heuristics like lmcut)",
    35: "driver critical error",
    36: "driver input error (check planner.search: unknown alias or bad options)",
    37: "driver unsupported (limits not supported on this platform)",
}


def default_driver() -> Path:
    """The ``fast-downward.py`` driver shipped in the installed ``up-fast-downward`` package."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PluginUnavailableError(
            "planner fast_downward needs the package up-fast-downward, which is not installed",
            "pip install 'up-fast-downward>=1.0' (or reinstall tcf-fast-downward)",
        )
    driver = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    if not driver.is_file():
        raise PluginUnavailableError(
            f"up-fast-downward is installed but has no Fast Downward driver at {driver}",
            "reinstall it: pip install --force-reinstall 'up-fast-downward>=1.0'",
        )
    return driver


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # start_new_session: the group id is the driver's pid
    except (ProcessLookupError, PermissionError):
        pass


def run_limited(cmd: list[str], cwd: Path, timeout: float) -> tuple[int | None, str, float]:
    """Run ``cmd`` in its own process group; kill the group after ``timeout`` s of wall clock.

    Returns (exit code or None on timeout, merged stdout/stderr, wall seconds).
    """
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        cmd,
        cwd=cwd,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        out, _ = proc.communicate(timeout=timeout)
        code: int | None = proc.returncode
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        out, _ = proc.communicate()
        code = None
    except BaseException:  # KeyboardInterrupt too: never leave a planner behind
        _kill_group(proc)
        proc.wait()
        raise
    return code, out or "", time.perf_counter() - t0


class FastDownwardPlanner:
    """A :class:`tcf.interfaces.planner.SymbolicPlanner` running the Fast Downward driver."""

    def __init__(self, cfg: FastDownwardConfig) -> None:
        self.cfg = cfg
        self.driver = Path(cfg.driver) if cfg.driver else default_driver()
        if not self.driver.is_file():
            raise PluginUnavailableError(
                f"Fast Downward driver {self.driver} not found", "fix planner.driver or set it to null"
            )
        self.search = cfg.search.strip()
        self.is_alias = bool(ALIAS_RE.match(self.search))

    def command(self, domain: Path, problem: Path, plan_file: Path, sas_file: Path) -> list[str]:
        """The driver command line for one call."""
        cfg = self.cfg
        cmd = [sys.executable, str(self.driver), "--plan-file", str(plan_file), "--sas-file", str(sas_file)]
        cmd += ["--log-level", "info", "--overall-time-limit", f"{math.ceil(cfg.time_limit) + 1}s"]
        if cfg.memory_limit_mb is not None:
            cmd += ["--overall-memory-limit", f"{cfg.memory_limit_mb}M"]
        if self.is_alias:
            cmd += ["--alias", self.search]
        cmd += [str(domain), str(problem)]
        if cfg.translate_options:
            cmd += ["--translate-options", *cfg.translate_options]
        if not self.is_alias:
            cmd += ["--search-options", "--search", self.search]
        return cmd

    def plan(self, state: SymbolicState, workdir: Path | None = None) -> PlanResult:
        """Plan from ``state``; ``domain.pddl``, ``problem.pddl``, ``planner.log`` go to ``workdir`` when given."""
        t0 = time.perf_counter()
        task = to_pddl(state, grounded=self.cfg.grounded, strips=self.cfg.strips)  # validates the state (StateError)
        tmp = None
        if workdir is None:
            tmp = tempfile.mkdtemp(prefix="tcf-fd-")
            directory = Path(tmp)
        else:
            directory = Path(workdir)
        try:
            return self._plan_in(state, task, directory, t0)
        finally:
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)

    def _plan_in(self, state: SymbolicState, task: PddlTask, directory: Path, t0: float) -> PlanResult:
        domain, problem = task.write(directory)
        plan_file, sas_file = directory / "sas_plan", directory / "output.sas"
        for stale in [plan_file, *directory.glob("sas_plan.*")]:
            stale.unlink(missing_ok=True)
        cmd = self.command(domain, problem, plan_file, sas_file)
        t_write = time.perf_counter() - t0
        remaining = max(self.cfg.time_limit - t_write, 0.01)
        code, output, wall = run_limited(cmd, directory, remaining)
        (directory / "planner.log").write_text(" ".join(cmd) + "\n\n" + output)
        sas_file.unlink(missing_ok=True)  # MBs for big tasks, and FD rewrites it anyway

        timings = {"write": t_write, "subprocess": wall}
        translate = _TRANSLATE_DONE.findall(output)
        search = _SEARCH_TOTAL.findall(output)
        if translate:
            timings["translate"] = float(translate[-1])
        if search:
            timings["search"] = float(search[-1])
        if "search" in timings:  # unknown when the search was killed
            timings["overhead"] = max(wall - timings.get("translate", 0.0) - timings["search"], 0.0)

        def result(
            status: str, plan: list[str] | None = None, cost: float | None = None, note: str = ""
        ) -> PlanResult:
            total = time.perf_counter() - t0
            timings["python"] = max(total - wall, 0.0)
            timings["total"] = total
            kept = "" if status == "solved" else (f"{note}\n" if note else "") + output
            return PlanResult(plan, cost, status, PLANNER_NAME, total, kept, timings)

        if code is None:
            return result("timeout", note=f"killed after the {self.cfg.time_limit:g} s time limit (planner.time_limit)")
        plan_text = self._read_plan(plan_file)
        if code in SOLVED_CODES and plan_text is not None:
            plan = task.parse_plan(plan_text)
            reported = _PLAN_COST.findall(plan_text)
            cost = float(reported[-1]) if reported else float(sum(action_cost(state, a) for a in plan))
            return result("solved", plan, cost)
        if code in UNSOLVABLE_CODES:
            return result("unsolvable", note=f"Fast Downward exit code {code}: no plan")
        if code in TIMEOUT_CODES or code in (-signal.SIGXCPU, -signal.SIGKILL, 128 + signal.SIGXCPU):
            return result("timeout", note=f"Fast Downward exit code {code}: its time limit was reached "
                                          f"({self.cfg.time_limit:g} s, planner.time_limit)")
        meaning = EXIT_MEANINGS.get(code, "unexpected exit code")
        log.debug("fast_downward failed: exit code %s (%s); log in %s", code, meaning, directory / "planner.log")
        return result("error", note=f"Fast Downward exit code {code}: {meaning}")

    @staticmethod
    def _read_plan(plan_file: Path) -> str | None:
        """The plan text; anytime configs write sas_plan.1, .2, ... (the last is the best)."""
        if plan_file.is_file():
            return plan_file.read_text()
        numbered = [p for p in plan_file.parent.glob(plan_file.name + ".*") if p.suffix[1:].isdigit()]
        if not numbered:
            return None
        return max(numbered, key=lambda p: int(p.suffix[1:])).read_text()


def create(cfg: FastDownwardConfig, ctx: BuildContext | None = None) -> FastDownwardPlanner:
    """Factory of ``planner/fast_downward`` (called by the registry)."""
    return FastDownwardPlanner(cfg)
