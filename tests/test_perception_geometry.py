"""The vectorised geometry helpers of perception against plain reference computations.

Each fast path (the dense cube table of :func:`voxel_centroids`, the blocked inlier counts of
RANSAC, the column-major :func:`dot_rows`) must give exactly what the straightforward
computation gives: perception's "same labels and models" claims rest on it.
"""

from __future__ import annotations

import numpy as np
import pytest

from tcf.perception import geometry
from tcf.perception.geometry import _inlier_counts, cross3, dot_rows, voxel_centroids


def _reference_centroids(points: np.ndarray, voxel: float) -> np.ndarray:
    """Centroids per cube by a dict, ordered by the cube's linear index (the documented order)."""
    keys = np.floor((points - points.min(axis=0)) / voxel).astype(np.int64)
    dims = keys.max(axis=0) + 1
    linear = (keys[:, 0] * dims[1] + keys[:, 1]) * dims[2] + keys[:, 2]
    groups: dict[int, list[int]] = {}
    for row, key in enumerate(linear.tolist()):
        groups.setdefault(key, []).append(row)
    return np.array([points[groups[k]].mean(axis=0) for k in sorted(groups)])


@pytest.mark.parametrize("dense", [True, False])
def test_voxel_centroids_match_a_plain_grouping(dense: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    if not dense:  # the np.unique path of a cloud whose bounding box holds too many cubes
        monkeypatch.setattr(geometry, "_DENSE_VOXEL_CELLS", 0)
    rng = np.random.default_rng(3)
    points = np.vstack([rng.random((3000, 3)) * [0.4, 0.3, 0.1], rng.random((50, 3)) * 2.0 - 1.0])
    got = voxel_centroids(points, 0.01)
    want = _reference_centroids(points, 0.01)
    assert got.shape == want.shape
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_voxel_centroids_dense_and_sorted_paths_agree_bit_for_bit(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(4)
    points = rng.normal(size=(20_000, 3)) * 0.2
    dense = voxel_centroids(points, 0.005)
    monkeypatch.setattr(geometry, "_DENSE_VOXEL_CELLS", 0)
    assert np.array_equal(dense, voxel_centroids(points, 0.005))


@pytest.mark.parametrize("n", [5, 2_000, 70_000])
def test_inlier_counts_match_the_whole_batch_computation(n: int) -> None:
    rng = np.random.default_rng(n)
    coords = np.ascontiguousarray(rng.random((3, n)), dtype=np.float32)
    normals = rng.normal(size=(37, 3)).astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = (rng.random(37) - 0.5).astype(np.float32)
    dist = normals[:, 0:1] * coords[0]
    dist += normals[:, 1:2] * coords[1]
    dist += normals[:, 2:3] * coords[2]
    dist += offsets[:, None]
    want = np.count_nonzero(np.abs(dist) <= 0.05, axis=1)
    assert want.sum() > 0
    assert np.array_equal(_inlier_counts(coords, normals, offsets, 0.05), want)


def test_dot_rows_is_the_matrix_product() -> None:
    rng = np.random.default_rng(5)
    points = rng.random((1000, 3))
    vectors = rng.normal(size=(2, 3))
    out = dot_rows(points, vectors)
    assert out.shape == (1000, 2)
    np.testing.assert_allclose(out, points @ vectors.T, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(dot_rows(points, vectors[0]), points @ vectors[0], rtol=1e-12, atol=1e-12)
    # the columns are what later passes read: each one contiguous
    assert out[:, 0].flags.c_contiguous


@pytest.mark.parametrize("shape", ["disc", "square_grid", "line", "few"])
def test_hull_candidates_keep_every_hull_vertex(shape: str) -> None:
    from scipy.spatial import ConvexHull

    from tcf.perception.geometry import _maybe_hull_vertices

    rng = np.random.default_rng(7)
    if shape == "disc":
        r, a = np.sqrt(rng.random(5000)), rng.random(5000) * 2 * np.pi
        pts = np.column_stack([r * np.cos(a), r * np.sin(a)])
    elif shape == "square_grid":  # many collinear border points and repeated extremes
        g = np.arange(40) * 0.02
        pts = np.array([(x, y) for x in g for y in g])
    elif shape == "line":
        pts = np.column_stack([np.linspace(0, 1, 50), np.linspace(0, 1, 50) * 0.5])
    else:
        pts = rng.random((6, 2))
    keep = _maybe_hull_vertices(pts)
    if shape in ("line", "few"):
        assert keep.all()
        return
    assert keep.sum() < len(pts) / 3  # the interior goes
    full = set(map(tuple, pts[ConvexHull(pts).vertices]))
    kept = set(map(tuple, pts[keep][ConvexHull(pts[keep]).vertices]))
    assert kept == full


def test_cross3_is_numpys_cross_to_the_bit() -> None:
    rng = np.random.default_rng(3)
    for a_shape, b_shape in (((3,), (3,)), ((64, 3), (64, 3)), ((3,), (9, 3))):
        a, b = rng.standard_normal(a_shape), rng.standard_normal(b_shape)
        assert np.array_equal(cross3(a, b), np.cross(a, b))
