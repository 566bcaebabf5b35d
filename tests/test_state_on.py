"""The ``on`` predicate (thesis Sec. 4.4.3, Eq. 4.4.1): projected points vs 2D convex hulls.

Pure numpy, no collision engine. World frame, metres.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tcf.evaluation.resting import resting_on
from tcf.scenes.clutter import generate_clutter
from tcf.scenes.resolve import load_scene_file
from tcf.scenes.spec import BinSpec, ClutterSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.state import StateConfig, on_relations
from tcf.state.from_scene import object_models_from_specs, table_plane

CONF_SCENE = Path(__file__).resolve().parents[1] / "conf" / "scene"


def thesis_models(name: str, density: float = 40_000.0):
    """The objects of a thesis scene, labelled as in the text (``thesis_o1`` -> ``o1``)."""
    spec = load_scene_file(CONF_SCENE / f"{name}.yaml")
    names = [o.name.removeprefix("thesis_") for o in spec.objects]
    return object_models_from_specs(spec.objects, spec.table.height, density, names=names), spec


@pytest.mark.parametrize("density", [10_000.0, 40_000.0, 250_000.0])
def test_fig_4_31_gives_on_o0_o1_only(density):
    objs, spec = thesis_models("thesis_fig_4_31", density)
    res = on_relations(objs, table_plane(spec.table.height), StateConfig())
    assert res.facts == {("on", "o0", "o1")}
    idx = {o.name: i for i, o in enumerate(objs)}
    i0, i1 = idx["o0"], idx["o1"]
    # P_0 lies inside C_P1 (o0 occludes part of o1); P_1 is not inside C_P0
    assert res.counts[i0, i1] > 0.8 * len(objs[i0].projected)
    assert res.counts[i1, i0] == 0
    assert res.supports[i0] == [i1] and res.supports[i1] == []


def test_threshold_is_an_area_at_any_density():
    objs, spec = thesis_models("thesis_fig_4_31", 40_000.0)
    table = table_plane(spec.table.height)
    est = on_relations(objs, table, StateConfig())
    given = on_relations(objs, table, StateConfig(cloud_density=40_000.0))
    assert est.facts == given.facts
    # density estimate: points per m^2 of the projected hull, about the sampling density (the
    # outline samples of from_scene add some on small objects, the occluded hole removes some)
    assert est.density == pytest.approx([40_000.0] * 2, rel=0.5)
    # the thesis's literal rule: 100 points at the cloud's own density
    literal = StateConfig(on_threshold=100, on_reference_density=40_000.0, cloud_density=40_000.0)
    assert literal.on_threshold_area * 40_000.0 == pytest.approx(100)
    n_top = len(objs[[o.name for o in objs].index("o0")].projected)
    assert (n_top > 100) == (("on", "o0", "o1") in on_relations(objs, table, literal).facts)


def test_touching_and_far_objects_are_not_on_each_other():
    specs = [
        ObjectSpec(name="a", size=[0.12, 0.05, 0.06], position=[0.5, 0.0, 0.03]),
        ObjectSpec(name="b", size=[0.12, 0.05, 0.09], position=[0.5, 0.05, 0.045]),  # touching a
        ObjectSpec(name="c", size=[0.05, 0.05, 0.05], position=[0.7, 0.3, 0.025]),
    ]
    objs = object_models_from_specs(specs, 0.0, 250_000.0)
    res = on_relations(objs, table_plane(0.0), StateConfig())
    assert res.facts == set()
    assert res.counts[0, 1] == 0 and res.counts[1, 0] == 0  # edge points are not margin-deep inside


def test_a_stack_of_three():
    specs = [
        ObjectSpec(name="bottom", size=[0.20, 0.10, 0.04], position=[0.5, 0.0, 0.02]),
        ObjectSpec(name="middle", size=[0.12, 0.07, 0.04], position=[0.52, 0.0, 0.06]),
        ObjectSpec(name="top", size=[0.05, 0.04, 0.04], position=[0.54, 0.0, 0.10]),
    ]
    objs = object_models_from_specs(specs, 0.0, 40_000.0)
    facts = on_relations(objs, table_plane(0.0), StateConfig()).facts
    # Eq. 4.4.1 relates every pair whose projections nest: top is on middle and on bottom
    assert {("on", "o1", "o0"), ("on", "o2", "o1")} <= facts
    assert ("on", "o0", "o1") not in facts and ("on", "o1", "o2") not in facts


@pytest.mark.parametrize("seed", range(20))
def test_clutter_on_matches_the_scene_ground_truth(seed):
    n = 4 + seed % 7
    specs = generate_clutter(n, seed, ClutterSpec(min_stacks=1), TableSpec())
    objs = object_models_from_specs(specs, 0.0, 40_000.0)
    truth = resting_on(SceneSpec("clutter", TableSpec(), BinSpec(), specs))
    label = {o.extra["spec"]: o.name for o in objs}
    expected = {("on", label[t], label[b]) for t, below in truth.items() for b in below}
    assert on_relations(objs, table_plane(0.0), StateConfig()).facts == expected


def test_empty_and_single():
    assert on_relations([], table_plane(0.0), StateConfig()).facts == set()
    one = object_models_from_specs([ObjectSpec()], 0.0)
    res = on_relations(one, table_plane(0.0), StateConfig())
    assert res.facts == set() and res.counts.shape == (1, 1) and np.all(res.counts == 0)


def test_a_stretched_hull_does_not_make_a_neighbour_on_it():
    # Two boxes side by side on the table. Two flying pixels of o1 (the Kinect's mixed depth
    # at its edge) stretch its hull 1 cm over o0: ~10 % of o0's points (~8 cm^2, above the
    # 4 cm^2 area threshold) fall in it, so the thesis rule alone says (on o0 o1).
    specs = [
        ObjectSpec(name="a", size=[0.12, 0.10, 0.05], position=[0.5, 0.0, 0.025]),
        ObjectSpec(name="b", size=[0.12, 0.05, 0.08], position=[0.5, 0.0775, 0.04]),
    ]
    objs = object_models_from_specs(specs, 0.0, 40_000.0)
    b = objs[1]
    flying = np.array([[0.44, 0.04, 0.08], [0.56, 0.04, 0.08]])  # 1 cm into o0 (its side at y = 0.05)
    b.points = np.vstack([b.points, flying])
    b.projected = np.vstack([b.projected, flying * [1, 1, 0]])
    b.hull_vertices = np.vstack([b.hull_vertices, flying, flying * [1, 1, 0]])
    table = table_plane(0.0)
    thesis = on_relations(objs, table, StateConfig(on_min_fraction=0.0, on_height_margin=0.0))
    assert thesis.facts == {("on", "o0", "o1")} and 0.05 < thesis.counts[0, 1] / len(objs[0].projected) < 0.15
    assert on_relations(objs, table, StateConfig()).facts == set()
    # each rule alone rejects it: the share, and the heights (o0's 5 cm top is below o1's 8 cm top)
    assert on_relations(objs, table, StateConfig(on_height_margin=0.0)).facts == set()
    assert on_relations(objs, table, StateConfig(on_min_fraction=0.0)).facts == set()


def test_an_object_lower_than_a_taller_neighbour_is_not_on_it_but_a_stacked_one_is():
    """A 3 cm box on an 8 cm base beside a 9.5 cm box whose (bloated) hull covers half of it."""
    specs = [
        ObjectSpec(name="base", size=[0.14, 0.05, 0.08], position=[0.5, 0.0, 0.04]),
        ObjectSpec(name="top", size=[0.05, 0.04, 0.03], position=[0.5, 0.0, 0.095]),
        ObjectSpec(name="tall", size=[0.11, 0.055, 0.095], position=[0.5, 0.055, 0.0475]),
    ]
    objs = object_models_from_specs(specs, 0.0, 40_000.0)
    top, tall = objs[1], objs[2]
    # the camera also sees the small box's front face, down to the base's top at 8 cm
    front = np.array([[x, -0.02, z] for x in np.linspace(0.48, 0.52, 9) for z in np.linspace(0.081, 0.109, 8)])
    top.points = np.vstack([top.points, front])
    top.projected = np.vstack([top.projected, front * [1, 1, 0]])
    bleed = np.array([[x, y, 0.095] for x in (0.48, 0.52) for y in (-0.005, 0.0)])  # flying pixels over "top"
    tall.points = np.vstack([tall.points, bleed])
    tall.projected = np.vstack([tall.projected, bleed * [1, 1, 0]])
    tall.hull_vertices = np.vstack([tall.hull_vertices, bleed, bleed * [1, 1, 0]])
    table = table_plane(0.0)
    thesis = on_relations(objs, table, StateConfig(on_min_fraction=0.0, on_height_margin=0.0))
    assert ("on", "o1", "o2") in thesis.facts
    assert on_relations(objs, table, StateConfig(on_min_fraction=0.0)).facts == {("on", "o1", "o0")}


def test_the_2d_hull_is_qhulls_polygon() -> None:
    from scipy.spatial import ConvexHull

    from tcf.state.predicates import convex_hull_2d

    rng = np.random.default_rng(8)
    for k in range(40):
        # perceived-like footprints: box corners and edge points (many nearly collinear), noise, offsets
        w, d = rng.uniform(0.02, 0.2, size=2)
        edge = rng.uniform(-0.5, 0.5, size=(60, 1)) * [w, d]
        pts = np.concatenate([edge, edge * [1, -1], rng.uniform(-0.5, 0.5, size=(30, 2)) * [w, d]])
        pts = pts + rng.normal(scale=1e-4 if k % 2 else 0.0, size=pts.shape) + rng.uniform(-1, 1, size=2)
        eq, area, corners = convex_hull_2d(pts)
        ref = ConvexHull(pts)
        assert area == pytest.approx(ref.volume, rel=1e-12)
        assert (pts @ eq[:, :2].T + eq[:, 2]).max() <= 1e-12  # every point inside
        assert (pts[ref.vertices] @ eq[:, :2].T + eq[:, 2]).max() >= -1e-12  # Qhull's vertices on its edges
        assert np.allclose(np.linalg.norm(eq[:, :2], axis=1), 1.0)
        e, f = np.roll(corners, -1, axis=0) - corners, np.roll(corners, -2, axis=0) - np.roll(corners, -1, axis=0)
        assert (e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0] >= -1e-18).all()  # counter-clockwise: left turns only
    assert convex_hull_2d(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])) is None  # collinear: no area
