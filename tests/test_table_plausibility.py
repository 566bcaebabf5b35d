"""A plausible table, or a clear error (tcf.perception.tabletop): the floor behind a table, a table cut in
two by a pile, the three warnings, and a frame with no table.

The floor frame is simulated (PyBullet + the simulated Kinect, a floor 0.75 m under the table, the
camera pulled back so the floor is the largest plane); the others are point sets built here (m, world).
"""

from __future__ import annotations

import numpy as np
import pytest

from tcf.perception.config import PerceptionConfig
from tcf.perception.errors import NoPlaneError
from tcf.perception.tabletop import WARNINGS, extract_tabletop


def plane_grid(x: tuple[float, float], y: tuple[float, float], z: float, step: float, rng, noise=0.001) -> np.ndarray:
    gx, gy = np.meshgrid(np.arange(*x, step), np.arange(*y, step))
    return np.column_stack([gx.ravel(), gy.ravel(), z + rng.normal(0.0, noise, gx.size)])


def box(centre: tuple[float, float], size: tuple[float, float, float], rng, z0: float = 0.0, step=0.004) -> np.ndarray:
    """Points on the top and the four sides of an upright box standing at height ``z0``."""
    (cx, cy), (sx, sy, sz) = centre, size
    top = plane_grid((cx - sx / 2, cx + sx / 2), (cy - sy / 2, cy + sy / 2), z0 + sz, step, rng)
    zs = np.arange(z0 + 0.02, z0 + sz, step)
    sides = []
    for fixed, span, axis in ((cx - sx / 2, (cy - sy / 2, cy + sy / 2), 0), (cx + sx / 2, (cy - sy / 2, cy + sy / 2), 0),
                              (cy - sy / 2, (cx - sx / 2, cx + sx / 2), 1), (cy + sy / 2, (cx - sx / 2, cx + sx / 2), 1)):
        a, zz = np.meshgrid(np.arange(*span, step), zs)
        pts = np.column_stack([np.full(a.size, fixed), a.ravel(), zz.ravel()])
        sides.append(pts if axis == 0 else pts[:, [1, 0, 2]])
    return np.vstack([top, *sides])


def codes(top) -> list[str]:
    return [w["code"] for w in top.warnings]


def test_a_clean_table_has_no_warning() -> None:
    rng = np.random.default_rng(0)
    pts = np.vstack([plane_grid((0.3, 1.0), (-0.4, 0.4), 0.0, 0.004, rng), box((0.6, 0.0), (0.05, 0.05, 0.08), rng)])
    top = extract_tabletop(pts)
    assert abs(top.plane.offset) < 0.002 and codes(top) == []
    assert set(WARNINGS) == {"small_table", "discarded_above", "farthest_plane"}


def test_small_table_warns() -> None:
    """A table of 12 % of the points beside a wall: the table is taken, with the small_table warning."""
    rng = np.random.default_rng(1)
    table = plane_grid((0.3, 0.7), (-0.2, 0.2), 0.0, 0.005, rng)
    wall = plane_grid((-1.0, 1.0), (-1.0, 1.0), 0.0, 0.0095, rng)[:, [2, 1, 0]] + [1.2, 0.0, 0.5]  # x = 1.2
    top = extract_tabletop(np.vstack([table, wall, box((0.5, 0.0), (0.05, 0.05, 0.06), rng)]))
    assert abs(top.plane.normal[2]) > 0.999 and abs(top.plane.offset) < 0.002
    assert top.table_mask.sum() < 0.15 * (len(table) + len(wall))
    assert codes(top) == ["small_table"]


def test_table_cut_in_two_by_a_pile_is_one_table() -> None:
    """Two table parts left and right of a pile (no table seen under and behind it) are one table, and the
    pile stands on it; without joining patches the hull was one part and the pile fell outside."""
    rng = np.random.default_rng(2)
    left = plane_grid((0.3, 1.0), (-0.4, -0.08), 0.0, 0.004, rng)
    right = plane_grid((0.3, 1.0), (0.08, 0.4), 0.0, 0.004, rng)
    pile = np.vstack([box((x, 0.0), (0.08, 0.15, 0.1), rng) for x in (0.4, 0.55, 0.7, 0.85)])
    top = extract_tabletop(np.vstack([left, right, pile]))
    n = len(left) + len(right)
    assert top.table_mask[:n].mean() > 0.99
    assert top.object_mask[n:].mean() > 0.9 and codes(top) == []
    old = extract_tabletop(np.vstack([left, right, pile]), PerceptionConfig(table_join_fraction=0.0))
    assert old.object_mask[n:].mean() < 0.1 and "discarded_above" in codes(old)


def test_objects_across_the_table_edge_warn_discarded_above() -> None:
    """Only a strip of the table is seen and most of each box stands beyond it: discarded_above."""
    rng = np.random.default_rng(3)
    strip = plane_grid((0.3, 1.0), (-0.4, -0.1), 0.0, 0.003, rng)
    boxes = np.vstack([box((x, -0.06), (0.06, 0.12, 0.1), rng) for x in (0.45, 0.65, 0.85)])
    top = extract_tabletop(np.vstack([strip, boxes]))
    assert codes(top) == ["discarded_above"]
    assert "outside its hull" in top.warnings[0]["message"] and "input.crop" in top.warnings[0]["message"]


def test_a_robot_beside_the_table_is_not_discarded_objects() -> None:
    rng = np.random.default_rng(4)
    table = plane_grid((0.3, 1.0), (-0.4, 0.4), 0.0, 0.004, rng)
    robot = np.column_stack([rng.uniform(0.1, 0.25, 20000), rng.uniform(-0.1, 0.1, 20000), rng.uniform(0.02, 0.8, 20000)])
    top = extract_tabletop(np.vstack([table, box((0.6, 0.0), (0.05, 0.05, 0.06), rng), robot]))
    assert codes(top) == []


def test_farthest_plane_warns_when_the_nearer_table_is_too_small() -> None:
    """A floor of 90 % of the points and a table of 8 % (< min_plane_fraction) with objects: the floor is
    the only qualified plane; it is taken, and the warning says it is the farthest."""
    rng = np.random.default_rng(5)
    floor = plane_grid((-1.5, 2.5), (-2.0, 2.0), -0.75, 0.02, rng)
    table = plane_grid((0.3, 1.0), (-0.4, 0.4), 0.0, 0.0153, rng)
    objects = np.vstack([box((x, 0.0), (0.06, 0.06, 0.1), rng, step=0.01) for x in (0.5, 0.7)])
    pts = np.vstack([floor, table, objects])
    assert 0.05 < len(table) / len(pts) < 0.1
    top = extract_tabletop(pts)
    assert top.plane.offset == pytest.approx(0.75, abs=0.005)
    assert codes(top) == ["farthest_plane"]
    # with the table allowed (min_plane_fraction 5 %), the nearer plane with objects is the table, not the floor
    top = extract_tabletop(pts, PerceptionConfig(min_plane_fraction=0.05))
    assert abs(top.plane.offset) < 0.003 and "farthest_plane" not in codes(top)


def test_no_plausible_table_is_a_clear_error() -> None:
    """A cloud of scattered clutter with no plane: the error suggests a crop, not a lower threshold alone."""
    rng = np.random.default_rng(6)
    pts = rng.uniform([0, -0.5, 0], [1, 0.5, 1], size=(20000, 3))
    with pytest.raises(NoPlaneError) as info:
        extract_tabletop(pts)
    assert "no table plane" in str(info.value)
    assert "input.crop=" in info.value.fix and "input.max_depth=" in info.value.fix
    assert "can pick the floor" in info.value.fix


@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.render
def test_simulated_floor_behind_the_table_picks_the_table() -> None:
    pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
    pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)
    pytest.importorskip("tcf_segmenters", exc_type=ModuleNotFoundError)
    from tcf.perception.pipeline import perceive
    from tcf.registry import BuildContext, discover
    from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
    from tcf_kinect.config import KinectConfig
    from tcf_pybullet.config import PybulletConfig

    registry = discover()
    robot = registry.create("robot", PybulletConfig(), BuildContext(seed=0))
    boxes = [ObjectSpec(name=f"b{i}", shape="box", size=[0.05, 0.05, 0.08], position=[0.5 + 0.1 * i, -0.1 + 0.1 * i, 0.04])
             for i in range(3)]
    try:
        robot.load_scene(SceneSpec("floor", TableSpec(), BinSpec(), boxes))
        # the floor: a static 8 m x 8 m slab 0.75 m under the table top (the backend's own table builder)
        robot._make_table(TableSpec(size=[8.0, 8.0], color=[0.5, 0.5, 0.5, 1.0]), [4.0, 4.0, 0.01], [0.65, 0.0, -0.76])
        # the thesis's camera direction, pulled back 2.5x: the floor fills most of the frame
        cap = registry.create("sensor", KinectConfig(position=[1.47, -0.15, 1.81], look_at=[0.52, 0.0, 0.0]),
                              BuildContext(seed=0)).capture(robot)
    finally:
        robot.close()
    result = perceive(cap.cloud, registry.create("segmenter", {"name": "lccp"}))
    cands = result.tabletop.candidates
    assert cands[0]["coefficients"][3] == pytest.approx(0.75, abs=0.01) and not cands[0]["chosen"]  # the floor
    assert cands[0]["inliers"] > 2 * result.tabletop.table_mask.sum()  # ... is by far the largest plane
    assert cands[0]["points_above"] > 0  # the floor competes: its points above are counted
    assert abs(result.plane.offset) < 0.005 and result.plane.normal[2] > 0.999  # the table top, z = 0
    assert len(result.objects) == 3 and codes(result.tabletop) == []


def test_table_candidate_probability_must_be_a_probability() -> None:
    from tcf.errors import ConfigError

    for bad in (0.0, 1.0, 1.5):
        with pytest.raises(ConfigError, match="table_candidate_probability"):
            PerceptionConfig(table_candidate_probability=bad)


def test_a_later_candidate_with_the_default_confidence_is_still_found() -> None:
    """The wall of a frame whose table is its largest plane is a candidate at 0.99, as at open3d's 1 - 1e-8."""
    rng = np.random.default_rng(1)
    table = plane_grid((0.3, 1.0), (-0.4, 0.4), 0.0, 0.004, rng)
    wall = plane_grid((-0.4, 0.4), (0.0, 0.6), 0.0, 0.006, rng)[:, [2, 0, 1]] + [1.2, 0.0, 0.05]  # x = 1.2
    pts = np.vstack([table, wall, box((0.6, 0.0), (0.05, 0.05, 0.08), rng)])
    tops = [extract_tabletop(pts, PerceptionConfig(table_candidate_probability=p)) for p in (0.99, 1.0 - 1e-8)]
    for top in tops:
        assert len(top.candidates) >= 2 and top.candidates[0]["chosen"]
        assert abs(top.candidates[1]["coefficients"][0]) > 0.99  # the wall, x = const
        # the wall neither competes nor is parallel to the table: its points above are not counted
        assert top.candidates[0]["points_above"] > 0 and top.candidates[1]["points_above"] is None
    assert np.array_equal(tops[0].object_mask, tops[1].object_mask)
