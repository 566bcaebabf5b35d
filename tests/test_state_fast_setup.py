"""The fast state-generation setup (``state.fast_setup``, the default) against the plain one.

The fast setup builds one Qhull per object (the eroded copy reuses its triangles), keeps
object shapes per checker, and prunes the broad phase on five axes before the full bound.
It must give exactly the plain setup's facts, push lengths, costs and clearances -- and the
same broad-phase candidates -- on seeded clutter scenes, with both collision plugins (built
through the registry's entry points). World frame, metres.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tcf.registry import discover
from tcf.scenes.clutter import generate_clutter
from tcf.scenes.spec import ClutterSpec, TableSpec
from tcf.state import StateConfig, generate_state
from tcf.state.broadphase import unique_axes, unique_axes_index
from tcf.state.from_scene import object_models_from_specs, table_plane
from tcf.state.predicates import build_workspace, clear_shape_cache, on_relations
from tcf.convex import build_hull, remap_hull

TABLE = table_plane(0.0)


@pytest.fixture(params=["coal", "fcl"], scope="module")
def checker(request):
    pytest.importorskip(f"tcf_{request.param}", exc_type=ModuleNotFoundError)
    return discover().create("collision", {"name": request.param})


def noisy_clutter(n: int, seed: int):
    """A seeded clutter of ``n`` objects modelled from points with 1 mm of seeded noise (like a
    perceived cloud: hulls of many near-coplanar vertices, not clean prisms)."""
    specs = generate_clutter(n, seed, ClutterSpec(min_stacks=1 if n >= 4 else 0), TableSpec())
    objs = object_models_from_specs(specs, 0.0, 40_000.0)
    rng = np.random.default_rng(seed)
    noisy = []
    for o in objs:
        hull = np.asarray(o.hull_vertices, float)
        noisy.append(replace(o, hull_vertices=hull + rng.normal(scale=0.001, size=hull.shape)))
    return noisy


def summary(res) -> dict:
    """Everything a state result decides: facts, lengths, costs, d_min, shoves, grasp poses."""
    return {
        "facts": res.state.facts,
        "lengths": res.push_lengths,
        "costs": res.push_costs,
        "d_min": {k: r.d_min for k, r in res.push_results.items()},
        "exhausted": res.exhausted,
        "shoved": {k: tuple(r.shoved) for k, r in res.push_results.items()},
        "blockers": {k: tuple(r.blockers) for k, r in res.push_results.items()},
        "grasps": {k: a.pose("grasp").translation.tolist() for k, a in res.grasps.items()},
    }


@pytest.mark.parametrize("seed", range(6))
def test_fast_setup_gives_exactly_the_plain_state(checker, seed) -> None:
    objs = noisy_clutter(4 + seed % 5, seed) if seed % 2 else object_models_from_specs(
        generate_clutter(4 + seed % 5, seed, ClutterSpec(min_stacks=1), TableSpec()), 0.0, 40_000.0)
    plain = generate_state(objs, TABLE, checker, StateConfig(fast_setup=False))
    clear_shape_cache(checker)
    fast = generate_state(objs, TABLE, checker, StateConfig())
    assert summary(fast) == summary(plain)
    assert fast.narrow_phase_queries <= plain.narrow_phase_queries
    cached = generate_state(objs, TABLE, checker, StateConfig())  # every shape from the cache now
    assert summary(cached) == summary(plain)


@pytest.mark.parametrize("seed", [1, 4])
def test_fast_broad_phase_lists_the_plain_candidates(checker, seed) -> None:
    objs = noisy_clutter(7, seed)
    cfg = StateConfig()
    on = on_relations(objs, TABLE, cfg)
    fast = build_workspace(objs, TABLE, checker, cfg, on.supports)
    plain = build_workspace(objs, TABLE, checker, StateConfig(fast_setup=False), on.supports)
    for family in ("grasp_cands", "move_cands", "grip_cands", "pp_cands"):
        assert getattr(fast, family) == getattr(plain, family), family
    assert fast.grip_cands  # the scene has neighbours


def test_shapes_come_from_the_cache_for_unchanged_hulls(checker) -> None:
    objs = noisy_clutter(5, 2)
    cfg = StateConfig()
    on = on_relations(objs, TABLE, cfg)
    clear_shape_cache(checker)
    first = build_workspace(objs, TABLE, checker, cfg, on.supports)
    moved = [replace(objs[0], hull_vertices=objs[0].hull_vertices + [0.01, 0.0, 0.0])] + objs[1:]
    second = build_workspace(moved, TABLE, checker, cfg, on.supports)
    assert second.obj_shapes[0] is not first.obj_shapes[0]  # a moved object gets its own hull
    assert all(a is b for a, b in zip(second.obj_shapes[1:], first.obj_shapes[1:]))
    assert all(a is b for a, b in zip(second.slide_shapes[1:], first.slide_shapes[1:]))
    clear_shape_cache(checker)
    third = build_workspace(objs, TABLE, checker, cfg, on.supports)
    assert third.obj_shapes[1] is not first.obj_shapes[1]


def test_remapped_hull_is_the_hull_of_the_eroded_points(checker) -> None:
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(60, 3)) * [0.03, 0.05, 0.04]
    mesh = build_hull(pts, 1e-4)
    scaled = pts * [0.8, 0.95, 1.0] + [0.01, -0.02, 0.0]  # positive scaling and a shift
    again = remap_hull(mesh, scaled, 1e-4)
    fresh = build_hull(scaled, 1e-4)
    assert again is not None
    assert np.array_equal(again.vertices, fresh.vertices) and np.array_equal(again.source, fresh.source)
    shape = checker.convex(pts)
    like = checker.convex_like(shape, scaled)
    assert np.array_equal(like.vertices, fresh.vertices)
    # a flat image cannot reuse the triangles: built anew (padded)
    flat = pts * [1.0, 1.0, 0.0]
    assert remap_hull(mesh, flat, 1e-4) is None
    assert len(checker.convex_like(shape, flat).vertices) >= 4


def test_unique_axes_index_maps_every_row_to_its_axis() -> None:
    rows = np.array([[0, 0, 1.0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, -2.0], [0.6, 0.8, 0]])
    axes, index = unique_axes_index(rows)
    assert np.array_equal(axes, unique_axes(rows))
    assert index.tolist() == [0, 1, 2, 1, 0, 3]
    unit = rows / np.linalg.norm(rows, axis=1, keepdims=True)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", axes[index], unit)), 1.0)


def without_triangles(objs):
    """The same models as if perception had not kept its hull's triangles."""
    return [replace(o, hull_triangles=None) for o in objs]


@pytest.mark.parametrize("seed", range(4))
def test_perception_triangles_give_the_facts_of_a_fresh_hull(checker, seed) -> None:
    objs = object_models_from_specs(generate_clutter(5 + seed, seed, ClutterSpec(min_stacks=1), TableSpec()), 0.0,
                                    40_000.0)
    assert all(o.hull_triangles is not None for o in objs)  # perception keeps them
    plain = generate_state(objs, TABLE, checker, StateConfig(fast_setup=False))
    clear_shape_cache(checker)
    with_faces = generate_state(objs, TABLE, checker, StateConfig())
    clear_shape_cache(checker)
    without = generate_state(without_triangles(objs), TABLE, checker, StateConfig())
    assert summary(without) == summary(plain)
    assert same_up_to_solver_bits(summary(with_faces), summary(plain))


def same_up_to_solver_bits(got: dict, want: dict) -> bool:
    """Every decision equal; the clearances d_min (m) equal to 1e-12 m. Perception's Qhull and a
    fresh one triangulate coplanar facets differently: the same polytope, but the solvers walk
    another vertex graph and may end in another last bit (seen: 1.6e-19 m)."""
    rest = {k: v for k, v in got.items() if k != "d_min"} == {k: v for k, v in want.items() if k != "d_min"}
    return rest and got["d_min"].keys() == want["d_min"].keys() and all(
        got["d_min"][k] == pytest.approx(want["d_min"][k], abs=1e-12) for k in want["d_min"])


def test_perception_triangles_spare_the_qhull(checker, monkeypatch) -> None:
    import tcf.convex

    objs = object_models_from_specs(generate_clutter(6, 1, ClutterSpec(min_stacks=1), TableSpec()), 0.0, 40_000.0)
    generate_state(objs, TABLE, checker, StateConfig())  # the gripper's shapes are now cached per checker
    calls = []
    qhull = tcf.convex._qhull
    monkeypatch.setattr(tcf.convex, "_qhull", lambda v: calls.append(len(v)) or qhull(v))
    clear_shape_cache(checker)
    generate_state(objs, TABLE, checker, StateConfig())
    assert calls == []
    clear_shape_cache(checker)
    generate_state(without_triangles(objs), TABLE, checker, StateConfig())
    assert len(calls) == len(objs)  # one per object; the eroded copy reuses its triangles
    clear_shape_cache(checker)
    calls.clear()
    rng = np.random.default_rng(5)
    stale = [replace(o, hull_vertices=o.hull_vertices + rng.normal(scale=0.001, size=o.hull_vertices.shape))
             for o in objs]  # vertices moved, their triangles kept: no longer the hull, so not used
    fast = summary(generate_state(stale, TABLE, checker, StateConfig()))
    assert len(calls) == len(objs)  # every stale mesh refused, its hull built anew
    assert fast == summary(generate_state(stale, TABLE, checker, StateConfig(fast_setup=False)))


def test_models_pickled_before_the_triangles_existed_still_work(checker) -> None:
    import pickle

    objs = object_models_from_specs(generate_clutter(5, 3, ClutterSpec(min_stacks=1), TableSpec()), 0.0, 40_000.0)
    again = pickle.loads(pickle.dumps(objs))
    assert all(np.array_equal(a.hull_triangles, o.hull_triangles) for a, o in zip(again, objs))
    old = []
    for o in pickle.loads(pickle.dumps(objs)):
        del o.__dict__["hull_triangles"]  # as unpickled from a model written before the field
        old.append(pickle.loads(pickle.dumps(o)))
    assert all(o.hull_triangles is None for o in old)
    assert old[0].to_dict() == objs[0].to_dict()
    clear_shape_cache(checker)
    plain = summary(generate_state(objs, TABLE, checker, StateConfig(fast_setup=False)))
    assert summary(generate_state(old, TABLE, checker, StateConfig())) == plain
    clear_shape_cache(checker)
    assert same_up_to_solver_bits(summary(generate_state(again, TABLE, checker, StateConfig())), plain)


def test_unique_axes_index_groups_as_np_unique() -> None:
    rng = np.random.default_rng(9)
    for _ in range(300):
        base = rng.normal(size=(int(rng.integers(1, 8)), 3))
        rows = base[rng.integers(0, len(base), size=int(rng.integers(1, 80)))] * rng.choice([-1.0, 1.0, 3.0], size=(1, 1))
        rows = rows + rng.normal(scale=1e-12, size=rows.shape)  # duplicates up to rounding
        axes, index = unique_axes_index(rows)
        unit = rows / np.linalg.norm(rows, axis=1, keepdims=True)
        first = np.argmax(np.abs(unit) > 1e-9, axis=1)
        unit = unit * np.sign(unit[np.arange(len(unit)), first])[:, None]
        _, keep, inverse = np.unique(np.round(unit / 1e-7).astype(np.int64), axis=0, return_index=True,
                                     return_inverse=True)
        order = np.argsort(keep)  # the reference: np.unique's groups, numbered by first appearance
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        assert np.array_equal(axes, unit[keep[order]])
        assert np.array_equal(index, rank[np.asarray(inverse).reshape(-1)])
