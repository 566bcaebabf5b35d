"""`tcf-plan` as a user drives it: a state file in, the plan and a JSON line out, one-line errors.

Bad state files and bad planner config are tested in tests/test_bad_input.py.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tcf.testing.planner_contract import THESIS_FIG_4_32_PLAN
from tcf.planning.semantics import validate_plan
from tcf.planning.state import load_state

DATA = Path(__file__).parent / "data"
STATE = DATA / "thesis_fig_4_32_state.json"

pytest.importorskip("up_fast_downward")


def check_solved(out, run_dir: Path, planner: str) -> dict:  # type: ignore[no-untyped-def]
    assert out.returncode == 0, out.stderr
    result = out.result
    assert set(result) >= {"plan", "cost", "status", "planner", "seconds", "run_dir"}
    assert result["status"] == "solved" and result["planner"] == planner
    assert len(result["plan"]) == 5 and result["cost"] == 6 == validate_plan(load_state(STATE), THESIS_FIG_4_32_PLAN)
    assert result["plan"][0] == "(push o2 dir1)"
    assert result["run_dir"] == str(run_dir.resolve()) and result["seconds"] > 0
    # The human part: the plan and its cost, before the JSON line.
    assert "plan (5 actions, cost 6):" in out.stdout and "  1. (push o2 dir1)" in out.stdout
    for name in ("state.json", "domain.pddl", "problem.pddl", "planner.log", "plan.json"):
        assert (run_dir / name).is_file(), name
    assert json.loads((run_dir / "plan.json").read_text())["plan"] == result["plan"]
    return result


def test_plan_with_the_default_native_planner(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("tcf_native_planner")
    run_dir = tmp_path / "run"
    out = tcf_cli("tcf-plan", f"state={STATE}", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    check_solved(out, run_dir, "native")


def test_plan_with_fast_downward(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    run_dir = tmp_path / "run"
    out = tcf_cli("tcf-plan", f"state={STATE}", "planner=fast_downward", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    result = check_solved(out, run_dir, "fast_downward")
    assert {"translate", "search", "subprocess", "python"} <= set(result["timings"])
    assert "(push-cost ?o ?d)" in (run_dir / "domain.pddl").read_text()  # the lifted domain by default


def test_plan_with_unified_planning(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("unified_planning")
    run_dir = tmp_path / "run"
    out = tcf_cli(
        "tcf-plan", f"state={STATE}", "planner=unified_planning", "planner.engine=fast-downward",
        f"hydra.run.dir={run_dir}", cwd=tmp_path,
    )  # fmt: skip
    check_solved(out, run_dir, "unified_planning")
    assert "Fast Downward" not in out.stdout  # UP's credits are silenced


def test_presets_and_relative_state_path(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    shutil.copy(STATE, tmp_path / "s.json")
    run_dir = tmp_path / "run"
    out = tcf_cli("tcf-plan", "state=s.json", "planner=fast_downward_lmcut", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    check_solved(out, run_dir, "fast_downward")
    assert "forall" not in (run_dir / "domain.pddl").read_text()
    out = tcf_cli(
        "tcf-plan", "state=s.json", "planner=fast_downward", "planner.grounded=true", "planner.search=\"astar(hmax())\"",
        f"hydra.run.dir={tmp_path / 'run2'}", cwd=tmp_path,
    )  # fmt: skip
    check_solved(out, tmp_path / "run2", "fast_downward")
    assert "(:action push-o0-dir1" in (tmp_path / "run2" / "domain.pddl").read_text()


def test_unsolvable_and_sub_goal(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    facts = ["(block_grasp o0 o1)", "(block_grasp o1 o0)"]
    facts += [f"(block_push {a} {b} dir{d})" for a, b in [("o0", "o1"), ("o1", "o0")] for d in range(1, 5)]
    path = tmp_path / "stuck.json"
    path.write_text(json.dumps({"objects": ["o0", "o1", "o2"], "facts": facts}))
    out = tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'a'}", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.result["status"] == "unsolvable" and out.result["plan"] is None and out.result["cost"] is None
    assert "no plan: unsolvable" in out.stdout
    path.write_text(json.dumps({"objects": ["o0", "o1", "o2"], "facts": facts, "goal": ["o2"]}))
    out = tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'b'}", cwd=tmp_path)
    assert out.result["plan"] == ["(grasp o2)"] and out.result["cost"] == 1


def test_planner_error_is_one_line_with_the_fix(tmp_path: Path, tcf_cli) -> None:  # type: ignore[no-untyped-def]
    out = tcf_cli("tcf-plan", f"state={STATE}", "planner=fast_downward", 'planner.search="astar(lmcut())"', cwd=tmp_path)
    assert out.returncode != 0
    line = out.stderr.strip().splitlines()[-1]
    assert "planner fast_downward failed" in line and "planner.strips=true" in line and "planner.log" in line
