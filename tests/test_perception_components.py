"""The radius components (m) are exactly those of the graph of all pairs within the radius, labelled as scipy labels it."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from tcf.perception.components import radius_components


def all_pairs_components(points: np.ndarray, radius: float) -> np.ndarray:
    """The reference: every pair within ``radius`` (cKDTree.query_pairs), scipy's components."""
    pairs = cKDTree(points).query_pairs(radius, output_type="ndarray")
    n = len(points)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


@pytest.mark.parametrize("seed", range(40))
def test_radius_components_match_all_pairs(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 2500))
    points = rng.random((n, 3)) * [0.01, 0.05, 0.2, 0.5][seed % 4]
    if seed % 3 == 0:  # repeated points and exact ties at cube borders
        points = np.round(points, 3)
    radius = [0.01, 0.005, 0.02][seed % 3]
    assert np.array_equal(radius_components(points, radius), all_pairs_components(points, radius))


def test_two_surfaces_apart_by_more_than_the_radius_are_two_components() -> None:
    xs = np.arange(0.0, 0.1, 0.002)
    gx, gy = np.meshgrid(xs, xs)
    sheet = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    # a second sheet 1.2 cm to the side (> 1 cm), then one 0.9 cm to the side (<= 1 cm: joined)
    apart = np.vstack([sheet, sheet + [0.1 - 0.002 + 0.012, 0.0, 0.0]])
    labels = radius_components(apart, 0.01)
    assert labels[0] == 0 and set(labels[: len(sheet)]) == {0} and set(labels[len(sheet):]) == {1}
    close = np.vstack([sheet, sheet + [0.1 - 0.002 + 0.009, 0.0, 0.0]])
    assert set(radius_components(close, 0.01)) == {0}


def test_radius_components_rejects_a_radius_that_is_not_positive() -> None:
    with pytest.raises(ValueError, match="radius > 0"):
        radius_components(np.zeros((3, 3)), 0.0)
    assert radius_components(np.zeros((0, 3)), 0.01).shape == (0,)


def test_radius_components_in_blocks_of_cubes(monkeypatch: pytest.MonkeyPatch) -> None:
    """Sparse points (many cubes, many components) give the same labels when the cube lookups run in blocks."""
    import tcf.perception.components as components

    points = np.random.default_rng(5).random((6000, 3)) * [0.5, 0.5, 0.1]
    monkeypatch.setattr(components, "_CUBES_PER_BLOCK", 300)
    assert np.array_equal(radius_components(points, 0.01), all_pairs_components(points, 0.01))
