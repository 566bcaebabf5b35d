"""Perception on synthetic clouds: table plane, normal orientation, prism, errors, pipeline, determinism.

Scenes are built with numpy in ``world`` (z up, metres): a noisy table top and boxes sampled
on their surfaces. The helpers here (:func:`table_points`, :func:`box_points`,
:class:`DbscanSegmenter`) are imported by the other ``test_perception_*`` files.
"""

from __future__ import annotations

import hashlib
import logging

import numpy as np
import pytest

from tcf.cloud import PointCloud
from tcf.errors import TcfError
from tcf.perception import (
    CloudUnitsError,
    EmptyCloudError,
    NoPlaneError,
    NoValidPointsError,
    PerceptionConfig,
    SegmenterOutputError,
    extract_tabletop,
    perceive,
    statistical_outlier_mask,
)
from tcf.perception.geometry import plane_basis, ransac_plane
from tcf.plane import Plane
from tcf.pose import Pose


# --------------------------------------------------------------------------- scene helpers


class DbscanSegmenter:
    """A minimal :class:`tcf.interfaces.segmenter.Segmenter`: open3d DBSCAN (eps m, min points)."""

    def __init__(self, eps: float = 0.01, min_points: int = 10) -> None:
        self.eps, self.min_points = eps, min_points

    def segment(self, cloud: PointCloud, table: Plane) -> np.ndarray:
        import open3d as o3d

        pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(cloud.xyz))
        return np.asarray(pc.cluster_dbscan(self.eps, self.min_points), dtype=np.int32)


def table_points(
    rng: np.random.Generator,
    x: tuple[float, float] = (0.3, 1.0),
    y: tuple[float, float] = (-0.4, 0.4),
    z: float = 0.0,
    spacing: float = 0.004,
    noise: float = 0.001,
    footprints: list[tuple[list[float], list[float], float]] = (),
) -> np.ndarray:
    """(N, 3) a horizontal table top on a grid with Gaussian z noise; points under the given
    box footprints (centre xy, size lwh, yaw) are left out, as a sensor would not see them."""
    gx, gy = np.meshgrid(np.arange(x[0], x[1], spacing), np.arange(y[0], y[1], spacing), indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)])
    keep = np.ones(len(pts), bool)
    for centre, size, yaw in footprints:
        c, s = np.cos(yaw), np.sin(yaw)
        d = pts[:, :2] - centre
        a, b = d @ [c, s], d @ [-s, c]
        keep &= ~((np.abs(a) < size[0] / 2) & (np.abs(b) < size[1] / 2))
    pts = pts[keep]
    pts[:, 2] += rng.normal(0.0, noise, len(pts))
    return pts


def box_points(
    rng: np.random.Generator,
    centre: list[float],
    size: list[float],
    yaw: float = 0.0,
    base: float = 0.0,
    spacing: float = 0.003,
    noise: float = 0.0005,
    sides: bool = True,
) -> np.ndarray:
    """(N, 3) points on a box standing on z = ``base``: the top face, and the four sides when
    ``sides``; ``size`` = (length along the yawed x, width, height), Gaussian noise (m)."""
    length, width, height = size
    a, b = np.meshgrid(
        np.arange(-length / 2, length / 2 + 1e-9, spacing), np.arange(-width / 2, width / 2 + 1e-9, spacing)
    )
    faces = [np.column_stack([a.ravel(), b.ravel(), np.full(a.size, height)])]
    if sides:
        for half, other, axis in ((length / 2, width, 0), (width / 2, length, 1)):
            t, h = np.meshgrid(np.arange(-other / 2, other / 2 + 1e-9, spacing), np.arange(0.0, height, spacing))
            for sign in (-1.0, 1.0):
                face = np.zeros((t.size, 3))
                face[:, axis] = sign * half
                face[:, 1 - axis] = t.ravel()
                face[:, 2] = h.ravel()
                faces.append(face)
    local = np.vstack(faces)
    c, s = np.cos(yaw), np.sin(yaw)
    world = local @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    world += [centre[0], centre[1], base]
    return world + rng.normal(0.0, noise, world.shape)


BOXES = [  # (centre xy, size lwh, yaw): three separated boxes on the default table
    ([0.5, 0.0], [0.12, 0.05, 0.06], 0.4),
    ([0.75, 0.2], [0.05, 0.05, 0.04], 0.0),
    ([0.7, -0.2], [0.08, 0.04, 0.10], 1.2),
]


def scene(seed: int = 0, boxes=BOXES, **table_kw) -> tuple[np.ndarray, np.ndarray]:
    """A table with boxes: (N, 3) points in world and (N,) truth ids (0 table, k box k-1)."""
    rng = np.random.default_rng(seed)
    parts = [table_points(rng, footprints=list(boxes), **table_kw)]
    parts += [box_points(rng, c, s, yaw) for c, s, yaw in boxes]
    truth = np.concatenate([np.full(len(p), k, np.int32) for k, p in enumerate(parts)])
    return np.vstack(parts), truth


def tilted_table(
    rng: np.random.Generator, coefficients: np.ndarray, n: int = 30000, noise: float = 0.001
) -> np.ndarray:
    """(n, 3) points of a 0.8 m square patch of the plane ``coefficients`` (unit normal), noisy."""
    normal, d = coefficients[:3], coefficients[3]
    u, v = plane_basis(normal)
    origin = -d * normal + 0.6 * u  # a point of the plane
    ab = rng.uniform(-0.4, 0.4, size=(n, 2))
    return origin + ab @ np.stack([u, v]) + np.outer(rng.normal(0.0, noise, n), normal)


# --------------------------------------------------------------------------- table plane


def test_plane_coefficients_recovered() -> None:
    rng = np.random.default_rng(1)
    n = np.array([0.05, -0.03, 1.0])
    true = np.append(n / np.linalg.norm(n), -0.73)
    pts = np.vstack([tilted_table(rng, true), rng.uniform([0.3, -0.4, 0.75], [1.0, 0.4, 1.2], (3000, 3))])
    top = extract_tabletop(pts, seed=0)
    assert np.allclose(top.plane.coefficients, true, atol=1e-3)
    assert top.plane.frame == "world"
    # every inlier point is table; the uniform clutter well above it is not
    assert top.table_mask[:30000].mean() > 0.99
    assert not top.table_mask[30000:][np.abs(top.plane.signed_distance(pts[30000:])) > 0.02].any()


@pytest.mark.parametrize("flip", [False, True], ids=["as-is", "reversed-order"])
def test_normal_points_up_in_world(flip: bool) -> None:
    pts, _ = scene()
    if flip:
        pts = pts[::-1].copy()
    for seed in range(3):
        plane = extract_tabletop(pts, seed=seed).plane
        assert plane.normal[2] > 0.999
        assert abs(plane.offset) < 0.002  # table at z = 0


def test_normal_points_to_the_sensor_in_a_camera_frame() -> None:
    pts, _ = scene()
    world_T_cam = Pose.look_at([1.2, 0.3, 0.8], [0.6, 0.0, 0.0], [-1.0, 0.0, 0.0], frame="world", child="camera")
    cam_pts = PointCloud(pts, "world").transformed(world_T_cam.inverse()).xyz
    top = extract_tabletop(cam_pts, seed=0, frame="camera")
    assert top.plane.frame == "camera"
    assert top.plane.offset > 0  # the sensor (the origin) is on the positive side
    # the camera-frame normal is world +z seen from the camera
    z_in_cam = world_T_cam.inverse().matrix[:3, :3] @ [0.0, 0.0, 1.0]
    assert top.plane.normal @ z_in_cam > 0.999
    assert abs(top.plane.offset - 0.8) < 0.003  # the camera is 0.8 m above the table
    # a camera *below* a glass table: still towards the sensor, so now pointing down in world
    below = Pose.look_at([0.6, 0.0, -0.5], [0.6, 0.0, 0.0], [1.0, 0.0, 0.0], frame="world", child="camera")
    plane = extract_tabletop(PointCloud(pts).transformed(below.inverse()).xyz, frame="camera").plane
    assert plane.offset > 0 and plane.normal @ (below.inverse().matrix[:3, :3] @ [0, 0, 1.0]) < -0.999


def test_explicit_up_overrides_the_frame_rule() -> None:
    pts, _ = scene()
    plane = extract_tabletop(pts, frame="world", up=np.array([0.0, 0.0, -1.0])).plane
    assert plane.normal[2] < -0.999


def test_robot_base_at_table_height_does_not_widen_the_hull() -> None:
    """Inliers far from the table (a robot base at z = 0 off the table's edge) are not table."""
    rng = np.random.default_rng(3)
    pts, _ = scene()
    base = np.column_stack([rng.uniform(0.0, 0.08, 800), rng.uniform(-0.08, 0.08, 800), rng.normal(0, 0.001, 800)])
    arm = np.column_stack([rng.uniform(0.0, 0.08, 800), rng.uniform(-0.08, 0.08, 800), rng.uniform(0.02, 0.3, 800)])
    all_pts = np.vstack([pts, base, arm])
    top = extract_tabletop(all_pts)
    n = len(pts)
    assert not top.table_mask[n : n + 800].any()
    assert not top.object_mask[n:].any()
    assert top.hull_2d[:, 0].min() > top.to_plane_2d(np.array([[0.29, 0.0, 0.0]]))[0, 0]


# --------------------------------------------------------------------------- prism


def test_prism_height_band_and_hull() -> None:
    rng = np.random.default_rng(4)
    table = table_points(rng, noise=0.0)
    probes = np.array(
        [
            [0.6, 0.0, 0.001],  # 0: below min_height
            [0.6, 0.05, 0.002],  # 1: below min_height
            [0.6, 0.10, 0.003],  # 2: in the band, inside
            [0.6, 0.15, 0.05],  # 3: in the band, inside
            [1.05, 0.0, 0.05],  # 4: in the band, outside the hull (beyond the far edge)
            [0.6, -0.45, 0.05],  # 5: outside the hull (beyond the side)
            [0.6, 0.2, 2.5],  # 6: above max_height
            [0.6, 0.25, -0.05],  # 7: below the table
        ]
    )
    pts = np.vstack([table, probes])
    cfg = PerceptionConfig(prism_excludes_table=False)  # the band alone decides
    top = extract_tabletop(pts, cfg)
    got = top.object_mask[len(table) :]
    assert got.tolist() == [False, False, True, True, False, False, False, False]
    assert not (top.table_mask & top.object_mask).any()
    # default: the band starts above the 1 cm inlier band, those points are table
    top = extract_tabletop(pts)
    assert top.object_mask[len(table) :].tolist() == [False, False, False, True, False, False, False, False]
    assert top.table_mask[len(table) : len(table) + 3].all()


def test_hull_is_the_table_outline() -> None:
    pts, _ = scene()
    top = extract_tabletop(pts)
    hull = top.hull_3d
    assert np.allclose(top.plane.signed_distance(hull), 0.0, atol=1e-9)
    # the table spans x 0.3..1.0, y -0.4..0.4 (grid up to one spacing short of the far edges)
    assert np.allclose([hull[:, 0].min(), hull[:, 0].max()], [0.3, 0.996], atol=0.005)
    assert np.allclose([hull[:, 1].min(), hull[:, 1].max()], [-0.4, 0.396], atol=0.005)
    assert top.contains(np.array([[0.6, 0.0, 0.3], [1.2, 0.0, 0.0]])).tolist() == [True, False]
    # counter-clockwise in the plane basis: positive area
    x, y = top.hull_2d[:, 0], top.hull_2d[:, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0.5


def test_table_surrounded_by_objects_is_still_table() -> None:
    """A table patch boxed in by objects is a separate grid component, but inside the hull."""
    rng = np.random.default_rng(5)
    table = table_points(rng)
    ring = [([0.65, y], [0.3, 0.03, 0.05], 0.0) for y in (-0.15, 0.15)]
    ring += [([x, 0.0], [0.03, 0.33, 0.05], 0.0) for x in (0.5, 0.8)]
    pts = np.vstack([table_points(rng, footprints=ring)] + [box_points(rng, c, s, yaw) for c, s, yaw in ring])
    inner = (np.abs(pts[:, 0] - 0.65) < 0.12) & (np.abs(pts[:, 1]) < 0.12) & (pts[:, 2] < 0.005)
    assert inner.sum() > 1000 and len(table)
    top = extract_tabletop(pts)
    assert top.table_mask[inner].all()


# --------------------------------------------------------------------------- invalid points and errors


def test_nan_and_inf_points_keep_their_index_and_get_minus_one() -> None:
    pts, _ = scene()
    bad = [0, 7, 1000, len(pts) - 1]
    pts = pts.copy()
    pts[0] = np.nan
    pts[7, 1] = np.inf
    pts[1000, 2] = -np.inf
    pts[-1] = [np.nan, 0.0, np.inf]
    result = perceive(PointCloud(pts), DbscanSegmenter(), seed=0)
    assert result.labels.shape == (len(pts),) and result.labels.dtype == np.int32
    assert (result.labels[bad] == -1).all()
    assert not result.tabletop.finite_mask[bad].any()
    assert not result.tabletop.table_mask[bad].any() and not result.tabletop.object_mask[bad].any()
    assert len(result.objects) == 3


def test_organized_cloud_labels_match_pixels() -> None:
    pts, truth = scene()
    n = 240 * 200
    grid = np.full((n, 3), np.nan)
    slots = np.random.default_rng(0).choice(n, len(pts), replace=False)
    grid[slots] = pts
    result = perceive(PointCloud(grid, shape=(240, 200)), DbscanSegmenter(), seed=0)
    assert (result.labels[np.setdiff1d(np.arange(n), slots)] == -1).all()
    assert (result.labels[slots][truth == 0] == 0).mean() > 0.95


def test_empty_cloud_raises() -> None:
    with pytest.raises(EmptyCloudError, match="empty"):
        extract_tabletop(np.zeros((0, 3)))
    with pytest.raises(EmptyCloudError):
        perceive(PointCloud(np.zeros((0, 3))), DbscanSegmenter())


def test_all_nan_cloud_raises() -> None:
    with pytest.raises(NoValidPointsError, match=r"all 300 points .* NaN") as info:
        extract_tabletop(np.full((300, 3), np.nan))
    assert isinstance(info.value, EmptyCloudError) and isinstance(info.value, TcfError)
    assert info.value.fix


def test_no_plane_raises() -> None:
    rng = np.random.default_rng(6)
    cube = rng.uniform(0.0, 1.0, size=(20000, 3))
    with pytest.raises(NoPlaneError, match=r"no table plane.*at least 2000") as info:
        extract_tabletop(cube, seed=0)
    assert "min_plane_fraction" in info.value.fix
    with pytest.raises(NoPlaneError):
        extract_tabletop(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))


def test_too_few_plane_points_raises() -> None:
    rng = np.random.default_rng(7)
    tiny = table_points(rng, x=(0.5, 0.53), y=(0.0, 0.03))  # 64 points < min_plane_points
    with pytest.raises(NoPlaneError, match="at least 100"):
        extract_tabletop(tiny)


def test_millimetre_cloud_raises() -> None:
    pts, _ = scene()
    with pytest.raises(CloudUnitsError, match="millimetres") as info:
        extract_tabletop(pts * 1000.0)
    assert "0.001" in info.value.fix
    # a camera-frame cloud in mm whose spread check is disabled: the plane offset gives it away
    cam = pts * 1000.0 + [0.0, 0.0, 900.0]
    with pytest.raises(CloudUnitsError, match="from the frame origin.*millimetres") as info:
        extract_tabletop(
            cam, PerceptionConfig(millimetre_spread=1e9, plane_threshold=10.0, plane_downsample=5.0), frame="camera"
        )
    assert "0.001" in info.value.one_line()


def test_bad_segmenter_output_raises() -> None:
    class Broken:
        def segment(self, cloud: PointCloud, table: Plane) -> np.ndarray:
            return np.zeros(len(cloud) + 1, np.int32)

    pts, _ = scene()
    with pytest.raises(SegmenterOutputError, match="Broken returned ids of shape"):
        perceive(PointCloud(pts), Broken())


# --------------------------------------------------------------------------- filter


def test_statistical_outlier_mask_drops_isolated_and_invalid_points() -> None:
    rng = np.random.default_rng(8)
    grid = box_points(rng, [0.5, 0.0], [0.1, 0.1, 0.05], noise=0.0)
    pts = np.vstack([grid, [[0.5, 0.0, 0.5], [0.9, 0.3, 0.2]], [[np.nan, 0, 0], [0, np.inf, 0]]])
    keep = statistical_outlier_mask(pts, mean_k=10, std_ratio=1.0)
    assert keep.shape == (len(pts),)
    assert not keep[-4:].any()  # two outliers, two non-finite rows
    assert keep[: len(grid)].mean() > 0.8
    # fewer points than neighbours: nothing to estimate, every finite point kept
    assert statistical_outlier_mask(pts[-6:], mean_k=10).tolist() == [True] * 4 + [False] * 2
    assert statistical_outlier_mask(np.zeros((0, 3))).shape == (0,)


# --------------------------------------------------------------------------- pipeline


def test_perceive_labels_objects_and_table() -> None:
    pts, truth = scene()
    result = perceive(PointCloud(pts), DbscanSegmenter(), PerceptionConfig(), seed=0)
    assert [o.name for o in result.objects] == ["o0", "o1", "o2"]
    assert set(np.unique(result.labels)) <= {-1, 0, 1, 2, 3}
    assert (result.labels[truth == 0] == 0).mean() > 0.99
    above = pts[:, 2] > 0.015  # the bottom 1 cm of a box is in the table's inlier band
    for k in (1, 2, 3):
        got = result.labels[truth == k]
        label = np.bincount(got[got > 0]).argmax()
        obj = result.objects[label - 1]
        # each box is one object; the outlier filter (std_ratio 1) drops some edge points
        assert (result.labels[(truth == k) & above] == label).mean() > 0.85
        assert not np.isin(got, [lab for lab in (1, 2, 3) if lab != label]).any()
        assert len(obj.points) == (result.labels == label).sum()
    assert set(result.timings) >= {"tabletop", "filter", "segment", "model", "total"}
    # the process CPU seconds of the same stages and tabletop steps, each within the call's total
    assert set(result.cpu_timings) == set(result.timings)
    assert set(result.tabletop.cpu_timings) == set(result.tabletop.timings)
    assert all(0.0 <= v <= result.cpu_timings["total"] for v in result.cpu_timings.values())
    assert result.cpu_timings["total"] > 0.0
    summary = result.to_dict()
    assert summary["num_objects"] == 3 and summary["plane"]["frame"] == "world"


def test_bare_table_gives_no_objects() -> None:
    rng = np.random.default_rng(9)
    result = perceive(PointCloud(table_points(rng)), DbscanSegmenter(), seed=0)
    assert result.objects == []
    assert (result.labels == 0).mean() > 0.99
    assert result.timings["segment"] >= 0.0


def test_small_segments_are_dropped() -> None:
    rng = np.random.default_rng(10)
    pts, _ = scene()
    crumb = box_points(rng, [0.9, 0.3], [0.01, 0.01, 0.02], noise=0.0)  # ~40 points < min_object_points
    result = perceive(PointCloud(np.vstack([pts, crumb])), DbscanSegmenter(), seed=0)
    assert len(result.objects) == 3
    assert (result.labels[len(pts) :] <= 0).all()  # the crumb's bottom is table, the rest unassigned


def test_huge_prism_is_downsampled_with_a_notice(caplog: pytest.LogCaptureFixture) -> None:
    pts, truth = scene()
    cfg = PerceptionConfig(max_points=2000, max_points_voxel=0.006)
    with caplog.at_level(logging.INFO, logger="tcf.perception"):
        result = perceive(PointCloud(pts), DbscanSegmenter(eps=0.015), cfg, seed=0)
    assert "max_points" in caplog.text and "voxel-downsampled" in caplog.text
    assert "downsample" in result.timings
    assert len(result.segment_indices) <= 2000
    assert len(result.objects) == 3
    # every box point still has a label, inherited from its voxel's representative
    representatives = int((result.labels[result.segment_indices] > 0).sum())
    assert (result.labels > 0).sum() > 2 * representatives  # 6365 points in 1910 voxels
    above = pts[:, 2] > 0.015
    for k in (1, 2, 3):
        assert (result.labels[(truth == k) & above] > 0).mean() > 0.6


# --------------------------------------------------------------------------- determinism


def _digest(result) -> str:
    h = hashlib.sha256(result.labels.tobytes())
    h.update(result.plane.coefficients.tobytes())
    for o in result.objects:
        for arr in (o.points, o.top_points, o.hull_vertices, o.directions, o.box_dims):
            h.update(np.ascontiguousarray(arr).tobytes())
    return h.hexdigest()


def test_same_seed_same_result() -> None:
    pts, _ = scene(seed=11)
    digests = {_digest(perceive(PointCloud(pts), DbscanSegmenter(), seed=3)) for _ in range(4)}
    assert len(digests) == 1


def test_ransac_plane_is_deterministic_and_seeded() -> None:
    rng = np.random.default_rng(12)
    pts = np.vstack([tilted_table(rng, np.array([0.0, 0.0, 1.0, -0.2]), n=5000), rng.uniform(0, 1, (5000, 3))])
    a = ransac_plane(pts, 0.01, 1000, 3, seed=5)
    b = ransac_plane(pts, 0.01, 1000, 3, seed=5)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert abs(abs(a[0][2]) - 1.0) < 1e-3 and a[1][:5000].mean() > 0.99
    four = ransac_plane(pts, 0.01, 200, 4, seed=5)  # least-squares hypotheses from 4 points
    assert abs(abs(four[0][2]) - 1.0) < 1e-3
