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
