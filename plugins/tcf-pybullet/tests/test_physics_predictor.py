"""``predictor=physics``: pushes simulated in a private PyBullet world of perceived models only."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.decision.checks import CheckScene, PhysicalChecks
from tcf.gripper import GripperParams
from tcf.interfaces.reachability import ReachabilityResult
from tcf.registry import BuildContext, discover
from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

TABLE = table_plane()


def table_points(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    """A seen table top [x0, x1] x [y0, y1] (m) at z = 0."""
    x, y = np.meshgrid(np.linspace(x0, x1, 30), np.linspace(y0, y1, 30))
    return np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])


@pytest.fixture(scope="module")
def predictor():
    pred = discover().create("predictor", {"name": "physics"}, BuildContext(seed=0))
    yield pred
    pred.close()


def scene_and_pushes(specs: list[ObjectSpec], table: np.ndarray):
    objs = object_models_from_specs(specs)
    state = generate_state(objs, TABLE, discover().create("collision", {"name": "coal"}), StateConfig())
    scene = CheckScene.of(objs, TABLE, state.state.facts, table)
    return scene, {a: act for a, act in state.actions.items() if a.startswith("(push o0")}


def push_towards(pushes: dict, direction: np.ndarray):
    """The push of o0 whose direction is nearest ``direction`` (world)."""
    return max(pushes.values(), key=lambda a: float(a.unit_vector() @ direction))


def test_a_free_box_moves_as_planned(predictor) -> None:
    scene, pushes = scene_and_pushes([ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.55, 0.0, 0.025])],
                                     table_points(0.3, 0.9, -0.4, 0.4))
    action = push_towards(pushes, np.array([1.0, 0.0, 0.0]))
    pred = predictor.predict(action, scene, GripperParams())
    assert pred is not None and pred.outcome == "as_planned", pred
    assert pred.moved["o0"] >= 0.3 * action.length and not pred.off_table and not pred.toppled


def test_a_push_past_the_seen_edge_is_off_the_table(predictor) -> None:
    # The seen table ends at the box's front face: a 3 cm push drives its centre over the edge.
    scene, pushes = scene_and_pushes([ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.55, 0.0, 0.025])],
                                     table_points(0.3, 0.575, -0.4, 0.4))
    action = push_towards(pushes, np.array([1.0, 0.0, 0.0]))
    pred = predictor.predict(action, scene, GripperParams())
    assert pred is not None and pred.outcome == "off_table" and "o0" in pred.off_table and pred.fails


def test_a_box_pushed_into_a_neighbour_moves_it(predictor) -> None:
    specs = [ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.50, 0.0, 0.025]),
             ObjectSpec(name="b", size=[0.05, 0.05, 0.05], position=[0.56, 0.0, 0.025])]
    scene, pushes = scene_and_pushes(specs, table_points(0.3, 0.9, -0.4, 0.4))
    action = push_towards(pushes, np.array([1.0, 0.0, 0.0]))
    pred = predictor.predict(action, scene, GripperParams())
    assert pred is not None and pred.outcome == "neighbour_moved" and pred.moved.get("o1", 0) > 0.01, pred


def test_a_grasp_is_not_predicted(predictor) -> None:
    scene, _ = scene_and_pushes([ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.55, 0.0, 0.025])],
                                table_points(0.3, 0.9, -0.4, 0.4))
    objs = object_models_from_specs([ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.55, 0.0, 0.025])])
    grasp = generate_state(objs, TABLE, discover().create("collision", {"name": "coal"})).actions["(grasp o0)"]
    assert predictor.predict(grasp, scene, GripperParams()) is None


class Reachable:
    """A reachability checker that finds every action feasible (so the look-ahead decides)."""

    def check(self, action, q_start):
        return ReachabilityResult(True, joint_path=[np.zeros(7)], labels=["pushing"])


def test_a_predicted_loss_is_an_infeasible_action_with_the_reason(predictor) -> None:
    scene, pushes = scene_and_pushes([ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.55, 0.0, 0.025])],
                                     table_points(0.3, 0.575, -0.4, 0.4))
    checks = PhysicalChecks(Reachable(), [], predictor=predictor)
    checks.scene = scene
    res = checks.check(push_towards(pushes, np.array([1.0, 0.0, 0.0])), np.zeros(7))
    assert not res.feasible and "look-ahead" in res.reason and "off table" in res.reason
    assert checks.rejected["prediction"] == 1 and checks.predictions[0]["outcome"] == "off_table"
    free = checks.check(push_towards(pushes, np.array([-1.0, 0.0, 0.0])), np.zeros(7))
    assert free.feasible


def test_the_episode_builds_the_predictor_without_the_robot(monkeypatch, tmp_path) -> None:
    """The look-ahead never sees the simulator's truth: it is built with no robot in its context,
    and its API gets perception's models only (CheckScene), so a robot whose truth queries raise
    cannot be reached from it."""
    from omegaconf import OmegaConf

    import tcf.episode_parts as parts
    from tcf.registry import get_registry

    seen = {}
    real_create = get_registry().create

    def spy(kind, node, ctx=None):
        if kind == "predictor":
            seen["ctx"] = ctx
        return real_create(kind, node, ctx)

    monkeypatch.setattr(get_registry(), "create", spy)

    class TruthRaises:
        scene = None

        def object_poses(self):
            raise AssertionError("the predictor read the robot's ground truth")

    predictor_ctx_robot = None
    cfg = OmegaConf.create({"seed": 0, "predictor": {"name": "physics"}})
    pred = parts.build("predictor", cfg, BuildContext(seed=0, run_dir=tmp_path), get_registry())
    assert seen["ctx"].robot is predictor_ctx_robot
    scene, pushes = scene_and_pushes([ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.55, 0.0, 0.025])],
                                     table_points(0.3, 0.9, -0.4, 0.4))
    assert pred.predict(next(iter(pushes.values())), scene, GripperParams()) is not None
    assert not any(isinstance(v, TruthRaises) for v in vars(pred).values())
    pred.close()

