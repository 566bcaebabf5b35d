"""Unit tests of tcf.evaluation: places, object matching, segmentation IoU, the episode metrics.

A stand-in robot (the default table and bin of :mod:`tcf.scenes.spec`, true poses given by
the test) replaces a backend: the functions only read ``robot.scene`` and
``robot.object_poses()``. Default scene (``world``, m): table top z = 0 over x 0.25..1.05,
y -0.5..0.5; bin centred at (0.15, -0.55), 0.20 x 0.30 x 0.15 deep, rim at z = 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest

from tcf.cloud import PointCloud
from tcf.evaluation import (
    METRICS,
    SUBSYSTEMS,
    EpisodeSummary,
    classify,
    in_bin,
    in_bin_footprint,
    match_object,
    object_ious,
    on_table,
    tabletop_from_capture,
)
from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec


@dataclass
class FakeRobot:
    """The part of a RobotBackend the evaluation reads: the scene and the true object poses."""

    objects: list[ObjectSpec]
    poses: dict[str, Pose] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.scene = SceneSpec("test", TableSpec(), BinSpec(), self.objects)

    def object_poses(self) -> dict[str, Pose]:
        return dict(self.poses)


def _at(x: float, y: float, z: float, yaw: float = 0.0) -> Pose:
    return Pose.from_rpy([x, y, z], [0.0, 0.0, yaw], "world")


def _box(name: str, size: tuple[float, float, float] = (0.05, 0.05, 0.05)) -> ObjectSpec:
    return ObjectSpec(name=name, size=list(size))


# --- places ------------------------------------------------------------------------------------
@pytest.mark.parametrize(("point", "expected"), [
    ((0.15, -0.55, -0.10), True),  # inside the bin
    ((0.15, -0.55, 0.10), True),  # on a pile above the rim
    ((0.15, -0.55, 0.25), False),  # more than 20 cm above the rim
    ((0.15, -0.55, -0.18), False),  # below the bin's bottom (-0.15) by more than 2 cm
    ((0.30, -0.55, -0.10), False),  # beside it in x (the bin ends at x = 0.25)
    ((0.15, -0.30, -0.10), False),  # beside it in y (the bin ends at y = -0.40)
], ids=["inside", "on_pile", "too_high", "below", "beside_x", "beside_y"])
def test_in_bin(point: tuple[float, float, float], expected: bool) -> None:
    assert in_bin(FakeRobot([]), np.array(point)) is expected


@pytest.mark.parametrize(("point", "expected"), [
    ((0.65, 0.0, 0.025), True),
    ((1.05, 0.5, 0.01), True),  # on the outline's corner
    ((1.06, 0.0, 0.025), False),  # beyond the far edge
    ((0.65, 0.0, -0.01), False),  # below the top (fell, or in the bin under the rim)
], ids=["centre", "corner", "off_edge", "below_top"])
def test_on_table(point: tuple[float, float, float], expected: bool) -> None:
    assert on_table(FakeRobot([]), np.array(point)) is expected


def test_classify_table_bin_lost_and_removed() -> None:
    robot = FakeRobot([_box("a"), _box("b"), _box("c"), _box("gone")], {
        "a": _at(0.6, 0.1, 0.025),
        "b": _at(0.15, -0.55, -0.12),
        "c": _at(1.3, 0.0, -0.7),  # on the floor
        # "gone": removed by the backend (fell below the table)
    })
    assert classify(robot) == {"a": "table", "b": "bin", "c": "lost", "gone": "lost"}


def test_classify_ignores_poses_of_non_scene_bodies() -> None:
    robot = FakeRobot([_box("a")], {"a": _at(0.6, 0.0, 0.025), "extra": _at(0.15, -0.55, -0.1)})
    assert classify(robot) == {"a": "table"}


def test_in_bin_footprint_point_and_array() -> None:
    robot = FakeRobot([])
    assert in_bin_footprint(robot, np.array([0.15, -0.55, 0.0])) is True
    assert in_bin_footprint(robot, np.array([0.15, -0.55, 3.0])) is True  # heights do not count
    assert in_bin_footprint(robot, np.array([0.26, -0.55, 0.0])) is True  # within the 2 cm margin
    assert in_bin_footprint(robot, np.array([0.26, -0.55, 0.0]), margin=0.0) is False
    assert in_bin_footprint(robot, np.array([0.65, 0.0, 0.0])) is False
    points = np.array([[0.15, -0.55, 0.0], [0.65, 0.0, 0.0], [0.15, -0.41, 0.02]])
    inside = in_bin_footprint(robot, points)
    assert isinstance(inside, np.ndarray) and inside.dtype == bool
    assert inside.tolist() == [True, False, True]


# --- object matching ---------------------------------------------------------------------------
def test_match_object_tells_a_stacked_box_from_the_one_below() -> None:
    robot = FakeRobot([_box("base"), _box("top")], {"base": _at(0.5, 0.0, 0.025), "top": _at(0.5, 0.0, 0.075)})
    assert match_object(robot, np.array([0.5, 0.0, 0.09])) == "top"
    assert match_object(robot, np.array([0.5, 0.0, 0.04])) == "base"


def test_match_object_uses_the_true_orientation() -> None:
    # A 20 x 4 cm box turned by 90 degrees: long along y. A point 8 cm off its centre in y is
    # inside it, though nearer (by centre distance) to a neighbour 7 cm away in x.
    robot = FakeRobot([_box("long", (0.20, 0.04, 0.05)), _box("cube")],
                      {"long": _at(0.5, 0.0, 0.025, yaw=np.pi / 2), "cube": _at(0.57, 0.08, 0.025)})
    assert match_object(robot, np.array([0.5, 0.08, 0.02])) == "long"


def test_match_object_nearest_within_15_cm_else_none() -> None:
    robot = FakeRobot([_box("a"), _box("b")], {"a": _at(0.5, 0.0, 0.025), "b": _at(0.8, 0.0, 0.025)})
    assert match_object(robot, np.array([0.6, 0.0, 0.025])) == "a"  # 7.5 cm outside a, 17.5 cm outside b
    assert match_object(robot, np.array([0.65, 0.3, 0.025])) is None  # > 15 cm from both


def test_match_object_skips_objects_off_the_table() -> None:
    robot = FakeRobot([_box("in_bin"), _box("on_table")],
                      {"in_bin": _at(0.15, -0.55, -0.1), "on_table": _at(0.4, -0.3, 0.025)})
    assert match_object(robot, np.array([0.15, -0.55, -0.1])) is None  # inside the binned box: not a candidate
    assert match_object(robot, np.array([0.4, -0.3, 0.02])) == "on_table"


def _cube_obj(path, edge: float) -> str:
    """An .obj cube of ``edge`` metres centred on the origin (its file units are metres)."""
    h = edge / 2
    corners = [(x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
    faces = ["1 2 4 3", "5 7 8 6", "1 5 6 2", "3 4 8 7", "1 3 7 5", "2 6 8 4"]
    path.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners) + "".join(f"f {f}\n" for f in faces))
    return str(path)


def test_match_object_uses_a_meshs_extents_not_its_scale(tmp_path) -> None:
    # A mesh's `size` is its scale (1, 1, 1): read as box edges it would make a 1 m box that
    # holds every point, and every grasp would be credited to the first mesh on the table.
    mesh = _cube_obj(tmp_path / "cube.obj", 0.05)
    objects = [ObjectSpec(name=n, shape="mesh", mesh=mesh, size=[1.0, 1.0, 1.0]) for n in ("first", "second")]
    robot = FakeRobot(objects, {"first": _at(0.5, 0.0, 0.025), "second": _at(0.62, 0.0, 0.025)})
    assert match_object(robot, np.array([0.62, 0.0, 0.04])) == "second"
    assert match_object(robot, np.array([0.5, 0.0, 0.04])) == "first"
    scaled = [ObjectSpec(name="big", shape="mesh", mesh=mesh, size=[2.0, 2.0, 2.0]), _box("cube")]
    robot = FakeRobot(scaled, {"big": _at(0.5, 0.0, 0.05), "cube": _at(0.6, 0.0, 0.025)})
    assert match_object(robot, np.array([0.545, 0.0, 0.02])) == "big"  # inside the 10 cm scaled cube


# --- segmentation IoU --------------------------------------------------------------------------
def test_object_ious_perfect_segmentation() -> None:
    truth = np.array([0] * 40 + [1] * 40)
    labels = np.array([7] * 40 + [3] * 40)  # any segment ids
    scores = object_ious(labels, truth)
    assert [(s.object_id, s.points, s.segment, s.iou) for s in scores] == [(0, 40, 7, 1.0), (1, 40, 3, 1.0)]


def test_object_ious_under_segmentation_costs_both_objects() -> None:
    truth = np.array([0] * 40 + [1] * 60)
    labels = np.zeros(100, int)  # one segment over both
    scores = object_ious(labels, truth)
    assert [s.segment for s in scores] == [0, 0]
    assert [s.iou for s in scores] == pytest.approx([0.4, 0.6])


def test_object_ious_unassigned_points_never_match_and_count_as_missed() -> None:
    truth = np.array([0] * 50 + [1] * 50 + [-1] * 10)
    labels = np.array([-1] * 50 + [2] * 25 + [-1] * 25 + [2] * 10)  # object 0 unassigned; half of 1 + 10 background
    scores = {s.object_id: s for s in object_ious(labels, truth)}
    assert (scores[0].segment, scores[0].iou) == (-1, 0.0)
    assert scores[1].segment == 2 and scores[1].iou == pytest.approx(25 / (50 + 35 - 25))


def test_object_ious_skips_objects_with_too_few_points() -> None:
    truth = np.array([0] * 29 + [1] * 30)
    labels = np.zeros(59, int)
    assert [s.object_id for s in object_ious(labels, truth)] == [1]
    assert [s.object_id for s in object_ious(labels, truth, min_points=1)] == [0, 1]


def test_tabletop_from_capture_keeps_finite_object_points() -> None:
    # A 2 x 3 organized capture: bodies 1 = table, 5 = "cup", 9 = "box", 4 = robot; one NaN point.
    xyz = np.arange(18, dtype=float).reshape(6, 3)
    xyz[2] = np.nan
    cloud = PointCloud(xyz, "world", rgb=np.full((6, 3), 100, np.uint8), shape=(2, 3))

    @dataclass
    class Truth:
        segmentation: np.ndarray
        body_names: dict[int, str]

    @dataclass
    class Capture:
        cloud: PointCloud
        truth: Truth

    truth = Truth(np.array([[1, 5, 5], [9, 4, 9]]), {1: "table", 4: "robot", 5: "cup", 9: "box"})
    top = tabletop_from_capture(Capture(cloud, truth))
    assert top.names == ["box", "cup"]
    assert top.pixels.tolist() == [1, 3, 5]  # pixel 2 (a cup pixel) has no depth
    assert top.truth.tolist() == [1, 0, 0]
    np.testing.assert_array_equal(top.cloud.xyz, xyz[[1, 3, 5]])


# --- episode metrics ---------------------------------------------------------------------------
def test_metrics_keys_are_METRICS_in_order() -> None:
    assert tuple(EpisodeSummary().metrics()) == METRICS


def test_metrics_of_an_episode() -> None:
    s = EpisodeSummary(objects_initial=4, objects_removed=3, objects_lost=["o2"], out_of_reach=1,
                       actions={"grasp": 4, "push": 2}, grasps_in_bin=3, backtracks=5, replans=2)
    assert s.metrics() == {
        "completion": False, "objects_removed": 3, "actions": 6, "grasps": 4, "pushes": 2,
        "grasp_success_rate": 0.75, "action_efficiency": 0.5, "backtracks": 5, "replans": 2, "objects_lost": 2,
    }
    s.objects_removed = 4
    assert s.metrics()["completion"] is True


def test_metrics_without_objects_or_actions() -> None:
    m = EpisodeSummary().metrics()
    assert m["completion"] is False  # an empty scene is not a completed episode
    assert m["grasp_success_rate"] is None and m["action_efficiency"] is None


def test_to_dict_rounds_times_and_adds_metrics() -> None:
    s = EpisodeSummary(objects_initial=1, sim_time=1.23456)
    s.times["planning"] = 0.123456
    out = s.to_dict()
    assert set(out["times"]) == set(SUBSYSTEMS) and set(out["sim_times"]) == set(SUBSYSTEMS)
    assert out["times"]["planning"] == 0.1235 and out["sim_time"] == 1.235
    assert out["metrics"] == s.metrics()
    assert "metrics" not in s.__dict__  # to_dict does not change the summary
