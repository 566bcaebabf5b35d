"""The unified_planning backend: registration, the UP model, engines, statuses, time limit."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("unified_planning")
pytest.importorskip("up_fast_downward")

from tcf_unified_planning.config import UnifiedPlanningConfig  # noqa: E402
from tcf_unified_planning.model import TableClearingModel  # noqa: E402
from tcf_unified_planning.planner import UnifiedPlanningPlanner, create  # noqa: E402

from tcf.errors import ConfigError  # noqa: E402
from tcf.testing.planner_contract import thesis_fig_4_32_state  # noqa: E402
from tcf.planning.random_states import random_state  # noqa: E402
from tcf.planning.semantics import validate_plan  # noqa: E402
from tcf.registry import discover  # noqa: E402

pytestmark = pytest.mark.unified_planning


def test_entry_point_registers_the_backend() -> None:
    registry = discover(autoload=True)
    spec = registry.get("planner", "unified_planning")
    assert spec.factory == "tcf_unified_planning.planner:create"
    assert spec.config is UnifiedPlanningConfig
    assert spec.distribution == "tcf-unified-planning"
    assert isinstance(registry.create("planner", {"name": "unified_planning"}), UnifiedPlanningPlanner)


def test_entry_module_imports_nothing_heavy() -> None:
    code = "import sys, tcf_unified_planning.plugin; print('unified_planning' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False"]


def test_model_uses_static_push_cost_fluent_and_conditional_effects() -> None:
    model = TableClearingModel()
    problem = model.problem(thesis_fig_4_32_state())
    kind = problem.kind
    assert kind.has_conditional_effects() and kind.has_forall_effects()
    assert kind.has_static_fluents_in_actions_cost()
    assert "BOUNDED_TYPES" not in kind.features  # Fast Downward's engine does not declare it
    (metric,) = problem.quality_metrics
    assert str(metric.get_action_cost(model.actions["push"])) == "push_cost(o, d)"
    o0, o2, dir1, dir2 = (problem.object(n) for n in ("o0", "o2", "dir1", "dir2"))
    assert problem.initial_value(model.cost_fluents["push"](o0, dir1)).int_constant_value() == 1
    assert problem.initial_value(model.cost_fluents["push"](o2, dir2)).int_constant_value() == 5


def test_credits_are_silenced(capfd: pytest.CaptureFixture[str]) -> None:
    result = create(UnifiedPlanningConfig()).plan(thesis_fig_4_32_state())
    assert result.status == "solved"
    out, _ = capfd.readouterr()
    assert "Fast Downward" not in out and "credits" not in out.lower()


def test_engine_params() -> None:
    p = create(UnifiedPlanningConfig(time_limit=4.2))
    assert p.params == {"fast_downward_search_config": "astar(blind())", "fast_downward_search_time_limit": "6s"}
    p = create(UnifiedPlanningConfig(search="lama-first"))
    assert p.params["fast_downward_alias"] == "lama-first" and "fast_downward_search_config" not in p.params
    p = create(UnifiedPlanningConfig(params={"fast_downward_alias": "seq-opt-bjolp"}))
    assert "fast_downward_search_config" not in p.params
    assert create(UnifiedPlanningConfig(engine="fast-downward-opt")).params == {}


def test_unknown_engine_lists_the_installed_ones() -> None:
    with pytest.raises(ConfigError, match=r"unknown unified-planning engine 'nope'.*fast-downward"):
        create(UnifiedPlanningConfig(engine="nope"))


def test_engine_params_that_do_not_fit_are_a_config_error() -> None:
    planner = create(UnifiedPlanningConfig(params={"no_such_param": 1}))
    with pytest.raises(ConfigError, match="no_such_param"):
        planner.plan(thesis_fig_4_32_state())


def test_fast_downward_opt_is_unsupported_with_the_fix() -> None:
    result = create(UnifiedPlanningConfig(engine="fast-downward-opt")).plan(thesis_fig_4_32_state())
    assert result.status == "error" and result.plan is None
    assert "does not support conditional effects" in result.output
    assert "use planner.engine=fast-downward" in result.output


def test_workdir_gets_ups_pddl_and_the_log(tmp_path: Path) -> None:
    state = thesis_fig_4_32_state()
    result = create(UnifiedPlanningConfig()).plan(state, workdir=tmp_path)
    assert result.status == "solved" and validate_plan(state, result.plan) == 6
    assert "push_cost" in (tmp_path / "domain.pddl").read_text()
    assert "Solution found" in (tmp_path / "planner.log").read_text()
    assert set(result.timings) >= {"write", "subprocess", "translate", "search", "python", "total"}


@pytest.mark.slow
def test_time_limit_is_enforced() -> None:
    state = random_state(14, 1)
    limit = 1.0
    t0 = time.perf_counter()
    result = create(UnifiedPlanningConfig(time_limit=limit)).plan(state)
    elapsed = time.perf_counter() - t0
    assert result.status == "timeout", result.output[:500]
    assert elapsed < limit + 2.0


def test_fast_downward_engine_writes_its_sas_file_beside_its_plan_file(tmp_path):
    """Two plans at once in one working folder must not share ./output.sas (parallel sweeps, xdist)."""
    from unified_planning.shortcuts import OneshotPlanner

    from tcf_unified_planning.planner import _private_sas_file

    with OneshotPlanner(name="fast-downward") as engine:
        _private_sas_file(engine)
        cmd = engine._get_cmd("d.pddl", "p.pddl", str(tmp_path / "plan.txt"))
    at = cmd.index("--sas-file")
    assert cmd[at + 1] == str(tmp_path / "output.sas")
    assert at < cmd.index("d.pddl")  # a driver option: before the task files
