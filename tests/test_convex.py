"""tcf.convex: validation, padding of degenerate vertex sets, hull triangulation (no engine)."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.errors import TcfError
from tcf.convex import (InvalidShapeError, build_hull, hull_from_triangles, hull_like, hulls_from_triangles, hulls_like,
                        mesh_from_triangles, meshes_from_triangles, pad_degenerate, validate_vertices)



def test_invalid_shape_error_is_a_tcf_error() -> None:
    assert issubclass(InvalidShapeError, TcfError)
    with pytest.raises(InvalidShapeError, match=r"2 of 3 vertices contain NaN \(rows \[0, 2\]\)") as info:
        validate_vertices([[np.nan, 0, 0], [0, 0, 0], [0, np.nan, 0]])
    assert "drop non-finite points" in info.value.one_line()
    with pytest.raises(InvalidShapeError, match="not numeric"):
        validate_vertices([["a", "b", "c"]])


@pytest.mark.parametrize(
    ("points", "padded"),
    [
        (np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]), 1),  # flat
        (np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), 1),  # 3 points
        (np.array([[0.0, 0.0, 0.0], [0.3, 0.3, 0.3]]), 2),  # a segment
        (np.array([[0.1, 0.2, 0.3]]), 3),  # a point
        (np.array([[0.1, 0.2, 0.3]] * 5), 3),  # one point, repeated
        (np.eye(3) - 1.0 / 3.0 + [[0, 0, 0], [0, 0, 0], [0, 0, 1.0]], 0),  # a tetrahedron-like set
    ],
)
def test_degenerate_sets_are_padded_to_min_thickness(points: np.ndarray, padded: int) -> None:
    if padded == 0:
        points = np.vstack([points, [0.0, 0.0, 0.0]])
    padded_pts, n = pad_degenerate(points, 1e-5)
    assert n == padded and len(padded_pts) == len(points) * 2**padded
    mesh = build_hull(points, 1e-5)
    assert mesh.padded_axes == padded
    # Padding offsets by +-min_thickness/2 along the thin principal axes, nothing more.
    assert np.abs(mesh.vertices[:, None, :] - points[None, :, :]).min(axis=1).max() <= 0.5e-5 * np.sqrt(3) + 1e-12


def test_flat_set_becomes_a_slab_on_its_plane() -> None:
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(-0.05, 0.05, (30, 2)), np.full(30, 0.2)])
    mesh = build_hull(pts, 1e-5)
    assert mesh.padded_axes == 1
    np.testing.assert_allclose(np.sort(np.unique(np.round(mesh.vertices[:, 2], 9))), [0.2 - 5e-6, 0.2 + 5e-6])


# --- hulls whose triangles are known (perception's own Qhull) ----------------------------------


def _box_cloud(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 1.0, (400, 3)) * [0.05, 0.03, 0.04]


def test_perception_hull_triangles_are_build_hulls_polytope() -> None:
    from tcf.perception.geometry import convex_hull_3d

    pts = _box_cloud(0)
    vertices, triangles = convex_hull_3d(pts, triangles=True)
    assert np.array_equal(vertices, convex_hull_3d(pts))  # the same vertices as without triangles
    mesh = mesh_from_triangles(vertices, triangles, 1e-5)
    assert mesh is not None and mesh.padded_axes == 0
    assert np.array_equal(mesh.vertices, vertices) and np.array_equal(mesh.source, np.arange(len(vertices)))
    fresh = build_hull(vertices, 1e-5)  # what a checker's convex() triangulates anew
    assert sorted(map(tuple, fresh.vertices)) == sorted(map(tuple, mesh.vertices))
    # the same solid: equal volumes and every vertex on or inside the other mesh's facets
    assert _volume(mesh) == pytest.approx(_volume(fresh), rel=1e-12)
    flat = np.column_stack([pts[:, :2], np.zeros(len(pts))])  # coplanar: Qhull joggles, no triangles
    assert convex_hull_3d(flat, triangles=True)[1] is None


def _volume(mesh) -> float:
    a, b, c = (mesh.vertices[mesh.triangles[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->", a, np.cross(b, c))) / 6.0


def test_triangles_that_are_not_the_hull_are_refused() -> None:
    from tcf.perception.geometry import convex_hull_3d

    vertices, triangles = convex_hull_3d(_box_cloud(1), triangles=True)
    assert mesh_from_triangles(vertices, triangles, 1e-5) is not None
    rng = np.random.default_rng(2)
    moved = vertices + rng.normal(scale=0.002, size=vertices.shape)  # vertices replaced, triangles stale
    assert mesh_from_triangles(moved, triangles, 1e-5) is None
    assert mesh_from_triangles(vertices, triangles[:, ::-1], 1e-5) is None  # inward
    assert mesh_from_triangles(vertices, triangles[1:], 1e-5) is None  # a hole
    holed = triangles.copy()
    holed[0] = holed[1]  # a triangle twice, another missing: the counts still match
    assert mesh_from_triangles(vertices, holed, 1e-5) is None
    assert mesh_from_triangles(vertices, triangles.astype(float), 1e-5) is None
    assert mesh_from_triangles(vertices[:-1], triangles, 1e-5) is None  # indices past the vertices
    assert mesh_from_triangles(vertices[:2], np.zeros((0, 3), dtype=np.int64), 1e-5) is None  # no solid
    assert hull_from_triangles(vertices[:2], np.zeros((0, 3), dtype=np.int64), 1e-5).padded_axes == 2
    # a set thinner than min_thickness along one axis must be padded: not taken as is
    thin = vertices * [1.0, 1.0, 1e-6]
    assert mesh_from_triangles(thin, triangles, 1e-5) is None
    assert hull_from_triangles(thin, triangles, 1e-5).padded_axes == 1
    with pytest.raises(InvalidShapeError, match="NaN"):
        mesh_from_triangles(np.where(np.arange(len(vertices))[:, None] == 0, np.nan, vertices), triangles, 1e-5)


def test_hull_from_triangles_falls_back_to_a_fresh_hull() -> None:
    from tcf.perception.geometry import convex_hull_3d

    vertices, triangles = convex_hull_3d(_box_cloud(3), triangles=True)
    rng = np.random.default_rng(4)
    moved = vertices + rng.normal(scale=0.002, size=vertices.shape)
    for given in (None, triangles):
        got, fresh = hull_from_triangles(moved, given, 1e-5), build_hull(moved, 1e-5)
        assert np.array_equal(got.vertices, fresh.vertices) and np.array_equal(got.triangles, fresh.triangles)


def _same_mesh(a, b) -> bool:
    if a is None or b is None:
        return a is b
    return (np.array_equal(a.vertices, b.vertices) and np.array_equal(a.triangles, b.triangles)
            and a.padded_axes == b.padded_axes and np.array_equal(a.source, b.source))


def _meshes_good_and_bad():
    """Perception-style hull meshes and the ways a mesh stops fitting its vertices (or never did)."""
    from tcf.perception.geometry import convex_hull_3d

    rng = np.random.default_rng(11)
    pairs = []
    for seed in range(6):
        vertices, triangles = convex_hull_3d(_box_cloud(seed), triangles=True)
        vertices = vertices - vertices.mean(axis=0)
        holed = triangles.copy()
        holed[0] = holed[1]
        pairs += [(vertices, triangles), (vertices + rng.normal(scale=0.002, size=vertices.shape), triangles),
                  (vertices, triangles[:, ::-1]), (vertices, triangles[1:]), (vertices, holed),
                  (vertices, triangles.astype(float)), (vertices[:-1], triangles), (vertices * [1.0, 1.0, 1e-6], triangles),
                  (vertices, None), (vertices[:2], np.zeros((0, 3), dtype=np.int64))]
    return pairs


def test_batched_mesh_checks_give_the_single_answers() -> None:
    pairs = _meshes_good_and_bad()
    single = [None if t is None else mesh_from_triangles(v, t, 1e-5) for v, t in pairs]
    assert sum(m is not None for m in single) == 6  # only the untouched meshes pass
    for step in (len(pairs), 4, 1):  # whole, in groups, one by one
        batched = []
        for start in range(0, len(pairs), step):
            part = pairs[start:start + step]
            batched += meshes_from_triangles([v for v, _ in part], [t for _, t in part], 1e-5)
        assert all(_same_mesh(a, b) for a, b in zip(single, batched))
    hulls = hulls_from_triangles([v for v, _ in pairs], [t for _, t in pairs], 1e-5)
    assert all(_same_mesh(a, hull_from_triangles(v, t, 1e-5)) for a, (v, t) in zip(hulls, pairs))
    with pytest.raises(InvalidShapeError, match="NaN"):
        v, t = pairs[0]
        meshes_from_triangles([v, np.where(np.arange(len(v))[:, None] == 0, np.nan, v)], [t, t], 1e-5)


def test_batched_hull_like_gives_the_single_hulls() -> None:
    class Shape:  # what a checker's shape carries
        def __init__(self, mesh) -> None:
            self.vertices, self.triangles, self.source = mesh.vertices, mesh.triangles, mesh.source

    rng = np.random.default_rng(5)
    shapes, images = [], []
    for seed in range(4):
        pts = _box_cloud(seed)
        shape = Shape(build_hull(pts, 1e-5))
        shapes += [shape] * 4 + [None]
        images += [pts * [0.8, 0.9, 1.0] + 0.01, pts * [1.0, 1.0, 1e-7], pts * [-1.0, 1.0, 1.0],
                   pts[:3], rng.normal(size=(20, 3))]  # eroded; flat; mirrored; too few rows; no shape
    many = hulls_like(shapes, images, 1e-5)
    assert all(_same_mesh(a, hull_like(s, v, 1e-5)) for a, s, v in zip(many, shapes, images))
