"""State generation with the real collision backends: the thesis's facts (Sec. 4.4) and Ch. 5 poses.

Object models come from scene geometry (tcf.state.from_scene); the checkers are the
``coal`` and ``fcl`` collision plugins, built through the registry. World frame, metres.
"""

from __future__ import annotations

import heapq
import math
from pathlib import Path

import numpy as np
import pytest

from tcf.objects import DIRECTIONS
from tcf.pose import Pose
from tcf.registry import discover
from tcf.scenes.resolve import load_scene_file
from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, StateError, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane
from tcf.state.gripper_model import GripperModel
from tcf.state.predicates import DIST_TOL

CONF_SCENE = Path(__file__).resolve().parents[1] / "conf" / "scene"
TABLE = table_plane(0.0)


def make_checker(name: str):
    """The ``name`` collision backend; the test skips only when its plugin is not installed."""
    pytest.importorskip(f"tcf_{name}", exc_type=ModuleNotFoundError)
    return discover().create("collision", {"name": name})


@pytest.fixture(params=["coal", "fcl"], scope="module")
def checker(request):
    return make_checker(request.param)


def box(name: str, size, xy, yaw: float = 0.0, z0: float = 0.0) -> ObjectSpec:
    """An upright box of full edges ``size`` (m) whose bottom is at ``z0``."""
    position = [xy[0], xy[1], z0 + size[2] / 2]
    return ObjectSpec(name=name, shape="box", size=list(size), position=position, rpy=[0.0, 0.0, yaw])


def facts_of(res, kind: str) -> set[tuple[str, ...]]:
    return {f for f in res.state.facts if f[0] == kind}


def thesis_scene(name: str, density: float = 40_000.0):
    spec = load_scene_file(CONF_SCENE / f"{name}.yaml")
    names = [o.name.removeprefix("thesis_") for o in spec.objects]  # thesis_o1 -> o1, as in the text
    objs = object_models_from_specs(spec.objects, spec.table.height, density, names=names)
    return objs, table_plane(spec.table.height)


# --- block_grasp (Sec. 4.4.2) ---------------------------------------------------------------------


@pytest.mark.parametrize("gap, blocked", [(0.01, True), (0.05, False)])
def test_two_boxes_block_each_others_grasp_at_1_cm_not_at_5_cm(checker, gap, blocked):
    width = 0.065
    specs = [box("a", [0.10, width, 0.06], [0.5, 0.0]), box("b", [0.10, width, 0.06], [0.5, width + gap])]
    res = generate_state(object_models_from_specs(specs), TABLE, checker, StateConfig())
    expected = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1")} if blocked else set()
    assert facts_of(res, "block_grasp") == expected
    assert facts_of(res, "on") == set()


def test_the_palm_blocks_a_narrow_neighbour_5_cm_away(checker):
    # 4 cm wide boxes 5 cm apart: the open fingers (outer faces 4.5 cm from the centre) are
    # 2.5 cm clear of the neighbour (7 cm away), but the 12 cm palm, flush with the tops, reaches
    # 6 cm: 1 cm from the equally tall neighbour, inside the thesis's 2 cm clearance
    # (palm_clearance = grasp_clearance, rules=thesis), outside tcf's 5 mm palm clearance.
    thesis = StateConfig(palm_clearance=0.02)
    specs = [box("a", [0.10, 0.04, 0.06], [0.5, 0.0]), box("b", [0.10, 0.04, 0.06], [0.5, 0.09])]
    res = generate_state(object_models_from_specs(specs), TABLE, checker, thesis)
    assert facts_of(res, "block_grasp") == {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1")}
    res = generate_state(object_models_from_specs(specs), TABLE, checker, StateConfig())
    assert facts_of(res, "block_grasp") == set()
    lower = [box("a", [0.10, 0.04, 0.06], [0.5, 0.0]), box("b", [0.10, 0.04, 0.03], [0.5, 0.09])]
    res = generate_state(object_models_from_specs(lower), TABLE, checker, thesis)
    assert ("block_grasp", "o1", "o0") not in res.state.facts  # a 3 cm neighbour passes under the palm
    # A neighbour 4 mm under the palm's side blocks with tcf's clearance too.
    near = [box("a", [0.10, 0.04, 0.06], [0.5, 0.0]), box("b", [0.10, 0.04, 0.06], [0.5, 0.084])]
    res = generate_state(object_models_from_specs(near), TABLE, checker, StateConfig())
    assert ("block_grasp", "o1", "o0") in res.state.facts


# --- the thesis's Fig. 4.32 (Sec. 4.4.4) ------------------------------------------------------------

FIG_4_32_BLOCK_PUSH = {
    # o0: "(block_push o2 o0 dir1)", "(block_push o2 o0 dir2)", "(block_push o1 o0 dir3) and (block_push o1 o0 dir4)"
    ("block_push", "o2", "o0", "dir1"),
    ("block_push", "o2", "o0", "dir2"),
    ("block_push", "o1", "o0", "dir3"),
    ("block_push", "o1", "o0", "dir4"),
    # o1: "(block_push o0 o1 dir3), (block_push o0 o1 dir4), (block_push o2 o1 dir1) and (block_push o2 o1 dir2)"
    ("block_push", "o0", "o1", "dir3"),
    ("block_push", "o0", "o1", "dir4"),
    ("block_push", "o2", "o1", "dir1"),
    ("block_push", "o2", "o1", "dir2"),
    # o2: "(block_push o0 o2 dir3), (block_push o0 o2 dir4), (block_push o1 o2 dir3) and (block_push o1 o2 dir4)"
    ("block_push", "o0", "o2", "dir3"),
    ("block_push", "o0", "o2", "dir4"),
    ("block_push", "o1", "o2", "dir3"),
    ("block_push", "o1", "o2", "dir4"),
}


@pytest.mark.parametrize("density", [40_000.0, 250_000.0])
def test_fig_4_32_block_push_facts_and_lengths(checker, density):
    objs, table = thesis_scene("thesis_fig_4_32", density)
    # The thesis's one 2 cm clearance around the whole open gripper (tcf's palm has 5 mm).
    res = generate_state(objs, table, checker, StateConfig(palm_clearance=0.02))
    assert facts_of(res, "block_push") == FIG_4_32_BLOCK_PUSH
    # "o0 needs to be pushed 0.21 meters along dir1 to be graspable but it collides with o2"
    assert res.push_lengths[("o0", "dir1")] == pytest.approx(0.21)
    assert res.push_results[("o0", "dir1")].blockers == [2]
    # "o0 is collision-free along dir2 and it has to be pushed 0.06 meters ... but o2 collides
    # with the gripper in the pushing pose"
    assert res.push_lengths[("o0", "dir2")] == pytest.approx(0.06)
    assert res.push_results[("o0", "dir2")].d_min <= 0.0  # the closed gripper at the pushing pose hits o2
    assert res.push_costs[("o0", "dir1")] == 1  # "the closed gripper model is collision-free"
    # o0 and o1 lie side by side: each blocks the other's grasp; o1 also blocks o2's (the plan
    # starts by pushing o2, so o2 is not graspable where it is)
    assert facts_of(res, "block_grasp") == {
        ("block_grasp", "o0", "o1"),
        ("block_grasp", "o1", "o0"),
        ("block_grasp", "o1", "o2"),
    }
    assert facts_of(res, "on") == set() and not res.exhausted


def _successors(state, facts: frozenset, removed: frozenset):
    """Applicable (cost, action, facts, removed) of the thesis domain (Listing 3.1, no ik predicates)."""
    for o in state.objects:
        if o in removed:
            continue
        if not any(f[0] in ("on", "block_grasp") and f[2] == o for f in facts if len(f) == 3):
            kept = frozenset(f for f in facts if not (f[0] in ("on", "block_grasp", "block_push") and f[1] == o))
            yield 1, f"(grasp {o})", kept, removed | {o}
        if any(f[0] == "on" and o in f[1:] for f in facts):
            continue
        for d in DIRECTIONS:
            if any(f[0] == "block_push" and f[2] == o and f[3] == d for f in facts):
                continue
            kept = frozenset(f for f in facts if not (f[0] in ("block_push", "block_grasp") and o in f[1:3]))
            yield state.push_costs[(o, d)], f"(push {o} {d})", kept, removed


def _optimal_plan(state) -> tuple[float, list[str]]:
    """Uniform-cost search to the goal "every object removed"."""
    queue: list = [(0, 0, [], (frozenset(state.facts), frozenset()))]
    seen: set = set()
    tick = 0
    while queue:
        cost, _, plan, (facts, removed) = heapq.heappop(queue)
        if len(removed) == len(state.objects):
            return cost, plan
        if (facts, removed) in seen:
            continue
        seen.add((facts, removed))
        for c, act, f2, r2 in _successors(state, facts, removed):
            tick += 1
            heapq.heappush(queue, (cost + c, tick, plan + [act], (f2, r2)))
    return math.inf, []


def _run_plan(state, plan: list[str]) -> float | None:
    """The cost of executing ``plan`` symbolically, or None when an action is not applicable."""
    facts, removed, total = frozenset(state.facts), frozenset(), 0
    for act in plan:
        step = {a: (c, f2, r2) for c, a, f2, r2 in _successors(state, facts, removed)}
        if act not in step:
            return None
        c, facts, removed = step[act]
        total += c
    return total if len(removed) == len(state.objects) else None


def test_fig_4_32_optimal_plan_is_the_thesis_plan(checker):
    objs, table = thesis_scene("thesis_fig_4_32")
    res = generate_state(objs, table, checker, StateConfig())
    cost, plan = _optimal_plan(res.state)
    # thesis: (push o2 dir1), (grasp o2), (push o0 dir1), (grasp o1), (grasp o0). o2's long axis
    # is free both ways; with our sign rule the cheap side (cost 1) is its dir2.
    thesis = ["(push o2 dir2)", "(grasp o2)", "(push o0 dir1)", "(grasp o1)", "(grasp o0)"]
    assert cost == 5 and _run_plan(res.state, thesis) == 5
    assert plan[0] == "(push o2 dir2)" and sorted(plan) == sorted(thesis)
    assert _run_plan(res.state, ["(grasp o2)"] + thesis[1:]) is None  # o2 is not graspable first
    assert _run_plan(res.state, ["(push o0 dir1)"] + thesis) is None  # o0 cannot go first


# --- push lengths and costs ---------------------------------------------------------------------


def _clearance(checker, objs, pose, skip: set[int], cfg: StateConfig) -> float:
    """Min over the open gripper's pieces at ``pose`` of the distance (m) to the objects not in
    ``skip`` less the piece's clearance (the palm's ``palm_clearance``, the fingers' ``grasp_clearance``)."""
    shapes = [checker.convex(o.hull_vertices) for o in objs]
    pieces = [(checker.convex(p.vertices), cfg.palm_clearance if p.name == "palm" else cfg.grasp_clearance)
              for p in GripperModel(cfg.gripper).open]
    from tcf.pose import Pose

    return min(
        (checker.distance(p, pose, s, Pose()) - c for i, s in enumerate(shapes) if i not in skip for p, c in pieces),
        default=math.inf,
    )


def test_push_lengths_are_steps_and_make_the_object_graspable(checker):
    from tcf.scenes.clutter import generate_clutter
    from tcf.scenes.spec import ClutterSpec, TableSpec

    cfg = StateConfig()
    for seed in range(4):
        objs = object_models_from_specs(generate_clutter(6, seed, ClutterSpec(min_stacks=1), TableSpec()))
        res = generate_state(objs, TABLE, checker, cfg)
        for i, o in enumerate(objs):
            for d in DIRECTIONS:
                length = res.push_lengths[(o.name, d)]
                steps = length / cfg.push_step
                assert abs(steps - round(steps)) < 1e-9 and cfg.min_push_steps <= round(steps) <= cfg.max_push_steps
                act = res.pushes[(o.name, d)]
                assert act.length == length and act.cost == res.push_costs[(o.name, d)] >= 1
                if (o.name, d) in res.exhausted:
                    continue
                now = dict(res.grasps[o.name].waypoints)["grasp"]
                grasp = Pose(now.rotation, now.translation + length * o.direction(d), now.frame)
                skip = {i, *res.push_results[(o.name, d)].blockers, *res.on.supports[i]}
                assert _clearance(checker, objs, grasp, skip, cfg) >= -DIST_TOL


def test_push_cost_follows_the_formula_when_d_min_is_below_n(checker):
    # o0 is pushed along dir1 (+x); its pushing pose (closing point 5 cm behind its rear face,
    # fingers 1 cm thick along x) is 3 cm in front of a 3 cm high box: d_min = 0.03 < n = 0.05.
    specs = [box("a", [0.10, 0.06, 0.05], [0.5, 0.0]), box("c", [0.06, 0.06, 0.03], [0.33, 0.0])]
    res = generate_state(object_models_from_specs(specs), TABLE, checker, StateConfig())
    r = res.push_results[("o0", "dir1")]
    assert r.d_min == pytest.approx(0.03, abs=1e-6)
    assert r.cost == math.ceil(math.exp(100.0 * (0.05 - r.d_min))) == 8
    assert res.push_costs[("o0", "dir2")] == 1  # nothing within 5 cm of the other pushing pose
    assert ("block_push", "o1", "o0", "dir1") not in res.state.facts  # clearance is not collision


def test_an_object_between_long_walls_is_never_graspable_along_them(checker):
    walls = [box("w1", [0.9, 0.05, 0.08], [0.8, 0.06]), box("w2", [0.9, 0.05, 0.08], [0.8, -0.06])]
    specs = [box("a", [0.10, 0.05, 0.06], [0.5, 0.0]), *walls]
    cfg = StateConfig()
    res = generate_state(object_models_from_specs(specs), TABLE, checker, cfg)
    assert ("o0", "dir1") in res.exhausted  # along +x the walls never end within 45 cm
    assert res.push_lengths[("o0", "dir1")] == pytest.approx(cfg.max_push_steps * cfg.push_step)
    assert {("block_push", "o1", "o0", "dir1"), ("block_push", "o2", "o0", "dir1")} <= res.state.facts
    assert ("o0", "dir2") not in res.exhausted  # backwards it leaves them


# --- the result ------------------------------------------------------------------------------------


def test_result_structure_and_determinism(checker):
    objs, table = thesis_scene("thesis_fig_4_32")
    a = generate_state(objs, table, checker, StateConfig())
    b = generate_state(objs, table, checker, StateConfig())
    assert a.state.facts == b.state.facts and a.push_lengths == b.push_lengths and a.push_costs == b.push_costs
    assert a.state.objects == ["o0", "o1", "o2"] and a.state.push_costs == a.push_costs
    assert set(a.grasps) == {"o0", "o1", "o2"} and len(a.pushes) == 12
    assert [n for n, _ in a.grasps["o0"].waypoints] == ["post_grasp", "approach", "grasp"]
    assert [n for n, _ in a.pushes[("o0", "dir1")].waypoints] == ["pre_push", "pushing", "midway", "end", "post_push"]
    assert {"on", "block_grasp", "block_push", "total"} <= set(a.timings)
    assert a.narrow_phase_queries == sum(a.queries.values()) > 0
    # the broad phase leaves far fewer queries than Alg. 3 + 4 done naively (every pair, piece, step)
    assert a.narrow_phase_queries < 100
    doc = a.state.to_dict()
    assert "(block_push o2 o0 dir1)" in doc["facts"] and doc["push_costs"]["o0 dir1"] == 1


def test_empty_scene_and_bad_input(checker):
    res = generate_state([], TABLE, checker, StateConfig())
    assert res.state.facts == set() and res.pushes == {} and res.narrow_phase_queries == 0
    objs = object_models_from_specs([box("a", [0.1, 0.05, 0.05], [0.5, 0.0]), box("b", [0.1, 0.05, 0.05], [0.5, 0.2])])
    with pytest.raises(StateError, match="points down"):
        generate_state(objs, TABLE.flipped(), checker)
    objs[1].name = "o0"
    with pytest.raises(StateError, match="not unique"):
        generate_state(objs, TABLE, checker)
    assert "push_lengths" in generate_state(objs[:1], TABLE, checker).to_dict()


# --- touching neighbours (state.push_contact_tolerance) -------------------------------------------


def test_eroded_sides_shrink_a_box_by_the_tolerance_on_each_side():
    from tcf.state.predicates import eroded_sides

    (obj,) = object_models_from_specs([box("a", [0.10, 0.06, 0.05], [0.5, 0.0], yaw=0.3)])
    verts = np.asarray(obj.hull_vertices, float)
    axes = np.asarray(obj.directions, float)[[0, 2]]
    before = np.ptp(verts @ axes.T, axis=0)
    after = np.ptp(eroded_sides(verts, obj, 0.005) @ axes.T, axis=0)
    np.testing.assert_allclose(before - after, [0.01, 0.01], atol=1e-9)
    np.testing.assert_allclose(np.ptp(eroded_sides(verts, obj, 0.005)[:, 2]), np.ptp(verts[:, 2]))


def test_touching_boxes_slide_along_each_other_but_not_into_each_other(checker):
    """Two 6 cm boxes overlapping 3 mm (perceived hulls of touching boxes): the thesis rule blocks
    every push of either; with the contact tolerance only the push into the neighbour, and the
    push away from it (the gripper would stand between them), stay blocked."""
    specs = [box("a", [0.10, 0.06, 0.06], [0.5, 0.0]), box("b", [0.10, 0.06, 0.06], [0.5, 0.057])]
    objs = object_models_from_specs(specs)
    thesis = generate_state(objs, TABLE, checker, StateConfig(push_contact_tolerance=0.0))
    assert {f[3] for f in facts_of(thesis, "block_push") if f[1:3] == ("o1", "o0")} == set(DIRECTIONS)
    res = generate_state(objs, TABLE, checker, StateConfig())
    blocked = {f[3] for f in facts_of(res, "block_push") if f[1:3] == ("o1", "o0")}
    across = [d for d in DIRECTIONS if abs(objs[0].direction(d)[1]) > 0.9]  # towards / away from b
    assert blocked == set(across)


def test_an_object_between_the_pushing_pose_and_the_pushed_one_blocks_the_push(checker):
    """A 3 cm box touching a long box's rear: the pushing pose (5 cm behind) is clear of it, but the
    gripper would shove it on its way to the long box (Fig. 7.2). Alg. 4 tests the pushing pose only;
    state.push_approach_step tests the approach too."""
    specs = [box("a", [0.13, 0.04, 0.06], [0.5, 0.0]), box("b", [0.04, 0.03, 0.06], [0.5, 0.0355])]
    objs = object_models_from_specs(specs)
    away = next(d for d in DIRECTIONS if objs[0].direction(d)[1] < -0.9)  # from b's side towards -y

    def blocked_by_b(cfg: StateConfig) -> bool:
        return ("block_push", "o1", "o0", away) in generate_state(objs, TABLE, checker, cfg).state.facts

    assert not blocked_by_b(StateConfig(push_approach_step=0.0))
    assert blocked_by_b(StateConfig())
    # The loop's last resort: that fact is a shove, and so are the pushes that run one box into
    # the other (a towards b, b towards a); allowing the shoves takes exactly those out.
    res = generate_state(objs, TABLE, checker, StateConfig())
    thesis = generate_state(objs, TABLE, checker, StateConfig(push_approach_step=0.0))
    assert res.state.facts - thesis.state.facts == {("block_push", "o1", "o0", away)}
    a_to_b = next(d for d in DIRECTIONS if objs[0].direction(d)[1] > 0.9)
    b_to_a = next(d for d in DIRECTIONS if objs[1].direction(d)[1] < -0.9)
    assert res.shove_facts() == {("block_push", "o1", "o0", away), ("block_push", "o1", "o0", a_to_b),
                                 ("block_push", "o0", "o1", b_to_a)}
    assert res.allowing_shoves().state.facts == res.state.facts - res.shove_facts()
    assert res.shove_facts() <= res.state.facts  # the original is left as it was
    # How far each push would shove the other box: a's gripper shoves b the whole length.
    assert res.push_results[("o0", away)].shoves() == {1: res.push_results[("o0", away)].length}
    # A neighbour beside the approach lane, 3 cm clear of it, blocks nothing.
    far = object_models_from_specs([specs[0], box("b", [0.04, 0.03, 0.06], [0.62, 0.0355])])
    assert ("block_push", "o1", "o0", away) not in generate_state(far, TABLE, checker, StateConfig()).state.facts


def test_a_stacked_box_beside_a_box_as_tall_as_its_support_is_grasped_from_higher_up(checker):
    """Alg. 3 with the fingertips 5 mm over the support: the open fingers pass 3 mm over the
    neighbour's top, inside the 2 cm clearance, and the top box was blocked for good (SAPIEN's
    default scene). Raised so the tips clear the neighbour by 2 cm, the fingers still hold 1.7 cm."""
    specs = [box("long", [0.13, 0.04, 0.06], [0.5, 0.0]), box("support", [0.06, 0.04, 0.06], [0.5, 0.0405]),
             box("top", [0.04, 0.03, 0.037], [0.5, 0.0405], z0=0.06)]
    objs = object_models_from_specs(specs)

    def top_grasp(cfg: StateConfig):
        res = generate_state(objs, TABLE, checker, cfg)
        tip = dict(res.grasps["o2"].waypoints)["grasp"]
        tip_z = (tip.translation + cfg.gripper.closing_point_to_tip * tip.rotation[:, 2])[2]
        return {f[1] for f in facts_of(res, "block_grasp") if f[2] == "o2"}, tip_z

    blockers, tip_z = top_grasp(StateConfig(raised_grasp_min_hold=0.0))
    assert blockers == {"o0"} and tip_z == pytest.approx(0.065, abs=1e-6)
    blockers, tip_z = top_grasp(StateConfig())
    assert not blockers and tip_z == pytest.approx(0.06 + 0.02, abs=1e-6)
    # Asking for more than the 1.7 cm left to hold keeps the thesis grasp and its block.
    assert top_grasp(StateConfig(raised_grasp_min_hold=0.02))[0] == {"o0"}


def test_the_state_plans_with_the_robots_tool_frame(checker):
    """The robot moves its tool frame (the pads' closing point) to the planned poses: with the
    Panda's 0.89 cm from closing point to fingertip instead of the thesis's 2.25 cm, a 3 cm box's
    grasp comes down 1.36 cm lower, its fingertips again 5 mm over the table."""
    from tcf.gripper import GripperParams

    robot = GripperParams(closing_point_to_tip=0.0089, finger_thickness=0.0265, palm_width=0.2)
    cfg = StateConfig().with_robot_tool(robot)
    assert cfg.gripper.closing_point_to_tip == 0.0089
    assert cfg.gripper.finger_thickness == StateConfig().gripper.finger_thickness  # the collision model stays
    assert StateConfig(tool_from_robot=False).with_robot_tool(robot).gripper == StateConfig().gripper
    assert StateConfig().with_robot_tool(None).gripper == StateConfig().gripper  # no robot (a cloud file)
    objs = object_models_from_specs([box("low", [0.05, 0.04, 0.03], [0.5, 0.0])])

    def closing_z(c: StateConfig) -> float:
        return dict(generate_state(objs, TABLE, checker, c).grasps["o0"].waypoints)["grasp"].translation[2]

    assert closing_z(StateConfig()) == pytest.approx(0.005 + 0.0225, abs=1e-6)
    assert closing_z(cfg) == pytest.approx(0.005 + 0.0089, abs=1e-6)
