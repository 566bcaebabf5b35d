"""Object modelling on synthetic boxes: dims, directions, hull, top surface, naming, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from tcf.perception import PerceptionConfig, model_object, model_objects, pushing_directions
from tcf.perception.geometry import plane_basis
from tcf.plane import Plane

from test_perception import box_points  # noqa: E402  (tests/ is on sys.path under pytest)

TABLE = Plane(np.array([0.0, 0.0, 1.0, 0.0]))


def _inside_hull(vertices: np.ndarray, points: np.ndarray, tol: float = 1e-7) -> np.ndarray:
    eq = ConvexHull(vertices).equations
    return (points @ eq[:, :3].T + eq[:, 3] <= tol).all(axis=1)


@pytest.mark.parametrize("yaw", [0.0, 0.5, -1.1, 2.0])
def test_box_model_dims_directions_hull(yaw: float) -> None:
    rng = np.random.default_rng(0)
    size = [0.12, 0.06, 0.08]
    pts = box_points(rng, [0.6, 0.1], size, yaw, noise=0.0005)
    obj = model_object(pts, TABLE, "o0")
    assert obj.name == "o0" and obj.frame == "world"
    assert np.allclose(obj.box_dims, size, atol=0.005)
    assert abs(obj.top_height - size[2]) < 0.003
    long_side = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    assert abs(obj.direction("dir1") @ long_side) > 0.995
    d = obj.directions
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.allclose(d @ TABLE.normal, 0.0, atol=1e-9)  # on the table plane
    assert np.allclose(d[1], -d[0]) and np.allclose(d[3], -d[2])
    assert abs(d[0] @ d[2]) < 1e-9
    assert d[2] @ np.cross(TABLE.normal, d[0]) > 0.999  # dir3 has the sign of n x dir1
    assert np.allclose(obj.normal, [0, 0, 1])
    # the hull holds the points and their projections, and reaches the table
    assert _inside_hull(obj.hull_vertices, np.vstack([obj.points, obj.projected]), tol=1e-6).all()
    # noisy side points dip below the table; the hull goes down to the table or to them
    assert abs(obj.hull_vertices[:, 2].min() - min(0.0, pts[:, 2].min())) < 1e-9
    assert np.allclose(obj.projected[:, 2], 0.0)
    assert np.allclose(obj.centroid, np.vstack([obj.points, obj.projected]).mean(axis=0))


def test_top_surface_is_the_top_face() -> None:
    rng = np.random.default_rng(1)
    pts = box_points(rng, [0.5, 0.0], [0.1, 0.05, 0.09], 0.3)
    obj = model_object(pts, TABLE, "o0")
    assert obj.extra["top_refined"]
    assert np.all(np.abs(obj.top_points[:, 2] - 0.09) < 0.006)
    assert len(obj.top_points) > 0.9 * np.sum(np.abs(pts[:, 2] - 0.09) < 0.002)
    assert np.allclose(obj.top_centroid, [0.5, 0.0, 0.09], atol=0.003)
    assert obj.extra["top_plane"][2] > 0.99  # oriented up

    flat = model_object(pts, TABLE, "o0", PerceptionConfig(refine_top=False))
    assert not flat.extra["top_refined"] and len(flat.top_points) == len(pts)


def test_tall_box_whose_side_is_its_largest_plane() -> None:
    """The largest plane is a side (rejected: 90 deg from the table normal); the top is found next."""
    rng = np.random.default_rng(2)
    pts = box_points(rng, [0.5, 0.0], [0.06, 0.04, 0.25], 0.0)
    # a sensor at -x, -y sees the top and two sides: the top is ~9 % of the segment
    pts = pts[(pts[:, 2] > 0.245) | ((pts[:, 0] < 0.529) & (pts[:, 1] < 0.019))]
    obj = model_object(pts, TABLE, "o0")
    assert obj.extra["top_refined"]
    assert np.all(np.abs(obj.top_points[:, 2] - 0.25) < 0.006)
    assert abs(obj.direction("dir1") @ [1, 0, 0]) > 0.99
    # without the top, the first principal axis is the height: skipped, dir1 comes from the
    # next one (the L of the two seen sides skews it by ~20 deg: why the top is refined)
    whole = model_object(pts, TABLE, "o0", PerceptionConfig(refine_top=False))
    assert abs(whole.direction("dir1") @ [1, 0, 0]) > 0.9


def test_box_seen_only_from_the_top_still_reaches_the_table() -> None:
    rng = np.random.default_rng(3)
    size = [0.1, 0.04, 0.05]
    top_only = box_points(rng, [0.7, -0.1], size, 0.8, sides=False)
    obj = model_object(top_only, TABLE, "o0")
    heights = TABLE.signed_distance(obj.hull_vertices)
    assert abs(heights.min()) < 1e-9 and abs(heights.max() - 0.05) < 0.002
    assert np.allclose(obj.box_dims, size, atol=0.005)
    # the hull's footprint is the top's footprint: a point under the top, at mid height, is inside
    assert _inside_hull(obj.hull_vertices, np.array([[0.7, -0.1, 0.025]])).all()


def test_tilted_table_directions_lie_on_the_table() -> None:
    rng = np.random.default_rng(4)
    n = np.array([0.1, 0.05, 1.0])
    n /= np.linalg.norm(n)
    plane = Plane(np.append(n, -0.2))
    u, v = plane_basis(n)
    local = box_points(rng, [0.0, 0.0], [0.1, 0.05, 0.04], 0.0)
    rot = np.stack([u, v, n], axis=1)  # box axes -> the plane's basis
    pts = local @ rot.T + plane.project(np.array([[0.6, 0.0, 0.2]]))[0]
    obj = model_object(pts, plane, "o3")
    assert np.allclose(obj.directions @ n, 0.0, atol=1e-9)
    assert abs(obj.direction("dir1") @ u) > 0.995
    assert np.allclose(obj.box_dims, [0.1, 0.05, 0.04], atol=0.005)
    assert np.allclose(plane.signed_distance(obj.projected), 0.0, atol=1e-12)


def test_dir1_sign_rule() -> None:
    """dir1 points to +u (world +x) when closer to u, else to +v (world +y); direction of the
    object's axis and the order of its points do not matter."""
    rng = np.random.default_rng(5)
    along_x = box_points(rng, [0.6, 0.0], [0.12, 0.04, 0.05], 0.0, noise=0.0)
    for yaw, expect in ((0.0, [1, 0, 0]), (np.pi, [1, 0, 0]), (np.pi / 2, [0, 1, 0]), (-np.pi / 2, [0, 1, 0])):
        pts = box_points(rng, [0.6, 0.0], [0.12, 0.04, 0.05], yaw, noise=0.0)
        d1 = model_object(pts, TABLE, "o0").direction("dir1")
        assert d1 @ expect > 0.99, (yaw, d1)
    shuffled = along_x[rng.permutation(len(along_x))]
    assert model_object(shuffled, TABLE, "o0").direction("dir1") @ [1, 0, 0] > 0.99
    # the rule itself, on a diagonal-ish top: closer to -v than to u -> flipped to +v
    top = np.column_stack([np.linspace(0, 0.1, 50) * 0.3, -np.linspace(0, 0.1, 50), np.full(50, 0.05)])
    top += rng.normal(0, 1e-4, top.shape)
    d = pushing_directions(top, TABLE)
    assert d[0][1] > 0 and abs(d[0][1]) > abs(d[0][0])


def test_model_objects_names_by_segment_and_drops_small_ones() -> None:
    rng = np.random.default_rng(6)
    a = box_points(rng, [0.5, 0.2], [0.08, 0.05, 0.05], 0.0)
    b = box_points(rng, [0.6, -0.2], [0.06, 0.06, 0.04], 0.0)
    crumb = box_points(rng, [0.8, 0.0], [0.01, 0.01, 0.01], 0.0)
    pts = np.vstack([b, crumb, a, rng.uniform(0.3, 0.9, (20, 3))])
    labels = np.concatenate(
        [np.full(len(b), 7), np.full(len(crumb), 2), np.full(len(a), 4), np.full(20, -1)]
    ).astype(np.int32)
    models = model_objects(pts, labels, TABLE, PerceptionConfig(min_object_points=100))
    assert [m.name for m in models] == ["o0", "o1"]
    assert [m.extra["segment"] for m in models] == [4, 7]  # ascending id; segment 2 too small
    assert len(models[0].points) == len(a) and np.allclose(models[0].centroid[:2], [0.5, 0.2], atol=0.003)
    assert model_objects(pts[:0], labels[:0], TABLE) == []
    with pytest.raises(ValueError, match="labels for"):
        model_objects(pts, labels[:-1], TABLE)


def test_degenerate_segments() -> None:
    with pytest.raises(ValueError, match="at least 3 finite points"):
        model_object(np.zeros((2, 3)), TABLE, "o0")
    # a flat patch lying on the table (all projections coincide with the points): still a model
    rng = np.random.default_rng(7)
    patch = np.column_stack([rng.uniform(0.5, 0.6, 200), rng.uniform(0.0, 0.03, 200), np.zeros(200)])
    obj = model_object(patch, TABLE, "o0")
    assert obj.top_height == 0.0 and obj.box_dims[2] < 1e-6 and len(obj.hull_vertices) >= 3
    assert abs(obj.direction("dir1") @ [1, 0, 0]) > 0.99


def test_modelling_is_deterministic() -> None:
    rng = np.random.default_rng(8)
    pts = box_points(rng, [0.5, 0.0], [0.1, 0.05, 0.07], 0.6, noise=0.002)
    runs = [model_object(pts, TABLE, "o0", seed=4) for _ in range(5)]
    for other in runs[1:]:
        assert np.array_equal(other.top_points, runs[0].top_points)
        assert np.array_equal(other.directions, runs[0].directions)
        assert np.array_equal(other.hull_vertices, runs[0].hull_vertices)


def test_a_support_rests_its_load_on_its_top_plane_not_on_stray_side_points() -> None:
    """A 6 cm box whose segment took in a strip of the side of the box stacked on it (to 7.7 cm,
    as SAPIEN's seed-6 default scene): the highest point is 1.7 cm too high, and a grasp of the
    top box kept its fingertips above it held nothing. The top plane's height is right."""
    rng = np.random.default_rng(5)
    pts = box_points(rng, [0.52, -0.115], [0.06, 0.04, 0.06], 0.0, sides=False)  # seen from above
    strip = np.column_stack([rng.uniform(0.50, 0.54, 60), np.full(60, -0.13), rng.uniform(0.06, 0.077, 60)])
    obj = model_object(np.vstack([pts, strip]), TABLE, "o1")
    assert abs(obj.top_height - 0.077) < 0.001
    assert obj.extra["top_refined"] and abs(obj.resting_height(TABLE) - 0.06) < 0.002
    assert obj.resting_height(TABLE) == obj.top_level(TABLE)
    flat = model_object(np.vstack([pts, strip]), TABLE, "o1", PerceptionConfig(refine_top=False))
    assert flat.resting_height(TABLE) == flat.top_height  # no top plane found: the cautious top
