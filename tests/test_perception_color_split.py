"""Segments of two colours are cut in two; one-coloured objects are never split (world, m).

The synthetic tests pin the rules of :mod:`tcf.perception.color_split` (shading and texture
keep an object whole, a highlight or a stripe is no object, the parts are spatial); the
rendered test shows what it is for: a box and a cylinder touching at the same height, which
LCCP merges on a simulated Kinect frame, come out as two objects.
"""

from __future__ import annotations

import numpy as np
import pytest

from tcf.errors import ConfigError
from tcf.perception.color_split import chroma, split_by_color
from tcf.perception.config import PerceptionConfig
from tcf.plane import Plane

TABLE = Plane(np.array([0.0, 0.0, 1.0, 0.0]))
YELLOW = (242, 217, 38)
TEAL = (13, 115, 107)


def box_top(x0: float, x1: float, y0: float, y1: float, z: float, step: float = 0.003) -> np.ndarray:
    """Points of a horizontal rectangle (m) at height ``z``."""
    xs, ys = np.arange(x0, x1 + 1e-9, step), np.arange(y0, y1 + 1e-9, step)
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)], axis=1)


def painted(n: int, rgb: tuple[int, int, int], shade: np.ndarray | None = None, noise: float = 0.0,
            seed: int = 0) -> np.ndarray:
    """(n, 3) uint8: ``rgb`` scaled by ``shade`` (per point, lightness) and by brightness noise."""
    rng = np.random.default_rng(seed)
    scale = np.ones(n) if shade is None else shade
    scale = scale * (1.0 + noise * rng.uniform(-1.0, 1.0, n))
    return np.clip(np.asarray(rgb, float)[None, :] * scale[:, None], 0, 255).astype(np.uint8)


def two_touching_boxes() -> tuple[np.ndarray, np.ndarray, int]:
    """A yellow and a teal box top side by side (no gap) as one segment; the yellow rows come first."""
    a = box_top(0.50, 0.57, 0.00, 0.04, 0.068)
    b = box_top(0.50, 0.555, 0.0405, 0.095, 0.068)
    rgb = np.vstack([painted(len(a), YELLOW, noise=0.3, seed=1), painted(len(b), TEAL, noise=0.3, seed=2)])
    return np.vstack([a, b]), rgb, len(a)


def test_two_colours_touching_become_two_segments_along_the_seam() -> None:
    xyz, rgb, n_a = two_touching_boxes()
    ids = np.zeros(len(xyz), int)
    out, splits = split_by_color(xyz, rgb, ids, TABLE, 30.0, seed=0)
    assert splits == [(0, 2)]
    assert len(set(out[:n_a])) == 1 and len(set(out[n_a:])) == 1 and out[0] != out[-1]
    # the same call again: the same labels (seeded k-means)
    again, _ = split_by_color(xyz, rgb, ids, TABLE, 30.0, seed=0)
    assert np.array_equal(out, again)


def test_shading_texture_and_highlights_keep_an_object_whole() -> None:
    top = box_top(0.50, 0.57, 0.00, 0.05, 0.068)
    side = box_top(0.50, 0.57, -0.03, 0.0, 0.034)  # a side face: 0.7 as bright (as in the renders)
    xyz = np.vstack([top, side])
    shade = np.r_[np.ones(len(top)), np.full(len(side), 0.7)]
    rgb = painted(len(xyz), YELLOW, shade, noise=0.3)
    # a saturated white highlight on the top, 2 x 2 cm
    spot = (xyz[:, 0] > 0.52) & (xyz[:, 0] < 0.54) & (xyz[:, 1] > 0.015) & (xyz[:, 1] < 0.035)
    rgb[spot] = 255
    out, splits = split_by_color(xyz, rgb, np.zeros(len(xyz), int), TABLE, 30.0)
    assert splits == [] and np.all(out == 0)


def test_a_coloured_stripe_is_no_object() -> None:
    xyz = box_top(0.50, 0.60, 0.00, 0.05, 0.06)
    rgb = painted(len(xyz), YELLOW)
    stripe = (xyz[:, 1] > 0.02) & (xyz[:, 1] < 0.032)  # a 1.2 cm teal band across the top: a label
    rgb[stripe] = TEAL
    assert split_by_color(xyz, rgb, np.zeros(len(xyz), int), TABLE, 30.0)[1] == []


def test_same_colour_no_colour_and_off_leave_the_segments() -> None:
    xyz, rgb, n_a = two_touching_boxes()
    ids = np.zeros(len(xyz), int)
    same = painted(len(xyz), YELLOW, noise=0.3)
    assert split_by_color(xyz, same, ids, TABLE, 30.0)[1] == []
    assert split_by_color(xyz, None, ids, TABLE, 30.0)[1] == []
    assert split_by_color(xyz, rgb, ids, TABLE, 0.0)[1] == []
    # a colour difference below the threshold (yellow against a golden yellow: 20 in a*b*)
    orange = np.vstack([painted(n_a, YELLOW), painted(len(xyz) - n_a, (242, 180, 30))])
    assert split_by_color(xyz, orange, ids, TABLE, 30.0)[1] == []
    assert split_by_color(xyz, orange, ids, TABLE, 15.0)[1] == [(0, 2)]


def test_three_objects_in_one_segment_and_the_part_budget() -> None:
    a = box_top(0.50, 0.55, 0.00, 0.04, 0.05)
    b = box_top(0.50, 0.55, 0.0405, 0.08, 0.05)
    c = box_top(0.50, 0.55, 0.0805, 0.12, 0.05)
    xyz = np.vstack([a, b, c, box_top(0.70, 0.75, 0.2, 0.25, 0.04)])  # and a separate red segment
    rgb = np.vstack([painted(len(a), YELLOW), painted(len(b), TEAL), painted(len(c), (30, 40, 200)),
                     painted(len(xyz) - len(a) - len(b) - len(c), (200, 30, 30))])
    ids = np.r_[np.zeros(len(a) + len(b) + len(c), int), np.full(len(xyz) - len(a) - len(b) - len(c), 5)]
    out, splits = split_by_color(xyz, rgb, ids, TABLE, 30.0)
    assert splits == [(0, 3)]
    assert [len(set(out[r])) for r in (slice(0, len(a)), slice(len(a), len(a) + len(b)))] == [1, 1]
    assert len(set(out[: len(a) + len(b) + len(c)])) == 3 and set(out[-10:]) == {5}
    assert max(out) == 7  # new segments take ids above the largest
    assert split_by_color(xyz, rgb, ids, TABLE, 30.0, max_parts=2)[1] == [(0, 2)]


def test_a_stacked_box_side_cut_off_the_box_below_rejoins_its_box() -> None:
    """LCCP's small-segment merge gives the visible sides of a stacked box to the box below; the
    colour split cuts them off, and they join the stacked box's top (same colour, far more points)."""
    below = box_top(0.50, 0.545, 0.00, 0.0425, 0.059, step=0.0015)
    below = below[~((below[:, 0] > 0.505) & (below[:, 1] > 0.005))]  # under the upper box: hidden
    front = box_top(0.50, 0.545, 0.0, 0.0, 0.0, step=0.003)[:, :2]  # and its side face towards y < 0
    below = np.vstack([below, np.c_[np.repeat(front, 19, 0), np.tile(np.arange(0.003, 0.058, 0.003), len(front))]])
    side_x = box_top(0.505, 0.5425, 0.005, 0.005, 0.0, step=0.004)[:, :2]  # its two visible side faces
    side_y = box_top(0.505, 0.505, 0.005, 0.0355, 0.0, step=0.004)[:, :2]
    heights = np.arange(0.062, 0.0935, 0.004)
    sides = np.vstack([np.c_[np.repeat(f, len(heights), 0), np.tile(heights, len(f))] for f in (side_x, side_y)])
    top = box_top(0.505, 0.5425, 0.005, 0.0355, 0.0965, step=0.0015)  # its top, seen face-on: dense
    xyz = np.vstack([below, sides, top])
    navy = (26, 31, 102)
    rgb = np.vstack([painted(len(below), (115, 13, 26)), painted(len(sides), navy, np.full(len(sides), 0.7)),
                     painted(len(top), navy)])
    ids = np.r_[np.zeros(len(below) + len(sides), int), np.ones(len(top), int)]
    out, splits = split_by_color(xyz, rgb, ids, TABLE, 30.0)
    assert splits == []  # the red box is whole again, the sides are the navy box's
    red, navy = out[: len(below)], out[len(below):]
    assert len(set(red)) == 1 and set(navy) == {1} and red[0] != 1


def test_chroma_ignores_lightness_and_marks_saturated_and_black() -> None:
    ab, usable = chroma(np.array([YELLOW, [169, 152, 27], [255, 255, 255], [3, 3, 3], [255, 255, 60], TEAL],
                                 np.uint8))
    # the yellow 0.7 as bright (a shaded side face) stays within the default 30 of it, teal is far
    assert np.linalg.norm(ab[0] - ab[1]) < 25.0 and np.linalg.norm(ab[0] - ab[5]) > 60.0
    usable = usable[:5]
    assert usable.tolist() == [True, True, False, False, True]  # a clipped yellow keeps its hue


def test_bad_split_settings_are_config_errors() -> None:
    with pytest.raises(ConfigError, match="split_color_delta"):
        PerceptionConfig(split_color_delta=-1.0)
    with pytest.raises(ConfigError, match="split_color_gap"):
        PerceptionConfig(split_color_gap=0.0)


@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.render
def test_a_box_against_a_cylinder_on_a_kinect_frame_is_two_objects() -> None:
    pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
    pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)
    pytest.importorskip("tcf_segmenters", exc_type=ModuleNotFoundError)
    from tcf.perception import perceive
    from tcf.registry import BuildContext
    from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
    from tcf_kinect.config import KinectConfig
    from tcf_kinect.sensor import create as create_kinect
    from tcf_pybullet.backend import create as create_pybullet
    from tcf_pybullet.config import PybulletConfig
    from tcf_segmenters.config import LccpConfig
    from tcf_segmenters.lccp import LccpSegmenter

    # The default scene's yellow box and teal cylinder (7 cm tall both), touching.
    box = ObjectSpec("box", "box", [0.0735, 0.04, 0.068], [0.50, -0.10, 0.034], [0.0, 0.0, 0.0],
                     color=[0.95, 0.85, 0.15, 1.0])
    cyl = ObjectSpec("cyl", "cylinder", [0.0525, 0.0525, 0.0675], [0.50, -0.10 + 0.02 + 0.02625, 0.03375],
                     [0.0, 0.0, 0.0], color=[0.05, 0.45, 0.42, 1.0])
    robot = create_pybullet(PybulletConfig(), BuildContext())
    try:
        robot.load_scene(SceneSpec("touching", TableSpec(), BinSpec(), [box, cyl]))
        cloud = create_kinect(KinectConfig(), BuildContext(seed=0)).capture(robot).cloud
    finally:
        robot.close()
    lccp = LccpSegmenter(LccpConfig())
    merged = perceive(cloud, lccp, PerceptionConfig(split_color_delta=0.0), seed=0).objects
    assert len(merged) == 1, "LCCP no longer merges this pair: the test needs a harder one"
    objects = perceive(cloud, lccp, PerceptionConfig(), seed=0).objects
    assert len(objects) == 2
    found = sorted(objects, key=lambda o: o.centroid[1])  # the box first (smaller y)
    for model, spec in zip(found, (box, cyl)):
        assert np.linalg.norm(np.asarray(model.centroid[:2]) - np.asarray(spec.position[:2])) < 0.015
    assert sorted(round(float(o.box_dims[1]), 2) for o in found) == pytest.approx([0.04, 0.05], abs=0.011)
