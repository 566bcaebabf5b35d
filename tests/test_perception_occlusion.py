"""One object's parts on both sides of an occluder merge (tcf.perception.occlusion); a gap that shows the
table, or a different colour, keeps two segments apart. A 40 x 60 organized camera-frame image made here."""

from __future__ import annotations

import numpy as np

from tcf.perception.occlusion import merge_occluded

H, W = 40, 60


def scene(occluder: bool, back_colour=(30, 160, 40)):
    """A back face at 1.0 m in columns 5..54, a front box at 0.8 m in columns 25..34 (or the table, at 1.2 m)."""
    v, u = np.mgrid[0:H, 0:W]
    z = np.full((H, W), 1.2)  # table far behind
    ids = np.full((H, W), -1)
    rows = (v >= 10) & (v < 30)
    back = rows & (u >= 5) & (u < 55)
    z[back] = 1.0
    ids[back & (u < 25)] = 0
    ids[back & (u >= 35)] = 1
    rgb = np.full((H, W, 3), 120, np.uint8)
    rgb[back] = back_colour
    if occluder:
        front = rows & (u >= 25) & (u < 35)
        z[front], ids[front], rgb[front] = 0.8, 2, (200, 30, 30)
    else:  # the gap shows the table (not a segment)
        ids[back & (u >= 25) & (u < 35)] = -1
        z[back & (u >= 25) & (u < 35)] = 1.2
    xyz = np.stack([(u - W / 2) * z / 50.0, (v - H / 2) * z / 50.0, z], axis=-1).reshape(-1, 3)
    keep = np.flatnonzero(ids.reshape(-1) >= 0)
    return xyz[keep], rgb.reshape(-1, 3)[keep], ids.reshape(-1)[keep], keep


def test_parts_behind_an_occluder_merge() -> None:
    xyz, rgb, ids, pixels = scene(occluder=True)
    out, merged = merge_occluded(xyz, rgb, ids, pixels, (H, W), max_delta=30.0, max_gap=0.25)
    assert merged == [(0, 1)] or merged == [(1, 0)]
    assert len(np.unique(out)) == 2 and (out[ids == 2] == 2).all()  # the occluder stays itself


def test_a_visible_gap_or_another_colour_keeps_them_apart() -> None:
    xyz, rgb, ids, pixels = scene(occluder=False)
    assert merge_occluded(xyz, rgb, ids, pixels, (H, W), 30.0, 0.25)[1] == []
    xyz, rgb, ids, pixels = scene(occluder=True)
    rgb[ids == 1] = (40, 40, 200)  # the right part is blue: two objects
    assert merge_occluded(xyz, rgb, ids, pixels, (H, W), 30.0, 0.25)[1] == []
    xyz, rgb, ids, pixels = scene(occluder=True)
    assert merge_occluded(xyz, rgb, ids, pixels, (H, W), 30.0, 0.05)[1] == []  # farther apart than max_gap


def test_the_sensor_position_goes_along_with_the_extrinsics() -> None:
    """In world (a camera pose applied, as input.extrinsics does) the merge needs the carried sensor position."""
    from tcf.cloud import PointCloud
    from tcf.pose import Pose

    xyz, rgb, ids, pixels = scene(occluder=True)
    cam_in_world = Pose.from_rpy([0.9, -0.1, 0.7], [-2.2, 0.1, 1.6], "world", "camera")
    cloud = PointCloud(xyz, "camera").transformed(cam_in_world)
    np.testing.assert_allclose(cloud.sensor_position, [0.9, -0.1, 0.7], atol=1e-12)
    merged = merge_occluded(cloud.xyz, rgb, ids, pixels, (H, W), 30.0, 0.25, sensor=cloud.sensor_position)[1]
    assert len(merged) == 1
    assert PointCloud(xyz, "world").sensor_position is None  # unknown: the merge is skipped by perceive
