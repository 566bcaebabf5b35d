"""Unit tests of the segmenters on synthetic clouds (no renderer): the helpers, the LCCP
criteria on hand-made patches, edge cases of the interface (NaNs, empty, tiny clouds)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tcf.cloud import PointCloud
from tcf.interfaces.segmenter import Segmenter
from tcf.plane import Plane
from tcf_segmenters.config import EuclideanConfig, LccpConfig
from tcf_segmenters.euclidean import EuclideanSegmenter
from tcf_segmenters.lccp import LccpSegmenter, edge_criteria, k_convexity, merge_small_segments
from tcf_segmenters.supervoxels import fit_sensor_position
from tcf_segmenters import voxelgrid
from tcf_segmenters.voxelgrid import OFFSETS_26, compact_labels, voxelize

TABLE = Plane([0.0, 0.0, 1.0, 0.0])
VIEW = np.array([0.9, -0.06, 0.72])  # the thesis Kinect position (m, world)


def box_surface(lo: list[float], hi: list[float], rng: np.random.Generator, spacing: float = 0.002) -> np.ndarray:
    """Noisy samples (m) of the faces of the box [lo, hi] that face ``VIEW`` (the bottom never)."""
    lo_a, hi_a = np.asarray(lo, float), np.asarray(hi, float)
    pts = []
    for axis in range(3):
        for side, value in ((-1, lo_a[axis]), (1, hi_a[axis])):
            if axis == 2 and side < 0:
                continue
            centre = (lo_a + hi_a) / 2
            centre[axis] = value
            if side * (VIEW[axis] - value) <= 0:
                continue  # faces away from the sensor
            u, v = [k for k in range(3) if k != axis]
            gu = np.arange(lo_a[u], hi_a[u], spacing)
            gv = np.arange(lo_a[v], hi_a[v], spacing)
            uu, vv = np.meshgrid(gu, gv, indexing="ij")
            face = np.zeros((uu.size, 3))
            face[:, u], face[:, v], face[:, axis] = uu.ravel(), vv.ravel(), value
            pts.append(face)
    out = np.concatenate(pts)
    return out + rng.normal(0.0, 0.0005, out.shape)


@pytest.fixture(params=["euclidean", "lccp"])
def segmenter(request: pytest.FixtureRequest) -> Segmenter:
    return EuclideanSegmenter(EuclideanConfig()) if request.param == "euclidean" else LccpSegmenter(LccpConfig())


# --- helpers ------------------------------------------------------------------------------------


def test_voxelize_maps_points_and_finds_26_neighbours() -> None:
    ijk = np.stack(np.meshgrid(*[np.arange(3)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    xyz = np.repeat((ijk + 0.5) * 0.01, 2, axis=0)  # two points at each centre of a 3x3x3 block
    grid = voxelize(np.vstack([xyz, [[0.0, 0.0, 0.0]]]), 0.01)  # (the grid is anchored at the minimum corner)
    assert len(grid) == 27 and sorted(grid.count.tolist()) == [2.0] * 26 + [3.0]
    pv = grid.point_voxel[:-1]
    assert np.all(pv[::2] == pv[1::2]) and len(set(pv[::2].tolist())) == 27  # each centre its own voxel
    edges = grid.adjacency()
    degree = np.bincount(edges.ravel(), minlength=27)
    centre = int(np.nonzero(np.all(np.isclose(grid.centroid, 0.015), axis=1))[0][0])
    assert degree[centre] == 26
    assert len(edges) == len(np.unique(np.sort(edges, axis=1), axis=0))  # each edge once


@pytest.mark.parametrize("spread", [0.0, 3.0])
def test_neighbours_match_the_binary_search(spread: float) -> None:
    """A compact cloud takes the dense key table, one with far points (a sparse grid) the binary search."""
    rng = np.random.default_rng(2)
    pts = np.vstack([rng.random((2000, 3)) * 0.05, rng.random((5, 3)) * spread])
    grid = voxelize(pts, 0.004)
    dense = np.prod(grid.dims) <= voxelgrid._DENSE_CELLS_PER_VOXEL * len(grid) + voxelgrid._DENSE_CELLS_MIN
    assert dense == (spread == 0.0)
    searched = np.stack([grid.lookup(grid.ijk + off) for off in OFFSETS_26], axis=1)
    assert (searched >= 0).any() and (searched < 0).any()
    assert np.array_equal(grid.neighbours(), searched)


def test_compact_labels_orders_by_size_and_drops_small() -> None:
    labels = np.array([5, 5, 9, 9, 9, 2, -1, 7])
    out = compact_labels(labels, min_size=2)
    assert out.dtype == np.int32
    assert out.tolist() == [1, 1, 0, 0, 0, -1, -1, -1]


def test_merge_small_segments_joins_the_largest_neighbour() -> None:
    # Chain of supervoxels 0-1-2-3-4-5: segments A = {0, 1, 2}, B = {3}, C = {4, 5}.
    seg = np.array([0, 0, 0, 1, 2, 2])
    edges = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5]])
    merged = merge_small_segments(seg, edges, min_size=2)
    assert merged.tolist() == [0, 0, 0, 0, 1, 1]  # B went to A (3 > 2 supervoxels)
    assert merge_small_segments(seg, edges, min_size=1).tolist() == seg.tolist()


def test_k_convexity_needs_common_convex_neighbours() -> None:
    # A triangle 0-1-2 plus a pendant edge 2-3, all convex.
    edges = np.array([[0, 1], [0, 2], [1, 2], [2, 3]])
    convex = np.ones(4, bool)
    assert k_convexity(4, edges, convex, 1).tolist() == [True, True, True, False]
    assert k_convexity(4, edges, convex, 0).tolist() == [True] * 4
    assert not k_convexity(4, edges, convex, 2).any()


def _two_patches(n1: list[float], n2: list[float], x1: list[float], x2: list[float]) -> SimpleNamespace:
    n = np.array([n1, n2], float)
    return SimpleNamespace(
        edges=np.array([[0, 1]]), normal=n / np.linalg.norm(n, axis=1, keepdims=True), centroid=np.array([x1, x2], float)
    )


def test_convexity_criterion_on_a_ridge_and_a_valley() -> None:
    cfg = LccpConfig()
    # A box edge: top patch (normal up) and front patch (normal +x) below and in front of it.
    ridge = _two_patches([0, 0, 1], [1, 0, 0], [0.0, 0, 0.05], [0.01, 0, 0.04])
    assert edge_criteria(ridge, cfg).convex.all()
    # A concave corner: a floor patch in front of a wall facing +x.
    valley = _two_patches([0, 0, 1], [1, 0, 0], [0.01, 0, 0.0], [0.0, 0, 0.01])
    assert not edge_criteria(valley, cfg).convex.any()
    # Coplanar patches are convex whatever the sign of the tiny normal difference.
    flat = _two_patches([0, 0.01, 1], [0, -0.01, 1], [0, 0, 0], [0, 0.02, 0])
    assert edge_criteria(flat, cfg).convex.all()


def test_sanity_and_smoothness_cut_steps() -> None:
    cfg = LccpConfig()
    # Connection along the planes' intersection line (a step seen edge-on): insane.
    along = _two_patches([0, 0, 1], [1, 0, 0], [0, 0.0, 0.05], [0.0005, 0.02, 0.0495])
    assert not edge_criteria(along, cfg).sane.any()
    # Two parallel tops 2 cm apart in height: a step, not a surface.
    step = _two_patches([0, 0, 1], [0, 0, 1], [0, 0, 0.07], [0, 0.02, 0.05])
    assert not edge_criteria(step, cfg).smooth.any()


def test_sensor_fit_explains_the_votes() -> None:
    # Faces on a circle seen from a sensor at (1, 0): only the half facing it is visible.
    ang = np.radians(np.arange(-80, 81, 20))
    pts = 0.1 * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    normals = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    votes = np.ones(len(ang))
    votes[::3] = -1  # the votes say these normals point inwards
    normals[::3] *= -1  # ... because they were given flipped
    c = fit_sensor_position(pts, normals, votes, np.ones(len(ang)))
    assert c[0] > 0.2 and abs(np.arctan2(c[1], c[0])) < np.radians(30)


# --- the segmenters on synthetic clouds ------------------------------------------------------------


def test_one_box_is_one_segment(segmenter: Segmenter) -> None:
    xyz = box_surface([0.47, -0.03, 0.0], [0.53, 0.03, 0.06], np.random.default_rng(0))
    labels = segmenter.segment(PointCloud(xyz), TABLE)
    assert labels.shape == (len(xyz),) and labels.dtype == np.int32
    assert labels.max() == 0 and (labels == 0).mean() > 0.98


def test_separated_boxes_are_separate_segments(segmenter: Segmenter) -> None:
    rng = np.random.default_rng(1)
    a = box_surface([0.45, -0.10, 0.0], [0.51, -0.05, 0.05], rng)
    b = box_surface([0.45, 0.00, 0.0], [0.55, 0.06, 0.08], rng)
    labels = segmenter.segment(PointCloud(np.concatenate([a, b])), TABLE)
    la, lb = labels[: len(a)], labels[len(a) :]
    assert labels.max() == 1
    assert len(set(la[la >= 0])) == 1 and len(set(lb[lb >= 0])) == 1 and la[0] != lb[0]


def test_nan_points_are_unassigned_and_keep_their_index(segmenter: Segmenter) -> None:
    xyz = box_surface([0.47, -0.03, 0.0], [0.53, 0.03, 0.06], np.random.default_rng(2))
    with_nan = xyz.copy()
    with_nan[::7] = np.nan
    labels = segmenter.segment(PointCloud(with_nan), TABLE)
    assert np.all(labels[::7] == -1)
    finite = np.isfinite(with_nan).all(axis=1)
    assert np.all(labels[finite] == segmenter.segment(PointCloud(with_nan[finite]), TABLE))


@pytest.mark.parametrize("count", [0, 1, 5])
def test_empty_and_tiny_clouds(segmenter: Segmenter, count: int) -> None:
    xyz = np.random.default_rng(3).uniform(0.0, 0.01, (count, 3)) + [0.5, 0.0, 0.02]
    labels = segmenter.segment(PointCloud(xyz), TABLE)
    assert labels.shape == (count,) and labels.dtype == np.int32 and np.all(labels == -1)
    all_nan = segmenter.segment(PointCloud(np.full((4, 3), np.nan)), TABLE)
    assert all_nan.tolist() == [-1] * 4


def test_a_downward_table_normal_is_handled() -> None:
    xyz = box_surface([0.47, -0.03, 0.0], [0.53, 0.03, 0.06], np.random.default_rng(4))
    seg = LccpSegmenter(LccpConfig())
    up = seg.segment(PointCloud(xyz), TABLE)
    down = seg.segment(PointCloud(xyz), TABLE.flipped())
    assert np.array_equal(up, down)


def test_configs_reject_impossible_values() -> None:
    with pytest.raises(ValueError, match="voxel_resolution"):
        LccpConfig(voxel_resolution=0.03, seed_resolution=0.02)
    with pytest.raises(ValueError, match="viewpoint"):
        LccpConfig(viewpoint=[1.0, 2.0])
    with pytest.raises(ValueError, match="tolerance"):
        EuclideanConfig(tolerance=0.0)
    with pytest.raises(ValueError, match="voxel"):
        EuclideanConfig(tolerance=0.01, voxel=0.02)
