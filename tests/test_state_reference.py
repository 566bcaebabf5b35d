"""generate_state against a literal Alg. 3 / Alg. 4, and coal against fcl, on clutter scenes.

The reference below is the thesis's pseudo-code done naively: every pair, every gripper
piece, every push step, no broad phase and no skipping. The generator's broad phase and
distance-based step skipping must not change a single fact, length or cost. World frame, m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tcf.objects import DIRECTIONS
from tcf.pose import Pose
from tcf.registry import discover
from tcf.scenes.clutter import generate_clutter
from tcf.scenes.spec import ClutterSpec, TableSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane
from tcf.state.gripper_model import GripperModel
from tcf.state.poses import all_push_geometries, grasp_pose
from tcf.state.predicates import DIST_TOL, eroded_sides, on_relations, push_cost

TABLE_Z = 0.0
TABLE = table_plane(TABLE_Z)


def make_checker(name: str):
    """The ``name`` collision backend; the test skips only when its plugin is not installed."""
    pytest.importorskip(f"tcf_{name}", exc_type=ModuleNotFoundError)
    return discover().create("collision", {"name": name})


def clutter_models(seed: int):
    n = 3 + seed % 10  # 3..12 objects
    specs = generate_clutter(n, seed, ClutterSpec(min_stacks=1 if n >= 4 else 0), TableSpec())
    return object_models_from_specs(specs, 0.0, 40_000.0)


def reference_state(objs, table, checker, cfg: StateConfig):
    """Alg. 3 and Alg. 4 as written (plus the documented rules: supports, min steps, exhaustion)."""
    gripper = GripperModel(cfg.gripper)
    on = on_relations(objs, table, cfg)
    sup = on.supports
    world = Pose()
    shapes = [checker.convex(o.hull_vertices) for o in objs]  # vertices in world: identity placement
    tol = cfg.push_contact_tolerance  # the moved object's sides are eroded by this (documented rule)
    slide = [checker.convex(eroded_sides(o.hull_vertices, o, tol)) for o in objs] if tol > 0 else shapes
    open_ = [checker.convex(p.vertices) for p in gripper.open]
    closed = [checker.convex(p.vertices) for p in gripper.closed]
    names = [o.name for o in objs]
    height = [max((objs[j].top_height for j in sup[i]), default=0.0) for i in range(len(objs))]
    grasps = [grasp_pose(o, table, cfg, height[i]) for i, o in enumerate(objs)]
    facts = set(on.facts)

    clear = [cfg.palm_clearance if pc.name == "palm" else cfg.grasp_clearance for pc in GripperModel(cfg.gripper).open]

    def blockers(a: int, pose: Pose, skip: set[int]) -> list[int]:
        return [
            b
            for b in range(len(objs))
            if b != a and b not in skip
            # the documented rule: the palm has its own clearance (state.palm_clearance)
            and any(checker.distance(p, pose, shapes[b], world) < c - DIST_TOL for p, c in zip(open_, clear))
        ]

    for a in range(len(objs)):  # the documented raise: over lower blockers, if enough is left to hold
        low = blockers(a, grasps[a], set(sup[a]))
        if low and cfg.raised_grasp_min_hold > 0 and cfg.tip_clearance > 0:
            floor = max(objs[b].top_height for b in low) + cfg.grasp_clearance
            raised = grasp_pose(objs[a], table, cfg, max(height[a], floor - cfg.tip_clearance))
            tip_h = (raised.translation + cfg.gripper.closing_point_to_tip * raised.rotation[:, 2])[2] - TABLE_Z
            if objs[a].top_level(table) - tip_h >= cfg.raised_grasp_min_hold and not blockers(a, raised, set(sup[a])):
                grasps[a] = raised
    for a in range(len(objs)):
        facts |= {("block_grasp", names[b], names[a]) for b in blockers(a, grasps[a], set(sup[a]))}
    lengths, costs = {}, {}
    for a, obj in enumerate(objs):
        geoms = all_push_geometries(obj, table, cfg, gripper, height[a])
        for d in DIRECTIONS:
            v, bo, length = geoms[d].vector, [], None
            for k in range(cfg.min_push_steps, cfg.max_push_steps + 1):
                t = k * cfg.push_step
                if k > 0:
                    moved = Pose(np.eye(3), t * v)
                    bo += [b for b in range(len(objs)) if b != a and b not in bo
                           and checker.collide(slide[a], moved, shapes[b], world)]
                grasp_t = Pose(grasps[a].rotation, grasps[a].translation + t * v)
                if not blockers(a, grasp_t, set(bo) | set(sup[a])):
                    length = t
                    break
            if length is None:
                length = cfg.max_push_steps * cfg.push_step
                grasp_t = Pose(grasps[a].rotation, grasps[a].translation + length * v)
                bo += blockers(a, grasp_t, set(bo) | set(sup[a]))
            d_min = math.inf
            pp = geoms[d].pushing_pose
            for b in range(len(objs)):
                if b == a:
                    continue
                hit = any(checker.collide(p, pp, shapes[b], world) for p in closed)
                if hit and b not in bo:
                    bo.append(b)
                d_min = min(d_min, 0.0 if hit else min(checker.distance(p, pp, shapes[b], world) for p in closed))
            # The documented rule beyond Alg. 4: the closed gripper along its approach to A.
            gap = cfg.pushing_distance - geoms[d].front_extent
            if cfg.push_approach_step > 0 and gap > 0:
                offsets = np.arange(cfg.push_approach_step, gap + 1e-9, cfg.push_approach_step)
                for b in range(len(objs)):
                    if b != a and b not in bo and b not in sup[a] and any(
                            checker.collide(p, Pose(pp.rotation, pp.translation + o * v), shapes[b], world)
                            for o in (offsets if len(offsets) else [gap]) for p in closed):
                        bo.append(b)
            facts |= {("block_push", names[b], names[a], d) for b in bo}
            lengths[(names[a], d)] = round(length, 9)
            costs[(names[a], d)] = push_cost(d_min, cfg)
    return facts, lengths, costs


DEFAULT = StateConfig()


@pytest.mark.parametrize("tolerance, approach, palm", [
    (0.0, 0.0, DEFAULT.grasp_clearance), (DEFAULT.push_contact_tolerance, 0.0, DEFAULT.grasp_clearance),
    (DEFAULT.push_contact_tolerance, DEFAULT.push_approach_step, DEFAULT.palm_clearance)],
    ids=["thesis", "contact_tol", "defaults"])
@pytest.mark.parametrize("seed", range(12))
def test_generator_equals_the_literal_algorithms(seed, tolerance, approach, palm):
    checker = make_checker("coal")
    objs = clutter_models(seed)
    cfg = StateConfig(push_contact_tolerance=tolerance, push_approach_step=approach, palm_clearance=palm)
    res = generate_state(objs, TABLE, checker, cfg)
    facts, lengths, costs = reference_state(objs, TABLE, checker, cfg)
    assert res.state.facts == facts
    assert res.push_lengths == lengths
    assert res.push_costs == costs


def test_coal_and_fcl_give_identical_states_on_50_clutter_scenes():
    coal, fcl = make_checker("coal"), make_checker("fcl")
    cfg = StateConfig()
    for seed in range(50):
        objs = clutter_models(seed)
        a = generate_state(objs, TABLE, coal, cfg)
        b = generate_state(objs, TABLE, fcl, cfg)
        assert a.state.facts == b.state.facts, seed
        assert a.push_lengths == b.push_lengths, seed
        assert a.exhausted == b.exhausted, seed
        # Costs come from distance values, not only signs: equal on these scenes. FCL's libccd
        # distance is off by up to ~0.4 mm (seed 32 of the 3-7 cm scenes: 0.034200 vs coal's
        # 0.034140, which a QP confirms; seed 42 of the 3-6 cm ones: 0.037030 vs 0.036615), so
        # d_min agrees to 0.5 mm only.
        assert a.push_costs == b.push_costs, seed
        for key, r in a.push_results.items():
            other = b.push_results[key].d_min
            if math.isfinite(r.d_min) and r.d_min > 0.0:
                assert other == pytest.approx(r.d_min, abs=5e-4), (seed, key)
