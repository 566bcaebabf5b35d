"""The unified-planning planner backend: the thesis domain as a UP problem, solved by a UP engine.

The engine is chosen by name (``planner.engine``) and built with ``OneshotPlanner(name=...,
params=...)``. For ``fast-downward`` the search configuration defaults to
``astar(blind())`` (optimal, as in the thesis) instead of UP's ``lama-first``. The time
limit is UP's solve timeout (UP kills the engine's process group) plus, for
``fast-downward``, ``fast_downward_search_time_limit`` one second above: without it the
search can outlive the timeout (DESIGN.md). An engine that cannot handle the domain's
features (``fast-downward-opt``: LM-cut rejects conditional effects) gives status
``error`` with the fix, without running.

UP's Fast Downward engines run the driver in the caller's working directory, whose
translator writes ``output.sas`` there: two plans at once in one folder (parallel sweep jobs,
pytest-xdist workers) read each other's task. :func:`_private_sas_file` gives each call's
driver a ``--sas-file`` in UP's own temporary folder of that call, beside its plan file.
"""

from __future__ import annotations

import logging
import math
import os
import re
import signal
import time
from pathlib import Path
from typing import Any

from unified_planning.engines import PlanGenerationResultStatus
from unified_planning.engines.mixins.oneshot_planner import OneshotPlannerMixin
from unified_planning.io import PDDLWriter
from unified_planning.shortcuts import OneshotPlanner

from tcf.errors import ConfigError
from tcf.planning.semantics import cost as action_cost
from tcf.registry import BuildContext
from tcf.symbolic import PlanResult, SymbolicState
from tcf_unified_planning.config import UnifiedPlanningConfig
from tcf_unified_planning.model import TableClearingModel, plan_strings

log = logging.getLogger(__name__)

PLANNER_NAME = "unified_planning"
ALIAS_RE = re.compile(r"[A-Za-z0-9_.+-]+\Z")
_TRANSLATE_DONE = re.compile(r"^Done! \[[\d.]+s CPU, ([\d.]+)s wall-clock\]", re.M)
_SEARCH_TOTAL = re.compile(r"\] Total time: ([\d.]+)s", re.M)
FD_ENGINES = ("fast-downward",)  # engines taking fast_downward_search_config / _alias / _search_time_limit

_STATUS = {
    PlanGenerationResultStatus.SOLVED_SATISFICING: "solved",
    PlanGenerationResultStatus.SOLVED_OPTIMALLY: "solved",
    PlanGenerationResultStatus.UNSOLVABLE_PROVEN: "unsolvable",
    PlanGenerationResultStatus.UNSOLVABLE_INCOMPLETELY: "unsolvable",
    PlanGenerationResultStatus.TIMEOUT: "timeout",
    PlanGenerationResultStatus.MEMOUT: "error",
    PlanGenerationResultStatus.INTERNAL_ERROR: "error",
    PlanGenerationResultStatus.UNSUPPORTED_PROBLEM: "error",
    PlanGenerationResultStatus.INTERMEDIATE: "timeout",  # an anytime engine stopped before finishing
}
_HINTS = {
    "fast-downward-opt": "its LM-cut heuristic does not support conditional effects",
}


def oneshot_engines(env) -> list[str]:  # type: ignore[no-untyped-def]
    """The names of the installed UP engines that can be used as one-shot planners."""
    names = []
    for name in env.factory.engines:
        try:
            if issubclass(env.factory.engine(name), OneshotPlannerMixin):
                names.append(name)
        except Exception:  # an engine whose package is broken is simply not offered
            continue
    return names


def _kill_engine_process(engine: Any) -> None:
    """Kill the process group of a UP engine's running planner subprocess, if any.

    UP's PDDL planners keep the running ``subprocess.Popen`` in ``engine._process`` (started
    with ``start_new_session``, so its group id is its pid) and clear it when the call ends.
    """
    proc = getattr(engine, "_process", None)
    if proc is None or not hasattr(proc, "pid"):
        return
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError, OSError):
        pass
    try:
        proc.wait(timeout=5)
    except Exception:  # never hide the interrupt that brought us here
        pass


def _private_sas_file(engine: Any) -> None:
    """Make a UP PDDL engine's Fast Downward driver write its translator output beside its plan file.

    The driver's ``--plan-file PATH`` is UP's per-call temporary folder; ``--sas-file`` (a driver
    option, before the task files) there instead of ``./output.sas``. Engines whose command has
    no ``--plan-file`` or that are not Fast Downward's driver are left as they are.
    """
    get_cmd = getattr(engine, "_get_cmd", None)
    if get_cmd is None or "fast_downward" not in type(engine).__module__:
        return

    def cmd_with_private_sas(domain_filename: str, problem_filename: str, plan_filename: str) -> list[str]:
        cmd = list(get_cmd(domain_filename, problem_filename, plan_filename))
        if "--plan-file" in cmd and "--sas-file" not in cmd:
            at = cmd.index("--plan-file") + 2
            cmd[at:at] = ["--sas-file", os.path.join(os.path.dirname(plan_filename), "output.sas")]
        return cmd

    engine._get_cmd = cmd_with_private_sas


class UnifiedPlanningPlanner:
    """A :class:`tcf.interfaces.planner.SymbolicPlanner` built on a unified-planning engine."""

    def __init__(self, cfg: UnifiedPlanningConfig) -> None:
        self.cfg = cfg
        self.model = TableClearingModel()
        self._models = {self.model.domain: self.model}
        engines = oneshot_engines(self.model.env)
        if cfg.engine not in engines:
            raise ConfigError(
                f"unknown unified-planning engine {cfg.engine!r}; one-shot planners installed: {', '.join(engines)}",
                "choose one with planner.engine=NAME (fast-downward solves this domain optimally with astar(blind()))",
            )
        self.engine_class = self.model.env.factory.engine(cfg.engine)
        self.params = self.engine_params()

    def engine_params(self) -> dict[str, Any]:
        """The engine's parameters: the search config and time limit for fast-downward, then ``cfg.params``."""
        params: dict[str, Any] = {}
        if self.cfg.engine in FD_ENGINES:
            search = self.cfg.search.strip()
            params["fast_downward_alias" if ALIAS_RE.match(search) else "fast_downward_search_config"] = search
            params["fast_downward_search_time_limit"] = f"{math.ceil(self.cfg.time_limit) + 1}s"
        params.update(dict(self.cfg.params))
        if "fast_downward_alias" in self.cfg.params:  # an explicit alias replaces the derived config
            params.pop("fast_downward_search_config", None)
        return params

    def plan(self, state: SymbolicState, workdir: Path | None = None) -> PlanResult:
        """Plan from ``state``; UP's PDDL rendering and the engine log go to ``workdir`` when given."""
        t0 = time.perf_counter()
        domain = state.planning_domain
        model = self._models.get(domain)
        if model is None:  # another run's action kinds: one model per domain
            model = self._models[domain] = TableClearingModel(domain)
        problem = model.problem(state)  # validates the state (StateError)
        if workdir is not None:
            workdir = Path(workdir)
            workdir.mkdir(parents=True, exist_ok=True)
            writer = PDDLWriter(problem)
            writer.write_domain(str(workdir / "domain.pddl"))
            writer.write_problem(str(workdir / "problem.pddl"))
        timings: dict[str, float] = {"write": time.perf_counter() - t0}

        def result(status: str, plan: list[str] | None, cost: float | None, output: str) -> PlanResult:
            total = time.perf_counter() - t0
            timings["python"] = max(total - timings.get("subprocess", 0.0), 0.0)
            timings["total"] = total
            if workdir is not None:
                (workdir / "planner.log").write_text(output)
            kept = "" if status == "solved" else output
            return PlanResult(plan, cost, status, PLANNER_NAME, total, kept, timings)

        if not self.engine_class.supports(problem.kind):
            return result("error", None, None, self.unsupported_message(problem.kind))
        remaining = max(self.cfg.time_limit - timings["write"], 0.01)
        try:
            with OneshotPlanner(name=self.cfg.engine, params=self.params) as engine:
                _private_sas_file(engine)
                try:
                    answer = engine.solve(problem, timeout=remaining)
                except BaseException:
                    # Interrupted from outside (an episode deadline, tcf.timeouts; Ctrl-C): UP leaves
                    # its planner process running until its own limit, so kill it here.
                    _kill_engine_process(engine)
                    raise
        except TypeError as exc:  # UP passes params to the engine's __init__
            raise ConfigError(
                f"planner.params {dict(self.cfg.params)} do not fit engine {self.cfg.engine!r}: {exc}",
                "remove the parameters that engine does not take",
            ) from exc
        output = "\n".join(m.message for m in answer.log_messages or [] if m.message)
        if "engine_internal_time" in (answer.metrics or {}):
            timings["subprocess"] = float(answer.metrics["engine_internal_time"])
        for key, regex in (("translate", _TRANSLATE_DONE), ("search", _SEARCH_TOTAL)):
            found = regex.findall(output)
            if found:
                timings[key] = float(found[-1])
        if "subprocess" in timings:
            timings["overhead"] = max(
                timings["subprocess"] - timings.get("translate", 0.0) - timings.get("search", 0.0), 0.0
            )
        status = _STATUS.get(answer.status, "error")
        if status == "solved" and answer.plan is not None:
            plan = plan_strings(answer.plan)
            return result("solved", plan, float(sum(action_cost(state, a) for a in plan)), output)
        if answer.status == PlanGenerationResultStatus.UNSUPPORTED_PROBLEM:
            output = self.unsupported_message(problem.kind) + "\n" + output
        elif status == "timeout":
            output = f"stopped at the {self.cfg.time_limit:g} s time limit (planner.time_limit)\n" + output
        elif status == "error":
            output = f"engine {self.cfg.engine} answered {answer.status.name}\n" + output
            log.debug("unified_planning engine %s answered %s", self.cfg.engine, answer.status.name)
        return result(status, None, None, output)

    def unsupported_message(self, kind) -> str:  # type: ignore[no-untyped-def]
        """Why the engine cannot solve this domain, and the fix."""
        supported = self.engine_class.supported_kind()
        missing = sorted(f for f in kind.features if f not in supported.features)
        hint = _HINTS.get(self.cfg.engine, "it does not support every feature of the domain")
        what = f" (missing: {', '.join(missing)})" if missing else ""
        return (
            f"engine {self.cfg.engine} cannot solve the table-clearing domain: {hint}{what}; "
            "use planner.engine=fast-downward"
        )


def create(cfg: UnifiedPlanningConfig, ctx: BuildContext | None = None) -> UnifiedPlanningPlanner:
    """Factory of ``planner/unified_planning`` (called by the registry)."""
    return UnifiedPlanningPlanner(cfg)
