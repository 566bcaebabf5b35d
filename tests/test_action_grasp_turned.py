"""The ``grasp_turned`` kind: the geometry of its turns, its facts, and an episode that uses it."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tcf.actions.grasp_turned import TurnedGraspKind, TurnedGraspKindConfig, extent_along, turned
from tcf.actions.kinds import build_kinds
from tcf.errors import ConfigError
from tcf.pose import Pose
from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

TABLE = table_plane()


@pytest.fixture(params=["coal", "fcl"], scope="module")
def checker(request):
    from tcf.registry import discover

    pytest.importorskip(f"tcf_{request.param}", exc_type=ModuleNotFoundError)
    return discover().create("collision", {"name": request.param})


def cube(name: str, x: float, y: float, edge: float = 0.05, yaw: float = 0.0, length: float | None = None) -> ObjectSpec:
    size = [length or edge, edge, edge]
    return ObjectSpec(name=name, size=size, position=[x, y, edge / 2], rpy=[0.0, 0.0, yaw])


def state_of(specs: list[ObjectSpec], checker, **kind_cfg):
    kinds = build_kinds(["grasp", "push", "grasp_turned"], params={"grasp_turned": kind_cfg} if kind_cfg else None)
    return generate_state(object_models_from_specs(specs), TABLE, checker, StateConfig(), kinds)


def test_turned_turns_about_the_approach_axis_only() -> None:
    pose = Pose(np.array([[1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]]), np.array([0.5, 0.1, 0.05]))
    t = turned(pose, math.pi / 2)
    assert np.allclose(t.translation, pose.translation) and np.allclose(t.rotation[:, 2], pose.rotation[:, 2])
    assert np.allclose(t.rotation[:, 1], pose.rotation[:, 0]) or np.allclose(t.rotation[:, 1], -pose.rotation[:, 0])
    assert np.isclose(np.linalg.det(t.rotation), 1.0)
    square = np.array([[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0.05, 0.05, 0]], float)
    assert extent_along(square, np.array([1.0, 0, 0])) == pytest.approx(0.05)
    assert extent_along(square, np.array([1.0, 1.0, 0]) / math.sqrt(2)) == pytest.approx(0.05 * math.sqrt(2))


def test_a_row_blocks_the_thesis_grasp_but_not_the_turned_one(checker) -> None:
    # Three blocks 4.6 cm along the row (x) and 6 cm across it, 2 cm apart: the thesis grasp of
    # the middle one closes across its principal axis (y), i.e. along the row, its fingers into
    # the neighbours; turned by 90 degrees they close along y (6 cm fits the 7 cm opening),
    # and the palm's 2 cm half depth plus the 2 cm clearance stays short of the neighbours (4.3 cm).
    specs = [ObjectSpec(name=n, size=[0.046, 0.06, 0.05], position=[x, 0.0, 0.025])
             for n, x in (("a", 0.434), ("b", 0.5), ("c", 0.566))]
    res = state_of(specs, checker)
    facts = res.state.facts
    assert ("block_grasp", "o0", "o1") in facts or ("block_grasp", "o2", "o1") in facts
    assert ("turnable", "o1") in facts
    assert not any(f[0] == "block_grasp_turned" and f[2] == "o1" for f in facts)
    act = res.actions["(grasp_turned o1)"]
    assert act.kind == "grasp_turned" and abs(act.yaw) == pytest.approx(math.pi / 2)
    # The thesis grasp closes along the row (x); the turned one across it (y).
    assert abs(res.actions["(grasp o1)"].pose("grasp").rotation[:, 1][0]) > 0.99
    assert abs(act.pose("grasp").rotation[:, 1][1]) > 0.99
    assert res.queries["block_grasp_turned"] > 0


def test_an_object_no_turn_fits_has_no_turned_grasp(checker) -> None:
    # A 12 x 4 cm box: turned by 90 degrees it is 12 cm across the fingers, diagonally ~11 cm.
    res = state_of([cube("long", 0.5, 0.0, edge=0.04, length=0.12)], checker)
    assert ("turnable", "o0") not in res.state.facts and "(grasp_turned o0)" not in res.actions
    # ... so the planner cannot choose it (the static requirement is missing).
    ground = {g.text: g for g in res.state.domain.ground(res.state.objects)}
    assert ("turnable", "o0") in ground["(grasp_turned o0)"].required


def test_kind_parameters_are_checked() -> None:
    with pytest.raises(ConfigError, match="yaws is empty"):
        TurnedGraspKind(TurnedGraspKindConfig(yaws=[]))
    with pytest.raises(ConfigError, match="width_margin"):
        TurnedGraspKind(TurnedGraspKindConfig(width_margin=-0.01))
    kind = TurnedGraspKind(TurnedGraspKindConfig(yaws=[0.5]))
    assert kind.yaws == (0.5,) and kind.removes and kind.checks() == ("grasp_width", "grip_depth")


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_episode_uses_the_turned_grasp(tcf_cli, tmp_path) -> None:
    # The row of the state test: the thesis grasp of the middle block is blocked by both
    # neighbours, the turned one is free.
    scene = tmp_path / "row.yaml"
    colours = ("0.85, 0.12, 0.12", "0.15, 0.3, 0.85", "0.95, 0.85, 0.15")
    scene.write_text("name: row\nobjects:\n" + "".join(
        f"  - {{name: b{i}, size: [0.046, 0.06, 0.05], position: [{x}, 0.0, 0.025], color: [{c}, 1.0]}}\n"
        for i, (x, c) in enumerate(zip((0.434, 0.5, 0.566), colours))))
    run = tmp_path / "run"
    out = tcf_cli("tcf", f"scene.file={scene}", "actions=[grasp,push,grasp_turned]", "seed=0", "loop.images=false",
                  "output.images=false", "output.cloud=false", f"hydra.run.dir={run}", timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    summary = json.loads((run / "summary.json").read_text())
    assert summary["actions"].get("grasp_turned", 0) >= 1, summary["actions"]
    assert "grasp_turned" in summary["removing_kinds"]
    m = summary["metrics"]
    assert m["grasps"] == summary["actions"].get("grasp", 0) + summary["actions"]["grasp_turned"]
    assert m["grasp_success_rate"] is not None and m["grasp_success_rate"] <= 1.0
    # Released low over the pile (loop.release_over_pile), not from the carry height.
    trace = json.loads((run / "trace.json").read_text())
    segments = [[s["segment"] for s in it["outcome"]["trajectories"]] for it in trace["iterations"]
                if it.get("outcome") and it["outcome"]["kind"].startswith("grasp")]
    assert segments and all("lower" in s and "raise" in s for s in segments)
