"""The PDDL writers (lifted, grounded, strips): Fast Downward's translator and UP's reader accept them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tcf.testing.planner_contract import thesis_fig_4_32_state
from tcf.planning.errors import PlanParseError
from tcf.planning.pddl import lifted_domain, parse_action, parse_plan, to_pddl
from tcf.planning.random_states import random_state
from tcf.planning.semantics import optimal_cost
from tcf.planning.state import DIRECTIONS, push_cost
from tcf.symbolic import SymbolicState

# unified-planning's reader uses a deprecated pyparsing API; the read lifted problem's
# push-cost function is real-valued, so UP cannot prove Fast Downward supports it (it does).
pytestmark = [
    pytest.mark.filterwarnings("ignore:'parseString' deprecated"),
    pytest.mark.filterwarnings("ignore:We cannot establish whether Fast Downward:UserWarning"),
]

ENCODINGS = {"lifted": {}, "grounded": {"grounded": True}, "strips": {"strips": True}}


def test_lifted_domain_follows_listing_3_1() -> None:
    text = lifted_domain()
    assert "(:types obj direction)" in text
    assert "(:functions (total-cost) - number (push-cost ?o - obj ?d - direction) - number)" in text
    assert (
        "(:action grasp\n    :parameters (?o - obj)" in text
        and "(:action push\n    :parameters (?o - obj ?d - direction)" in text
    )
    assert "(increase (total-cost) (push-cost ?o ?d))" in text and "(increase (total-cost) 1)" in text
    assert "(forall (?x - obj ?e - direction)" in text
    # UP's reader rejects nested forall in effects: every forall binds all its variables at once.
    for chunk in text.split("(forall")[1:]:
        assert "(forall" not in chunk.split("(when")[0]
    for pre in ["(not (exists (?x - obj) (block_push ?x ?o ?d)))", "(not (exists (?x - obj) (on ?o ?x)))",
                "(not (ik_unfeasible_dir ?o ?d))", "(not (exists (?x - obj) (block_grasp ?x ?o)))",
                "(not (ik_unfeasible_grasp ?o))"]:  # fmt: skip
        assert pre in text


def test_problem_lists_every_push_cost_and_the_goal() -> None:
    state = thesis_fig_4_32_state()
    state.goal = ["o0", "o2"]
    text = to_pddl(state).problem
    assert "(:objects o0 o1 o2 - obj dir1 dir2 dir3 dir4 - direction)" in text
    assert "(= (total-cost) 0)" in text and "(block_push o2 o0 dir1)" in text and "(ik_unfeasible_grasp o2)" in text
    assert text.count("(= (push-cost ") == 12 and "(= (push-cost o2 dir2) 5)" in text
    assert "(:goal (and (removed o0) (removed o2)))" in text and "(:metric minimize (total-cost))" in text


def test_grounded_domain_is_listing_3_1_style() -> None:
    task = to_pddl(thesis_fig_4_32_state(), grounded=True)
    assert "(:constants o0 o1 o2 - obj dir1 dir2 dir3 dir4 - direction)" in task.domain
    assert "(:action grasp-o0\n    :parameters ()" in task.domain and "(:action push-o2-dir2\n" in task.domain
    push_o2_dir2 = task.domain.split("(:action push-o2-dir2")[1].split("(:action")[0]
    assert "(increase (total-cost) 5)" in push_o2_dir2
    assert "push-cost" not in task.domain and "(:objects" not in task.problem
    assert task.action_names["push-o2-dir1"] == "(push o2 dir1)" and len(task.action_names) == 15


def test_strips_domain_has_no_quantifiers() -> None:
    task = to_pddl(thesis_fig_4_32_state(), strips=True)
    assert "forall" not in task.domain and "exists" not in task.domain and "when" not in task.domain
    assert task.action_names["grasp-o1"] == "(grasp o1)"


def _translate(directory: Path) -> subprocess.CompletedProcess:
    from tcf_fast_downward.planner import default_driver

    return subprocess.run(
        [sys.executable, str(default_driver()), "--translate", "domain.pddl", "problem.pddl"],
        cwd=directory, capture_output=True, text=True, timeout=120,
    )  # fmt: skip


@pytest.mark.parametrize("encoding", list(ENCODINGS))
def test_fast_downward_translator_accepts(encoding: str, tmp_path: Path) -> None:
    pytest.importorskip("up_fast_downward")
    for i, state in enumerate([thesis_fig_4_32_state(), random_state(6, 2), SymbolicState(["o0"])]):
        d = tmp_path / str(i)
        to_pddl(state, **ENCODINGS[encoding]).write(d)
        out = _translate(d)
        assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
        assert (d / "output.sas").is_file()


@pytest.mark.parametrize("encoding", list(ENCODINGS))
def test_unified_planning_reader_round_trip(encoding: str, tmp_path: Path) -> None:
    pytest.importorskip("unified_planning")
    pytest.importorskip("up_fast_downward")
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    get_environment().credits_stream = None
    state = thesis_fig_4_32_state()
    state.facts.add(("on", "o1", "o0"))  # every predicate once
    state.facts.add(("ik_unfeasible_dir", "o0", "dir3"))
    domain, problem = to_pddl(state, **ENCODINGS[encoding]).write(tmp_path)
    read = PDDLReader().parse_problem(str(domain), str(problem))
    assert {o.name for o in read.all_objects} == {*state.objects, *DIRECTIONS}
    assert {a.name for a in read.actions} == (
        {"grasp", "push"} if encoding == "lifted" else set(to_pddl(state, grounded=True).action_names)
    )
    true_facts = {
        (f.fluent().name, *(str(a) for a in f.args))
        for f, v in read.explicit_initial_values.items()
        if v.is_bool_constant() and v.bool_constant_value()
    }
    assert true_facts == state.facts
    if encoding == "lifted":
        pc = read.fluent("push-cost")
        for o in state.objects:
            for d in DIRECTIONS:
                value = read.initial_value(pc(read.object(o), read.object(d))).constant_value()
                assert value == push_cost(state, o, d)
    # The read problem plans to the same optimum as the reference semantics.
    state.facts.discard(("on", "o1", "o0"))
    domain, problem = to_pddl(state, **ENCODINGS[encoding]).write(tmp_path / "solve")
    read = PDDLReader().parse_problem(str(domain), str(problem))
    with OneshotPlanner(name="fast-downward", params={"fast_downward_search_config": "astar(blind())"}) as planner:
        result = planner.solve(read, timeout=60)
    assert result.plan is not None, result.status
    names = to_pddl(state, grounded=True).action_names
    plan = [names.get(a.action.name) or "(" + " ".join([a.action.name, *map(str, a.actual_parameters)]) + ")"
            for a in result.plan.actions]  # fmt: skip
    from tcf.planning.semantics import validate_plan

    assert validate_plan(state, plan) == optimal_cost(state)


def test_parse_plan_lifted_and_grounded() -> None:
    text = "(push o2 dir1)\n(GRASP O2)\n; cost = 3 (general cost)\n"
    assert parse_plan(text) == ["(push o2 dir1)", "(grasp o2)"]
    task = to_pddl(thesis_fig_4_32_state(), grounded=True)
    assert task.parse_plan("(push-o2-dir1 )\n(grasp-o2 )\n; cost = 3\n") == ["(push o2 dir1)", "(grasp o2)"]
    assert parse_action("push o0 dir4") == "(push o0 dir4)"
    with pytest.raises(PlanParseError, match="not an action of the grounded domain"):
        task.parse_plan("(fly-o2 )")
    with pytest.raises(PlanParseError, match="neither"):
        parse_plan("(push o2)")
