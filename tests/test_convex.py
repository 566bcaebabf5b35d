"""tcf.convex: validation, padding of degenerate vertex sets, hull triangulation (no engine)."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.errors import TcfError
from tcf.convex import InvalidShapeError, build_hull, pad_degenerate, validate_vertices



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
