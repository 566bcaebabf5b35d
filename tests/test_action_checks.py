"""The physical pre-checks (tcf.decision.checks): grasp width, grip depth, push tipping and table edge, on
modelled boxes (world, m); each applies to the kinds that name it, in the order of loop.checks."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.config import LoopConfig
from tcf.decision.checks import GripDepth, PhysicalChecks, TableEdge, Tipping, build_checks
from tcf.errors import ConfigError
from tcf.gripper import GripperParams
from tcf.interfaces.reachability import ReachabilityResult
from tcf.objects import DIRECTIONS
from tcf.registry import discover
from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

TABLE = table_plane(0.0)


class Feasible:
    """An inner checker that accepts everything and counts its calls."""

    def __init__(self) -> None:
        self.calls = 0

    def check(self, action, q_start):  # noqa: ANN001, ANN201
        self.calls += 1
        return ReachabilityResult(True)


def box(name: str, size, xy, z0: float = 0.0) -> ObjectSpec:
    return ObjectSpec(name=name, shape="box", size=list(size), position=[xy[0], xy[1], z0 + size[2] / 2])


def checks_for(specs, friction: float = 0.5, margin: float = 0.004, edge: float = 0.04):
    pytest.importorskip("tcf_coal", exc_type=ModuleNotFoundError)
    objs = object_models_from_specs(specs)
    res = generate_state(objs, TABLE, discover().create("collision", {"name": "coal"}), StateConfig())
    inner = Feasible()
    lcfg = LoopConfig(grasp_width_margin=margin, push_tipping_friction=friction, table_edge_margin=edge)
    pc = PhysicalChecks.from_config(inner, GripperParams(), lcfg)
    pc.update(objs, TABLE, res.state.facts)
    return pc, res, inner, objs


def check(pc: PhysicalChecks, name: str):
    """The check called ``name`` of ``pc``."""
    return next(c for c in pc.checks if c.name == name)


def across_and_along(objs, res, name: str = "o0"):
    """The pushes of ``name`` across its 4 cm width and along its 10 cm length."""
    y = {d: abs(objs[0].direction(d)[1]) for d in DIRECTIONS}
    across = [res.pushes[(name, d)] for d in DIRECTIONS if y[d] > 0.9]
    along = [res.pushes[(name, d)] for d in DIRECTIONS if y[d] < 0.1]
    return across, along


def test_a_tall_thin_box_tips_when_pushed_across_its_width_not_along_its_length():
    pc, res, inner, objs = checks_for([box("tall", [0.10, 0.04, 0.10], [0.5, 0.0])])
    across, along = across_and_along(objs, res)
    assert len(across) == 2 and len(along) == 2
    for act in across:
        h, e = check(pc, "tipping").measure(act, pc.scene)
        assert e == pytest.approx(0.04, abs=0.004)
        # fingertips 4.5 cm below the 5 mm palm clearance over the top: contact 6 .. 10 cm
        assert h == pytest.approx(0.08, abs=0.005)
        result = pc.check(act, np.zeros(7))
        assert not result.feasible and result.failed_waypoint == "pushing"
        assert "tip it over" in result.reason and "loop.push_tipping_friction" in result.reason
    for act in along:
        assert pc.check(act, np.zeros(7)).feasible
    assert inner.calls == 2  # only the feasible ones reach the reachability plugin


def test_a_low_box_never_tips_and_friction_zero_turns_the_check_off():
    pc, res, _, _ = checks_for([box("low", [0.10, 0.04, 0.04], [0.5, 0.0])])
    assert all(check(pc, "tipping").reject(res.pushes[("o0", d)], pc.scene) is None for d in DIRECTIONS)
    pc, res, _, objs = checks_for([box("tall", [0.10, 0.04, 0.10], [0.5, 0.0])], friction=0.0)
    assert all(pc.check(res.pushes[("o0", d)], np.zeros(7)).feasible for d in DIRECTIONS)


def test_a_stacked_box_is_measured_from_its_support():
    """A 4 cm cube on a 6 cm box: the push acts about 4 cm above the box top, not 8 cm above the table."""
    pc, res, _, objs = checks_for([box("base", [0.10, 0.10, 0.06], [0.5, 0.0]),
                                   box("top", [0.04, 0.04, 0.04], [0.5, 0.0], z0=0.06)])
    top = next(o.name for o in objs if o.top_height > 0.09)
    assert pc.scene.supports[top] == pytest.approx(0.06, abs=0.003)
    h, _ = check(pc, "tipping").measure(res.pushes[(top, "dir1")], pc.scene)
    assert 0.0 < h < 0.04


def test_grasps_wider_than_the_open_gripper_minus_the_margin_are_rejected():
    pc, res, _, _ = checks_for([box("wide", [0.10, 0.068, 0.05], [0.5, 0.0]), box("ok", [0.10, 0.05, 0.05], [0.5, 0.2])])
    wide = pc.check(res.grasps["o0"], np.zeros(7))
    assert not wide.feasible and wide.failed_waypoint == "grasp" and "loop.grasp_width_margin" in wide.reason
    assert pc.check(res.grasps["o1"], np.zeros(7)).feasible


def test_a_grasp_raised_over_its_object_is_rejected_for_grip_depth():
    from dataclasses import replace

    from tcf.pose import Pose

    pc, res, _, _ = checks_for([box("b", [0.08, 0.05, 0.05], [0.5, 0.0])])
    grasp = res.grasps["o0"]
    depth: GripDepth = check(pc, "grip_depth")
    assert depth.depth(grasp, pc.scene) == pytest.approx(0.045, abs=0.003)  # the whole finger: 2.25 cm + 2.25 cm
    assert pc.check(grasp, np.zeros(7)).feasible
    raised = replace(grasp, waypoints=[(n, Pose(p.rotation, p.translation + [0, 0, 0.04], p.frame, p.child))
                                       for n, p in grasp.waypoints])
    assert depth.depth(raised, pc.scene) == pytest.approx(0.005, abs=0.003)
    result = pc.check(raised, np.zeros(7))
    assert not result.feasible and "loop.min_grip_depth" in result.reason


def test_a_push_that_leaves_its_object_at_the_table_edge_is_rejected():
    def table_grid(x_max: float) -> np.ndarray:  # the seen table: x 0.30 .. x_max, y -0.30 .. 0.30
        xs, ys = np.meshgrid(np.linspace(0.30, x_max, 30), np.linspace(-0.30, 0.30, 30))
        return np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)

    pc, res, inner, objs = checks_for([box("b", [0.06, 0.04, 0.04], [0.5, 0.0])])
    pc.update(objs, TABLE, res.state.facts, table_grid(0.70))
    assert pc.scene.inside_table(np.array([0.5, 0.0, 0.02])) == pytest.approx(0.20)
    assert pc.scene.inside_table(np.array([0.72, 0.0, 0.02])) == pytest.approx(-0.02)
    assert all(pc.check(res.pushes[("o0", d)], np.zeros(7)).feasible for d in DIRECTIONS)
    # the far edge 5.5 cm past the object's centre: the push away from the robot (+x) leaves it
    # 0.5 cm + 3 cm push + 2 cm overshoot past the 4 cm margin; the others stay on the table
    pc.update(objs, TABLE, res.state.facts, table_grid(0.555))
    for d in DIRECTIONS:
        result = pc.check(res.pushes[("o0", d)], np.zeros(7))
        away = objs[0].direction(d)[0] > 0.9
        assert result.feasible != away, d
        if away:
            assert "loop.table_edge_margin" in result.reason
    off, res, _, objs = checks_for([box("b", [0.06, 0.04, 0.04], [0.5, 0.0])], edge=0.0)  # 0: off
    off.update(objs, TABLE, res.state.facts, table_grid(0.555))
    assert all(off.check(res.pushes[("o0", d)], np.zeros(7)).feasible for d in DIRECTIONS)


def test_a_shove_that_leaves_the_shoved_neighbour_at_the_table_edge_is_rejected():
    """Two touching 6 x 4 cm boxes in a row along x: pushing a into b (+x) is blocked by b, a shove
    of b by about the push length; the table-edge check tests b's predicted place as well as a's."""
    def table_grid(x_max: float) -> np.ndarray:
        xs, ys = np.meshgrid(np.linspace(0.30, x_max, 30), np.linspace(-0.30, 0.30, 30))
        return np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)

    pc, res, _, objs = checks_for([box("a", [0.06, 0.04, 0.04], [0.5, 0.0]), box("b", [0.06, 0.04, 0.04], [0.559, 0.0])])
    into = next(d for d in DIRECTIONS if objs[0].direction(d)[0] > 0.9)
    assert ("block_push", "o1", "o0", into) in res.shove_facts()
    push = res.pushes[("o0", into)]
    (name, place), = push.shoved
    assert name == "o1" and place[0] > objs[1].centroid[0] + 0.02  # b moves on by about the push length
    pc.update(objs, TABLE, res.state.facts, table_grid(0.80))
    assert pc.check(push, np.zeros(7)).feasible  # far from the edge
    edge = place[0] + 0.02  # the seen table ends 2 cm past b's predicted centre; a's stays inside
    pc.update(objs, TABLE, res.state.facts, table_grid(edge))
    assert pc.scene.inside_table(dict(push.predicted)["grasp"].translation) > 0.04
    result = pc.check(push, np.zeros(7))
    assert not result.feasible and "o1, shoved along" in result.reason and "loop.table_edge_margin" in result.reason


def test_tipping_is_soft_it_can_be_allowed_and_counts_its_rejections():
    pc, res, _, objs = checks_for([box("tall", [0.10, 0.04, 0.10], [0.5, 0.0])])
    across, _ = across_and_along(objs, res)
    assert not pc.check(across[0], np.zeros(7)).feasible and pc.rejected["tipping"] == 1
    with pc.allowing("tipping"):
        assert pc.check(across[0], np.zeros(7)).feasible
    assert not pc.check(across[0], np.zeros(7)).feasible and pc.rejected["tipping"] == 2  # allowed only in the block
    pc.update(objs, TABLE, res.state.facts)
    assert pc.rejected["tipping"] == 0


def test_a_check_applies_only_to_the_kinds_that_name_it_in_the_configured_order():
    """The tipping check rejects the tall box's pushes; its grasp is not tipping's business. Without the
    tipping check in loop.checks (or a kind that does not name it) the pushes pass; the order decides
    which of two failing checks answers."""
    pc, res, inner, objs = checks_for([box("tall", [0.10, 0.04, 0.10], [0.5, 0.0])])
    across, _ = across_and_along(objs, res)
    assert not pc.check(across[0], np.zeros(7)).feasible
    assert pc.rejection(res.grasps["o0"]) is None
    without = PhysicalChecks(Feasible(), build_checks(["grasp_width", "grip_depth", "table_edge"], GripperParams(),
                                                      LoopConfig()))
    without.update(objs, TABLE, res.state.facts)
    assert without.check(across[0], np.zeros(7)).feasible

    class EdgeFirst(TableEdge):  # rejects everything: the first in the list answers
        def reject(self, action, scene):  # noqa: ANN001, ANN201
            return "edge"

    both = [EdgeFirst(0.04), Tipping(GripperParams(), 0.5)]
    for order, why in ((both, "edge"), (both[::-1], "tip it over")):
        ordered = PhysicalChecks(Feasible(), order)
        ordered.update(objs, TABLE, res.state.facts)
        assert why in ordered.check(across[0], np.zeros(7)).reason


def test_unknown_check_names_are_config_errors_that_list_the_known_ones():
    with pytest.raises(ConfigError, match="loop.checks.*unknown check.*tiping") as err:
        LoopConfig(checks=["grasp_width", "tiping"])
    assert "table_edge" in err.value.one_line()
    with pytest.raises(ConfigError, match="a check twice"):
        build_checks(["tipping", "tipping"], GripperParams(), LoopConfig())
    with pytest.raises(ConfigError, match="loop.last_resorts.*unknown"):
        LoopConfig(last_resorts=["shove", "pray"])


def test_obstacles_go_to_an_inner_checker_that_takes_them_and_nowhere_else():
    class WithObstacles(Feasible):
        hulls = None

        def set_obstacles(self, hulls):  # noqa: ANN001, ANN201
            self.hulls = hulls

    inner = WithObstacles()
    PhysicalChecks(inner, []).set_obstacles([np.zeros((4, 3))])
    assert len(inner.hulls) == 1
    PhysicalChecks(Feasible(), []).set_obstacles([np.zeros((4, 3))])  # a checker without obstacles: nothing
