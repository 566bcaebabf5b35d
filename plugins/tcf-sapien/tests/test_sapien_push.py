"""Pushing and sliding in PhysX as in PyBullet (the reference backend): the same scene and the
same commands on both backends leave the boxes at the same places.

The planner's push model (a push of length L moves the object L) was tuned on PyBullet; the
SAPIEN backend must give the same contact friction for it to hold there. Bullet combines two
surfaces' coefficients by their product, PhysX by their mean: without the backend's
``friction_combine="multiply"`` a 0.8 box on the 0.6 table slides with 0.7 instead of 0.48,
stops a third sooner, and a scripted push leaves it 4-5 mm short of where PyBullet leaves it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from tcf.execution import ExecutionParams, Executor
from tcf.registry import BuildContext, discover
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.state.config import StateConfig
from tcf.state.from_scene import object_models_from_specs, table_plane
from tcf.state.gripper_model import GripperModel
from tcf.state.poses import all_push_geometries, grasp_pose, push_action

pytestmark = [pytest.mark.sapien, pytest.mark.pybullet, pytest.mark.ik]

REGISTRY = discover()
BACKENDS = ("pybullet", "sapien")
SPEED = 0.5  # initial sliding speed of the box (m/s)


@pytest.fixture(scope="module", autouse=True)
def _needs_backends() -> None:
    for kind, name in (("robot", "pybullet"), ("robot", "sapien"), ("reachability", "ik")):
        if name not in REGISTRY.names(kind):
            pytest.skip(f"needs the {name} {kind} plugin")


def _robot(backend: str, scene: SceneSpec) -> Any:
    """A backend of the default config (SAPIEN without the renderer) with ``scene`` loaded."""
    cfg = REGISTRY.get("robot", backend).config()
    if backend == "sapien":
        cfg.render = False  # physics only: the test renders nothing
    robot = REGISTRY.create("robot", cfg, BuildContext(seed=0))
    robot.load_scene(scene)
    return robot


def _set_velocity(robot: Any, name: str, velocity: list[float]) -> None:
    """Give the object ``name`` a linear velocity (m/s, world), through each engine's API."""
    if hasattr(robot, "object_entity"):  # SAPIEN
        robot._rigid(robot.object_entity(name)).set_linear_velocity(velocity)
    else:  # PyBullet
        import pybullet as p

        p.resetBaseVelocity(robot.object_body(name), velocity, [0.0, 0.0, 0.0], physicsClientId=robot.client_id)


def _slide(backend: str, on_box: bool) -> float:
    """Distance (m) a 5 cm, 0.1 kg box (friction 0.8) slides from 0.5 m/s along +x, on the
    0.6 table or on a heavy box of the same 0.8 friction."""
    objects = [ObjectSpec("b", "box", [0.05] * 3, [0.5, 0.0, 0.025 + (0.03 if on_box else 0.0)], mass=0.1)]
    if on_box:
        objects.insert(0, ObjectSpec("base", "box", [0.4, 0.2, 0.03], [0.6, 0.0, 0.015], mass=5.0))
    robot = _robot(backend, SceneSpec("slide", TableSpec(), BinSpec(), objects))
    try:
        x0 = float(robot.object_poses()["b"].translation[0])
        _set_velocity(robot, "b", [SPEED, 0.0, 0.0])
        robot.step(1.0)
        return float(robot.object_poses()["b"].translation[0]) - x0
    finally:
        robot.close()


@pytest.mark.parametrize("on_box", [False, True], ids=["box_on_table", "box_on_box"])
def test_a_sliding_box_stops_where_it_stops_in_pybullet(on_box: bool) -> None:
    # Coulomb sliding stops after v^2 / (2 mu g): 26 mm for Bullet's 0.8 x 0.6 = 0.48 on the
    # table, 20 mm for 0.8 x 0.8 = 0.64 box on box (PhysX's means gave 17 and 15 mm).
    pb, sap = (_slide(b, on_box) for b in BACKENDS)
    mu = [SPEED**2 / (2 * 9.81 * d) for d in (pb, sap)]
    assert sap == pytest.approx(pb, rel=0.05), (
        f"slid {sap * 1000:.1f} mm in SAPIEN, {pb * 1000:.1f} mm in PyBullet (effective friction {mu[1]:.3f} vs {mu[0]:.3f})"
    )


def _scripted_push(backend: str, length: float) -> float:
    """Displacement (m) along the push of a 5 cm box pushed ``length`` m along +x by the
    executor, on the planner's push waypoints for the box's exact shape, along the ik checker's
    joint path: what the loop does for a `(push o0 dirK)`."""
    scene = SceneSpec("push", TableSpec(), BinSpec(), [ObjectSpec("b", "box", [0.05] * 3, [0.5, 0.0, 0.025], mass=0.1)])
    robot = _robot(backend, scene)
    try:
        reach = REGISTRY.create("reachability", REGISTRY.get("reachability", "ik").config(),
                                BuildContext(seed=0, robot=robot))
        cfg = StateConfig(gripper=robot.arm.gripper)
        table = table_plane(scene.table.height)
        model = object_models_from_specs(scene.objects, scene.table.height)[0]
        # The direction along +x (a cube's dir1 is either side of its top: perception.directions_from_outline).
        geometry = next(g for g in all_push_geometries(model, table, cfg, GripperModel(robot.arm.gripper)).values()
                        if g.vector[0] > 0.99)
        assert not geometry.thin  # the wide push: fingers side by side across the push
        action = push_action(model, geometry, length, 1, grasp_pose(model, table, cfg), table, cfg)
        path = reach.check(action, robot.arm.home)
        assert path.feasible, path.reason
        outcome = Executor(robot, reach, ExecutionParams()).execute(
            action, path, np.asarray(model.top_centroid) - [0.0, 0.0, 0.01]
        )
        assert outcome.target == "b" and outcome.along is not None
        return float(outcome.along)
    finally:
        robot.close()


@pytest.mark.parametrize("length", [0.03, 0.06])
def test_a_scripted_push_moves_the_box_as_in_pybullet(length: float) -> None:
    # Both engines move the box with the fingers (30.5 mm for a 3 cm push), then the lift to
    # post_push carries it about 4 mm further on the 0.48 table; on PhysX's 0.7 it stayed put.
    pb, sap = (_scripted_push(b, length) for b in BACKENDS)
    assert abs(sap - pb) < 0.002, f"{length * 100:.0f} cm push: SAPIEN {sap * 1000:.1f} mm, PyBullet {pb * 1000:.1f} mm"
    assert abs(sap - length) < 0.006, f"{length * 100:.0f} cm push moved the box {sap * 1000:.1f} mm"


def test_physx_friction_means_are_bullet_products() -> None:
    from tcf_sapien.backend import physx_friction
    from tcf_sapien.config import SapienConfig

    ref = 0.8  # the objects' friction
    for other in (0.5, 0.6, 0.8, 1.0):  # robot links, table, objects, finger pads
        mean = (physx_friction(ref, ref) + physx_friction(other, ref)) / 2.0
        assert mean == pytest.approx(ref * other)
    assert physx_friction(0.3, ref) == 0.0  # below half the reference: clipped (PhysX needs >= 0)
    assert physx_friction(0.3, ref, "average") == 0.3
    with pytest.raises(ValueError, match="friction_combine"):
        SapienConfig(friction_combine="max")
