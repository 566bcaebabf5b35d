"""tcf.state without a collision engine: config, gripper model, poses, costs, broad phase, models.

World frame, metres. Object models come from scene geometry (tcf.state.from_scene), as a
top-down sensor and the perception would build them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tcf.gripper import GripperParams
from tcf.objects import DIRECTIONS
from tcf.scenes.spec import ObjectSpec
from tcf.state import GripperModel, StateConfig, push_cost
from tcf.state.broadphase import project_sets, separation, sweep_interval, unique_axes
from tcf.state.from_scene import object_models_from_specs, table_plane, visible_top_points
from tcf.state.gripper_model import BOX_EDGES
from tcf.state.poses import all_push_geometries, grasp_action, grasp_pose, push_action, push_waypoints

TABLE = table_plane(0.0)


def box(name: str, size, xy, yaw: float = 0.0, z0: float = 0.0) -> ObjectSpec:
    """An upright box of full edges ``size`` (m) whose bottom is at ``z0``."""
    position = [xy[0], xy[1], z0 + size[2] / 2]
    return ObjectSpec(name=name, shape="box", size=list(size), position=position, rpy=[0.0, 0.0, yaw])


def model(spec: ObjectSpec, density: float = 40_000.0):
    return object_models_from_specs([spec], 0.0, density)[0]


def right_handed(rot: np.ndarray) -> bool:
    return np.allclose(rot.T @ rot, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(rot), 1.0)


# --- config and cost ---------------------------------------------------------------------------


def test_config_defaults_are_the_thesis_values():
    cfg = StateConfig()
    assert (cfg.grasp_clearance, cfg.push_step, cfg.pushing_distance) == (0.02, 0.03, 0.05)
    assert (cfg.cost_k, cfg.cost_n, cfg.closing_depth) == (100.0, 0.05, 0.0225)
    assert (cfg.approach_distance, cfg.lift_height, cfg.on_threshold) == (0.10, 0.30, 100.0)
    assert cfg.gripper == GripperParams(opening_width=0.08)  # the thesis's gripper but the Panda's 8 cm opening
    assert cfg.on_threshold_area == pytest.approx(4e-4)  # 100 points at 250000 /m^2 = 4 cm^2
    assert cfg.max_push_steps == 15


def test_config_rejects_bad_values_and_accepts_a_gripper_mapping():
    from tcf.errors import ConfigError

    with pytest.raises(ConfigError, match="state.push_step"):
        StateConfig(push_step=0.0)
    with pytest.raises(ConfigError, match="state.max_push_length"):
        StateConfig(max_push_length=0.01)
    with pytest.raises(ConfigError, match="state.grasp_clearance"):
        StateConfig(grasp_clearance=-0.01)
    assert StateConfig(gripper={"opening_width": 0.08}).gripper.opening_width == 0.08


@pytest.mark.parametrize(
    "d_min, expected",
    [(0.05, 1), (0.2, 1), (math.inf, 1), (0.05 - 1e-9, 1), (0.04, 3), (0.03, 8), (0.0, 149), (-0.01, 149)],
)
def test_push_cost_formula(d_min, expected):
    # ceil(exp(100 (0.05 - d))): e^1 = 2.72 -> 3, e^2 = 7.39 -> 8, e^5 = 148.4 -> 149
    assert push_cost(d_min, StateConfig()) == expected


# --- gripper model -----------------------------------------------------------------------------


def test_gripper_model_geometry_in_the_tool_frame():
    g = GripperModel()
    left, right, palm = g.open
    # open fingers: inner faces at +-3.5 cm, 1 cm thick, tips 2.25 cm ahead of the closing point
    assert right.vertices[:, 1].min() == pytest.approx(0.035) and right.vertices[:, 1].max() == pytest.approx(0.045)
    assert left.vertices[:, 1].max() == pytest.approx(-0.035)
    assert right.vertices[:, 2].max() == pytest.approx(0.0225) and right.vertices[:, 2].min() == pytest.approx(-0.0225)
    assert np.ptp(right.vertices[:, 0]) == pytest.approx(0.02)
    # closed: inner faces at +-1.5 cm
    assert g.closed[1].vertices[:, 1].min() == pytest.approx(0.015)
    # palm behind the finger bases, 12 x 4 x 6 cm
    assert palm.vertices[:, 2].max() == pytest.approx(g.finger_base) == pytest.approx(-0.0225)
    assert np.ptp(palm.vertices, axis=0) == pytest.approx([0.04, 0.12, 0.06])
    assert g.front_wide == pytest.approx(0.01) and g.front_thin == pytest.approx(0.025)
    assert len(BOX_EDGES) == 12 and len(g.vertices()) == 3


def test_gripper_vertices_are_placed_by_a_pose():
    from tcf.pose import Pose

    g = GripperModel()
    pose = Pose.from_rpy([0.5, 0.1, 0.3], [np.pi, 0.0, 0.2])
    placed = g.vertices(pose, closed=True)
    assert np.allclose(placed[2], pose.apply(g.closed[2].vertices))


# --- grasp poses (Sec. 5.2) ---------------------------------------------------------------------


def test_grasp_pose_of_a_box():
    o = model(box("b", [0.12, 0.05, 0.08], [0.5, 0.1], yaw=0.4))
    cfg = StateConfig()
    pose = grasp_pose(o, TABLE, cfg)
    rot = pose.rotation
    assert right_handed(rot)
    assert np.allclose(rot[:, 2], [0, 0, -1], atol=1e-9)  # approach: down, the third principal direction
    assert abs(rot[:, 1] @ o.directions[0]) < 1e-9  # closing direction orthogonal to the principal axis
    assert np.allclose(rot[:, 0], o.directions[0], atol=1e-9)
    assert np.allclose(pose.translation, o.top_centroid + [0, 0, -0.0225])  # 2.25 cm below the top centroid
    act = grasp_action(o, TABLE, cfg)
    names = [n for n, _ in act.waypoints]
    assert names == ["post_grasp", "approach", "grasp"] and act.pddl == "(grasp o0)"
    wp = dict(act.waypoints)
    assert np.allclose(wp["approach"].translation - pose.translation, [0, 0, 0.10])
    assert np.allclose(wp["post_grasp"].translation - pose.translation, [0, 0, 0.30])
    assert all(p.frame == "world" and p.child == "tool" for _, p in act.waypoints)


def test_grasp_depth_keeps_the_fingertips_above_the_table():
    o = model(box("low", [0.10, 0.04, 0.03], [0.5, 0.0]))
    g = GripperParams()
    tip = grasp_pose(o, TABLE, StateConfig()).translation[2] - g.closing_point_to_tip  # tool z points down
    assert tip == pytest.approx(0.005)  # tip_clearance above the table
    thesis = grasp_pose(o, TABLE, StateConfig(tip_clearance=0.0))
    assert thesis.translation[2] == pytest.approx(0.03 - 0.0225)
    # a stacked object: the tips stay above the top of its support
    support = grasp_pose(o, TABLE, StateConfig(), support=0.02)
    assert support.translation[2] - g.closing_point_to_tip >= 0.02 + 0.005 - 1e-9


# --- push poses (Sec. 5.1, Eq. 5.1.1) -------------------------------------------------------------


def test_push_geometry_thin_and_wide():
    # a 4.5 cm wide, 19 cm long box: thin across dir1/dir2, wide across dir3/dir4
    o = model(box("b", [0.19, 0.045, 0.06], [0.44, 0.03]))
    cfg = StateConfig()
    geoms = all_push_geometries(o, TABLE, cfg, GripperModel())
    n = TABLE.normal
    for d in DIRECTIONS:
        geo = geoms[d]
        rot = geo.pushing_pose.rotation
        assert right_handed(rot)
        assert np.allclose(rot[:, 2], -n)
        assert np.allclose(geo.vector, o.direction(d))
        # closing point 5 cm behind the object's rear extent, at the height where the finger
        # bases are 5 mm above the top (fingers touch the object, the palm does not)
        behind = (o.centroid - geo.pushing_pose.translation) @ geo.vector
        assert behind == pytest.approx(geo.rear_extent + 0.05)
        assert geo.pushing_pose.translation[2] == pytest.approx(0.06 + 0.005 - 0.0225)
    assert geoms["dir1"].thin and geoms["dir2"].thin
    assert not geoms["dir3"].thin and not geoms["dir4"].thin
    assert geoms["dir1"].rear_extent == pytest.approx(0.095, abs=1e-6)
    assert geoms["dir3"].width_across == pytest.approx(0.19, abs=1e-6)
    # thin: closing direction along the push; wide: tool x = -push (Eq. 5.1.1: row 1 is dir2 for dir1)
    assert np.allclose(geoms["dir1"].pushing_pose.rotation[:, 1], o.direction("dir1"))
    wide = geoms["dir3"].pushing_pose.rotation
    assert np.allclose(wide[:, 0], o.direction("dir4"))  # -dir3
    assert abs(wide[:, 1] @ o.direction("dir1")) == pytest.approx(1.0)  # closing orthogonal to the push


def test_eq_5_1_1_for_a_wide_object_along_dir1():
    o = model(box("w", [0.10, 0.06, 0.05], [0.5, 0.0]))  # 6 cm across dir1: wide
    rot = all_push_geometries(o, TABLE, StateConfig(), GripperModel())["dir1"].pushing_pose.rotation
    # rows of the thesis's R = (dir2, dir4, -n); ours: columns x = dir2, y = dir3 (the right-handed sign), z = -n
    assert np.allclose(rot[:, 0], o.direction("dir2"))
    assert np.allclose(rot[:, 1], o.direction("dir3"))
    assert np.allclose(rot[:, 2], [0, 0, -1])


def test_push_waypoints_and_predicted_grasp():
    o = model(box("b", [0.10, 0.06, 0.05], [0.5, 0.0]))
    cfg = StateConfig()
    geo = all_push_geometries(o, TABLE, cfg, GripperModel())["dir1"]
    grasp = grasp_pose(o, TABLE, cfg)
    act = push_action(o, geo, 0.09, 7, grasp, TABLE, cfg)
    assert act.pddl == "(push o0 dir1)" and act.length == 0.09 and act.cost == 7
    wp = dict(act.waypoints)
    assert [n for n, _ in act.waypoints] == ["pre_push", "pushing", "midway", "end", "post_push"]
    d = geo.vector
    assert np.allclose(wp["pre_push"].translation - wp["pushing"].translation, [0, 0, 0.30])
    assert np.allclose(wp["post_push"].translation - wp["end"].translation, [0, 0, 0.30])
    assert np.allclose(wp["midway"].translation, (wp["pushing"].translation + wp["end"].translation) / 2)
    # the fingers' front reaches the object's rear after 5 cm - 1 cm, then moves it 9 cm
    travel = (wp["end"].translation - wp["pushing"].translation) @ d
    assert travel == pytest.approx(0.05 - geo.front_extent + 0.09)
    assert all(np.allclose(p.rotation, geo.pushing_pose.rotation) for _, p in act.waypoints)
    pred = dict(act.predicted_grasp)
    assert list(pred) == ["post_grasp", "approach", "grasp"]
    assert np.allclose(pred["grasp"].translation, grasp.translation + (0.09 + cfg.predicted_overshoot) * d)
    # the thesis's literal end point: the closing point at the object centroid + length
    literal = dict(push_waypoints(geo, 0.09, TABLE, StateConfig(end_at_centroid=True)))
    assert np.allclose(literal["end"].translation[:2], (o.centroid + 0.09 * d)[:2])


# --- broad phase ---------------------------------------------------------------------------------


def _aabb_distance(lo_a, hi_a, lo_b, hi_b) -> float:
    gap = np.maximum(0.0, np.maximum(lo_b - hi_a, lo_a - hi_b))
    return float(np.linalg.norm(gap))


def test_separation_is_a_lower_bound_and_exact_on_face_axes():
    rng = np.random.default_rng(0)
    axes = unique_axes(np.concatenate([np.eye(3), -np.eye(3), [[1.0, 1.0, 0.0]]]))
    assert len(axes) == 4
    for _ in range(200):
        lo_a, lo_b = rng.uniform(-0.2, 0.2, 3), rng.uniform(-0.2, 0.2, 3)
        hi_a, hi_b = lo_a + rng.uniform(0.01, 0.1, 3), lo_b + rng.uniform(0.01, 0.1, 3)
        va = np.array([[x, y, z] for x in (lo_a[0], hi_a[0]) for y in (lo_a[1], hi_a[1]) for z in (lo_a[2], hi_a[2])])
        vb = np.array([[x, y, z] for x in (lo_b[0], hi_b[0]) for y in (lo_b[1], hi_b[1]) for z in (lo_b[2], hi_b[2])])
        lo, hi = project_sets([va, vb], axes)
        bound = float(separation(lo[0], hi[0], lo[1], hi[1]))
        true = _aabb_distance(lo_a, hi_a, lo_b, hi_b)
        assert bound <= true + 1e-12
        if true == 0.0:
            assert bound <= 0.0


def test_sweep_interval_of_a_translated_box():
    axes = np.eye(3)
    a = np.array([[x, y, z] for x in (0, 0.1) for y in (0, 0.1) for z in (0, 0.1)], float)
    b = a + [0.5, 0.05, 0.0]
    lo, hi = project_sets([a, b], axes)
    s = axes @ np.array([1.0, 0.0, 0.0])
    t_lo, t_hi = sweep_interval(lo[0], hi[0], s, lo[1], hi[1], 0.02)
    assert (t_lo, t_hi) == pytest.approx((0.38, 0.62))  # within 2 cm from x = 0.4 - 0.02 to 0.6 + 0.02
    # moving sideways along y never reaches a box 0.5 m away in x
    t_lo, t_hi = sweep_interval(lo[0], hi[0], axes @ np.array([0.0, 1.0, 0.0]), lo[1], hi[1], 0.02)
    assert t_lo > t_hi


# --- object models from scene geometry ------------------------------------------------------------


def test_box_model_fields():
    spec = box("b", [0.14, 0.05, 0.07], [0.5, -0.1], yaw=0.3)
    o = model(spec)
    assert o.name == "o0" and o.frame == "world" and o.extra["spec"] == "b"
    # PCA of a world-aligned grid over a turned box: the axes are within a few mrad
    assert o.box_dims == pytest.approx([0.14, 0.05, 0.07], abs=1e-3)
    assert o.top_height == pytest.approx(0.07)
    assert np.allclose(o.top_points[:, 2], 0.07) and np.allclose(o.projected[:, 2], 0.0)
    assert len(o.hull_vertices) == 8
    assert o.centroid == pytest.approx([0.5, -0.1, 0.035], abs=2e-3)
    # dir1 along the box's length, with the sign rule (positive world x)
    assert o.directions[0] == pytest.approx([math.cos(0.3), math.sin(0.3), 0.0], abs=0.01)
    straight = model(box("s", [0.14, 0.05, 0.07], [0.5, -0.1]))
    assert straight.box_dims == pytest.approx([0.14, 0.05, 0.07], abs=2e-6)
    assert straight.directions[0] == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    assert np.allclose(o.directions[1], -o.directions[0]) and np.allclose(o.directions[3], -o.directions[2])
    assert np.cross(o.normal, o.directions[0]) @ o.directions[2] > 0.99  # dir3 = sign(n x dir1)


@pytest.mark.parametrize("yaw, dir1", [(-0.5, (0.878, -0.479)), (1.745, (-0.174, 0.985)), (3.0, (0.990, -0.141))])
def test_perceptions_sign_rule(yaw, dir1):
    # dir1 points along the positive side of the world axis (+x or +y) it is closer to
    o = model(box("b", [0.14, 0.05, 0.07], [0.5, 0.0], yaw=yaw), density=250_000.0)
    assert o.directions[0][:2] == pytest.approx(dir1, abs=0.01)


def test_density_and_cylinder_and_occlusion():
    cyl = ObjectSpec(name="c", shape="cylinder", size=[0.06, 0.06, 0.1], position=[0.5, 0.2, 0.05])
    o = object_models_from_specs([cyl], 0.0, 40_000.0, segments=32)[0]
    assert len(o.hull_vertices) == 64 and o.top_height == pytest.approx(0.1)
    interior = np.linalg.norm(o.points[:, :2] - [0.5, 0.2], axis=1) < 0.025  # away from the outline samples
    assert np.count_nonzero(interior) == pytest.approx(40_000 * math.pi * 0.025**2, rel=0.1)
    base = box("base", [0.16, 0.08, 0.05], [0.5, 0.0])
    top = box("top", [0.06, 0.04, 0.05], [0.5, 0.0], z0=0.05)
    low, high = visible_top_points([base, top], 40_000.0)
    inside = (np.abs(low[:, 0] - 0.5) < 0.029) & (np.abs(low[:, 1]) < 0.019)
    assert not inside.any()  # the top box hides that part of the base's top
    assert np.allclose(high[:, 2], 0.10)
    # a box wholly covered by a bigger one above it is not seen at all
    hidden = object_models_from_specs([top, box("roof", [0.2, 0.2, 0.01], [0.5, 0.0], z0=0.1)], 0.0)
    assert [m.extra["spec"] for m in hidden] == ["roof"]


def test_approach_follows_a_tilted_top_up_to_the_limit():
    import dataclasses

    from scipy.spatial.transform import Rotation

    flat = model(box("b", [0.12, 0.05, 0.08], [0.5, 0.0]))
    cfg = StateConfig()

    def tilted(angle: float):
        rot = Rotation.from_rotvec(angle * flat.directions[0]).as_matrix()
        top = (flat.top_points - flat.top_centroid) @ rot.T + flat.top_centroid
        return dataclasses.replace(flat, top_points=top)

    z = grasp_pose(tilted(0.2), TABLE, cfg).rotation[:, 2]
    assert math.acos(-z[2]) == pytest.approx(0.2, abs=1e-6)  # along the top's third principal direction
    assert np.allclose(grasp_pose(tilted(0.5), TABLE, cfg).rotation[:, 2], [0, 0, -1])  # > 20 deg: straight down
    assert np.allclose(grasp_pose(tilted(0.2), TABLE, StateConfig(approach_from_pca=False)).rotation[:, 2], [0, 0, -1])


@pytest.mark.parametrize("seed", range(4))
def test_batched_poses_are_the_single_poses_to_the_bit(seed) -> None:
    from dataclasses import replace

    from tcf.scenes.clutter import generate_clutter
    from tcf.scenes.spec import ClutterSpec, TableSpec
    from tcf.state.poses import approach_axes, approach_axis, grasp_poses, push_geometries

    objs = object_models_from_specs(generate_clutter(6 + seed, seed, ClutterSpec(min_stacks=1), TableSpec()), 0.0,
                                    40_000.0)
    rng = np.random.default_rng(seed)
    # perceived-like: noisy tops (tilted PCA axes), and one object whose top is too flat to have a plane
    objs = [replace(o, top_points=o.top_points + rng.normal(scale=0.002, size=o.top_points.shape)) for o in objs]
    objs[0] = replace(objs[0], top_points=objs[0].top_points[:2])
    cfg = StateConfig()
    gripper = GripperModel(cfg.gripper)
    supports = [0.0 if i % 3 else 0.04 for i in range(len(objs))]
    axes = approach_axes(objs, TABLE.normal, cfg)
    for obj, axis in zip(objs, axes):
        assert np.array_equal(axis, approach_axis(obj, TABLE.normal, cfg))
    for obj, s, a, pose in zip(objs, supports, axes, grasp_poses(objs, TABLE, cfg, supports, axes)):
        single = grasp_pose(obj, TABLE, cfg, s, a)
        assert np.array_equal(pose.rotation, single.rotation) and np.array_equal(pose.translation, single.translation)
    for obj, s, geoms in zip(objs, supports, push_geometries(objs, TABLE, cfg, gripper, supports)):
        for d, single in all_push_geometries(obj, TABLE, cfg, gripper, s).items():
            got = geoms[d]
            assert (got.direction, got.thin, got.width_across, got.rear_extent, got.front_extent) == (
                single.direction, single.thin, single.width_across, single.rear_extent, single.front_extent)
            assert np.array_equal(got.vector, single.vector)
            assert np.array_equal(got.pushing_pose.rotation, single.pushing_pose.rotation)
            assert np.array_equal(got.pushing_pose.translation, single.pushing_pose.translation)


def test_batched_push_actions_are_the_single_actions() -> None:
    from tcf.scenes.clutter import generate_clutter
    from tcf.scenes.spec import ClutterSpec, TableSpec
    from tcf.state.poses import push_actions

    objs = object_models_from_specs(generate_clutter(6, 3, ClutterSpec(min_stacks=1), TableSpec()), 0.0, 40_000.0)
    gripper = GripperModel(StateConfig().gripper)
    for cfg in (StateConfig(), StateConfig(end_at_centroid=True)):
        rows = [(o, g, 0.03 * k, 1 + k, grasp_pose(o, TABLE, cfg)) for o in objs
                for k, g in enumerate(all_push_geometries(o, TABLE, cfg, gripper).values())]
        batched = push_actions(*map(list, zip(*rows)), TABLE, cfg)
        for (o, g, length, cost, grasp), got in zip(rows, batched):
            want = push_action(o, g, length, cost, grasp, TABLE, cfg)
            assert (got.obj, got.direction, got.length, got.cost, got.kind, got.args) == (
                want.obj, want.direction, want.length, want.cost, want.kind, want.args)
            for (name_a, a), (name_b, b) in zip(got.waypoints + got.predicted, want.waypoints + want.predicted):
                assert (name_a, a.frame, a.child) == (name_b, b.frame, b.child)
                assert np.array_equal(a.rotation, b.rotation) and np.array_equal(a.translation, b.translation)
            assert len(got.waypoints) == len(want.waypoints) and len(got.predicted) == len(want.predicted)


def test_batched_grasp_waypoints_are_the_single_ones() -> None:
    from tcf.state.poses import grasp_waypoints, grasp_waypoints_many

    cfg = StateConfig()
    objs = object_models_from_specs([box("a", (0.05, 0.04, 0.1), (0.5, 0.0)), box("b", (0.2, 0.04, 0.03), (0.7, 0.1), 0.4)])
    poses = [grasp_pose(o, TABLE, cfg) for o in objs]
    for got, pose in zip(grasp_waypoints_many(poses, TABLE, cfg), poses):
        for (na, a), (nb, b) in zip(got, grasp_waypoints(pose, TABLE, cfg), strict=True):
            assert (na, a.frame, a.child) == (nb, b.frame, b.child)
            assert np.array_equal(a.rotation, b.rotation) and np.array_equal(a.translation, b.translation)
