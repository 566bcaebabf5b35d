"""Pushing directions from the top's outline (perception.directions_from_outline) against PCA."""

from __future__ import annotations

import numpy as np
import pytest

from tcf.perception.config import PerceptionConfig
from tcf.perception.modelling import model_object, pushing_directions
from tcf.plane import Plane

TABLE = Plane(np.array([0.0, 0.0, 1.0, 0.0]))


def top(length: float, width: float, yaw: float, step: float = 0.002, noise: float = 0.0, seed: int = 0) -> np.ndarray:
    """The top face (z = 5 cm) of a box ``length`` x ``width`` (m) turned by ``yaw`` (rad), sampled on a grid."""
    g = np.mgrid[-length / 2:length / 2 + 1e-9:step, -width / 2:width / 2 + 1e-9:step].reshape(2, -1).T
    c, s = np.cos(yaw), np.sin(yaw)
    xy = g @ np.array([[c, s], [-s, c]]) + np.random.default_rng(seed).normal(0, noise, g.shape)
    return np.column_stack([xy + [0.5, 0.0], np.full(len(xy), 0.05)])


def angle_to(d: np.ndarray, yaw: float) -> float:
    """Unsigned angle (rad) between the line along ``d`` and the line at ``yaw`` (mod pi)."""
    a = (np.arctan2(d[1], d[0]) - yaw) % np.pi
    return float(min(a, np.pi - a))


@pytest.mark.parametrize("yaw", [0.0, 0.3, 0.7, -0.5])
def test_a_square_tops_directions_follow_its_sides(yaw: float) -> None:
    d = pushing_directions(top(0.05, 0.05, yaw, noise=0.001), TABLE, outline=True)
    side = min(angle_to(d[0], yaw), angle_to(d[0], yaw + np.pi / 2))
    assert side < np.radians(3)
    assert abs(d[0] @ d[2]) < 1e-9 and np.allclose(d[1], -d[0]) and np.allclose(d[3], -d[2])


def test_a_rectangles_outline_and_pca_agree_and_the_sign_rule_holds() -> None:
    pts = top(0.12, 0.04, 0.4, noise=0.001)
    outline, pca = pushing_directions(pts, TABLE, outline=True), pushing_directions(pts, TABLE)
    assert angle_to(outline[0], 0.4) < np.radians(2) and np.allclose(outline, pca, atol=0.03)
    assert outline[0][0] > 0  # dir1 along +x (the axis it is closer to), as PCA's
    assert np.cross(TABLE.normal, outline[0]) @ outline[2] > 0


def test_the_grasp_width_of_a_square_block_is_its_side() -> None:
    # What the rule is for: PCA's arbitrary axis of a 5 cm square can be near its diagonal (7 cm).
    pts = top(0.05, 0.05, 0.25, noise=0.001)
    solid = np.vstack([pts, pts * [1, 1, 0]])
    model = model_object(solid, TABLE, "o0", PerceptionConfig(refine_top=False))
    assert model.box_dims[:2] == pytest.approx([0.05, 0.05], abs=0.007)  # 1 mm noise widens the extremes
    thesis = model_object(solid, TABLE, "o0", PerceptionConfig(refine_top=False, directions_from_outline=False))
    assert thesis.box_dims[0] >= model.box_dims[0] - 1e-9
