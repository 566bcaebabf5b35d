"""A third-party action kind end to end: examples/third_party_action (``action/nudge``), pip-installed
into a folder of its own, is listed, planned by every planner and executed in an episode.

Nothing in the core names the nudge: the kind reaches the domain, the planners, the pre-checks,
the executor and the trace through its registration and ``actions=[grasp,push,nudge]``.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "third_party_action"
KINDS = "actions=[grasp,push,nudge]"

# Two objects that block each other's grasp; pushes cost 30, a nudge 2 (the kind's default):
# every optimal plan nudges one object (2) and grasps both (1 + 1). (block_push o1 o0 dir1)
# blocks the push and the nudge of o0 along dir1 alike.
STATE = {
    "objects": ["o0", "o1"],
    "facts": ["(block_grasp o1 o0)", "(block_grasp o0 o1)", "(block_push o1 o0 dir1)"],
    "push_costs": {f"{o} {d}": 30 for o in ("o0", "o1") for d in ("dir1", "dir2", "dir3", "dir4")},
    "actions": ["grasp", "push", "nudge"],
}
OPTIMAL_COST = 4


@pytest.fixture(scope="module")
def nudge_site(tmp_path_factory) -> Path:
    """The example kind installed (pip, like a user would) into a folder of its own."""
    target = tmp_path_factory.mktemp("nudge_site")
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
         "--target", str(target), str(EXAMPLE)],
        check=True, capture_output=True, text=True,
    )
    return target


def python(site: Path, code: str, *args: str) -> dict:
    """Run ``code`` in a fresh interpreter with ``site`` on the path; its last stdout line as JSON."""
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                         env={"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"}, cwd=REPO, timeout=300)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_the_kind_is_listed_and_missing_it_is_a_clear_error(nudge_site, tmp_path, tcf_cli):
    listed = tcf_cli("tcf-plugins", env={"PYTHONPATH": str(nudge_site)})
    assert listed.returncode == 0, listed.stderr
    rows = {(r["kind"], r["name"]): r for r in listed.result["plugins"]}
    assert rows[("action", "nudge")]["distribution"] == "tcf-example-nudge"
    assert rows[("action", "nudge")]["available"], rows[("action", "nudge")]
    # without the package on the path, a state that lists the kind names it and what exists
    state = tmp_path / "state.json"
    state.write_text(json.dumps(STATE))
    out = tcf_cli("tcf-plan", f"state={state}", f"hydra.run.dir={tmp_path / 'run'}")
    lines = [line for line in out.stderr.strip().splitlines() if line.strip()]
    assert out.returncode != 0 and len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert "nudge" in lines[0] and "push" in lines[0]


VALIDATE = """
import json, sys
from tcf.planning.semantics import validate_plan
from tcf.planning.state import load_state
state = load_state(sys.argv[1])
plan = json.loads(open(sys.argv[2]).read())["plan"]
print(json.dumps({"cost": validate_plan(state, plan), "kinds": [a.name for a in state.planning_domain.actions]}))
"""


@pytest.mark.planner
@pytest.mark.parametrize("planner", [
    pytest.param("native", marks=pytest.mark.native),
    pytest.param("fast_downward", marks=pytest.mark.fast_downward),
    pytest.param("unified_planning", marks=[pytest.mark.unified_planning, pytest.mark.slow]),
])
def test_every_planner_plans_the_nudge(nudge_site, tmp_path, tcf_cli, planner):
    state = tmp_path / "state.json"
    state.write_text(json.dumps(STATE))
    run = tmp_path / "run"
    out = tcf_cli("tcf-plan", f"state={state}", f"planner={planner}", f"hydra.run.dir={run}",
                  env={"PYTHONPATH": str(nudge_site)})
    assert out.returncode == 0, out.stderr
    result = out.result
    assert result["status"] == "solved" and result["cost"] == OPTIMAL_COST, result
    assert any(step.startswith("(nudge ") for step in result["plan"]), result["plan"]
    assert "(:action nudge" in (run / "domain.pddl").read_text()
    # the reference semantics, with the kind from the installed package, agree on the cost
    checked = python(nudge_site, VALIDATE, str(state), str(run / "plan.json"))
    assert checked == {"cost": OPTIMAL_COST, "kinds": ["grasp", "push", "nudge"]}


GENERATE = """
import json
import numpy as np
from tcf.actions.kinds import build_kinds
from tcf.errors import ConfigError
from tcf.registry import discover
from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

def kinds(params):
    return build_kinds(["grasp", "push", "nudge"], params=params)

errors = {}
for key, params in {"length": {"nudge": {"length": -0.01}}, "cost": {"nudge": {"cost": 0}},
                    "typo": {"nudge": {"lenght": 0.02}}}.items():
    try:
        kinds(params)
        errors[key] = None
    except ConfigError as exc:
        errors[key] = exc.one_line()

table = table_plane(0.0)
# a tall box beside a low one 1 cm away (the tall one blocks the low one's grasp)
objs = object_models_from_specs([
    ObjectSpec(name="tall", shape="box", size=[0.10, 0.04, 0.10], position=[0.5, 0.0, 0.05]),
    ObjectSpec(name="low", shape="box", size=[0.10, 0.04, 0.04], position=[0.5, 0.05, 0.02]),
])
chosen = kinds({"nudge": {"length": 0.02, "cost": 3}})
res = generate_state(objs, table, discover().create("collision", {"name": "coal"}), StateConfig(), chosen)
nudges = res.of_kind("nudge")
pushes = res.of_kind("push")

def travel(a):
    w = dict(a.waypoints)
    return float(np.linalg.norm(w["end"].translation - w["pushing"].translation))

print(json.dumps({
    "errors": errors,
    "kinds": list(res.outputs),
    "nudges": sorted(a.pddl for a in nudges.values()),
    "classes": sorted({type(a).__name__ for a in nudges.values()}),
    "length": sorted({a.length for a in nudges.values()}),
    "cost": res.state.cost_of("nudge", ("o0", "dir1")),
    "travel_gap": sorted({round(travel(pushes[k]) - travel(a) - (pushes[k].length - a.length), 9)
                          for k, a in nudges.items()}),
    "predicted": all(len(a.predicted) == 3 for a in nudges.values()),
    "block_push_facts": sorted(" ".join(f) for f in res.state.facts if f[0] == "block_push"),
    "same_facts": res.outputs["push"].facts == res.outputs["nudge"].facts,
    "grasp_blocked": sorted(" ".join(f) for f in res.state.facts if f[0] == "block_grasp"),
    "checks": list(chosen.of("nudge").checks()),
    "unreachable_fact": list(chosen.of("nudge").unreachable_fact(nudges[("o0", "dir1")])),
}))
"""


@pytest.mark.coal
def test_state_generation_config_and_pre_checks_of_the_nudge(nudge_site):
    """Without a robot: the kind's config (validated by its factory), ground actions, facts and pre-checks."""
    out = python(nudge_site, GENERATE)
    errors = out["errors"]
    assert "action_params.nudge.length" in errors["length"] and "metres" in errors["length"]
    assert "action_params.nudge.cost" in errors["cost"]
    assert errors["typo"] is not None and "lenght" in errors["typo"]
    assert out["kinds"] == ["grasp", "push", "nudge"]
    assert out["nudges"] == sorted(f"(nudge {o} dir{k})" for o in ("o0", "o1") for k in range(1, 5))
    assert out["classes"] == ["NudgeAction"] and out["length"] == [0.02] and out["cost"] == 3
    # the nudge's path is the push's, shorter by the difference of their lengths
    assert all(abs(g) < 1e-6 for g in out["travel_gap"]), out["travel_gap"]
    assert out["predicted"]  # the grasp at the predicted place, for the IK checker
    assert out["grasp_blocked"] == ["block_grasp o0 o1"]  # the tall box blocks the low one's grasp
    assert out["block_push_facts"] and out["same_facts"]  # the push's facts block both kinds
    assert out["checks"] == ["tipping", "table_edge", "prediction"]  # the push's pre-checks and look-ahead (by name)
    assert out["unreachable_fact"] == ["ik_unfeasible_nudge", "o0", "dir1"]


SCENE = f"scene.file={EXAMPLE / 'nudge_pair.yaml'}"


@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.planner
@pytest.mark.ik
@pytest.mark.slow
@pytest.mark.parametrize("planner", [
    pytest.param("native", marks=pytest.mark.native),
    pytest.param("fast_downward", marks=pytest.mark.fast_downward),
])
def test_an_episode_plans_and_executes_a_nudge(nudge_site, tmp_path, tcf_cli, planner):
    """examples/third_party_action/nudge_pair.yaml: no grasp is possible first and pushes are dear,
    so the first action is a nudge; the executor runs it (the push's script) and judges it."""
    run = tmp_path / "run"
    out = tcf_cli("tcf", KINDS, SCENE, f"planner={planner}", "loop.images=false", "loop.max_iterations=1",
                  f"hydra.run.dir={run}", env={"PYTHONPATH": str(nudge_site)})
    assert out.returncode == 0, out.stderr
    trace = json.loads((run / "trace.json").read_text())
    [rec] = trace["iterations"]
    assert rec["status"] == "acted", rec.get("decision")
    assert rec["action"].startswith("(nudge ") and rec["plan"][0] == rec["action"], rec["plan"]
    assert len(rec["plan"]) == 3  # the nudge and two grasps
    outcome = rec["outcome"]
    assert outcome is not None and outcome["action"] == rec["action"] and outcome["kind"] == "nudge"
    assert outcome["trajectories"] and outcome["expected"] == pytest.approx(0.01)  # the kind's default length (m)
    assert outcome["result"] == "moved", outcome  # the object moved more than 5 mm
    assert "(:action nudge" in (run / "iter_00" / "plan_00" / "domain.pddl").read_text()
    summary = json.loads((run / "summary.json").read_text())
    assert summary["actions"]["nudge"] == 1 and summary["metrics"]["actions"] == 1
    assert out.result["actions"]["nudge"] == 1
