"""Perception on a real simulated frame: PyBullet renders, the simulated Kinect measures
(640x480, noisy), perception labels it; checked against the renderer's segmentation.

Skipped only when tcf_pybullet or tcf_kinect is not installed. The stage timings are printed
(``pytest -s``) and recorded as a test property, never asserted.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)

from tcf.perception import PerceptionConfig, perceive  # noqa: E402
from tcf.registry import BuildContext  # noqa: E402
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec  # noqa: E402
from tcf_kinect.config import KinectConfig  # noqa: E402
from tcf_kinect.sensor import create as create_kinect  # noqa: E402
from tcf_pybullet.backend import create as create_pybullet  # noqa: E402
from tcf_pybullet.config import PybulletConfig  # noqa: E402

from test_perception import DbscanSegmenter, _digest  # noqa: E402

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.render]

# name, size (l, w, h), position (box centre), yaw: three separated boxes in the clutter region
BOXES = [
    ("a", [0.12, 0.05, 0.06], [0.50, 0.00, 0.03], 0.4),
    ("b", [0.05, 0.05, 0.04], [0.60, 0.15, 0.02], 0.0),
    ("c", [0.04, 0.08, 0.10], [0.42, -0.12, 0.05], 0.0),
]


@pytest.fixture(scope="module")
def capture():
    scene = SceneSpec(
        "perception",
        TableSpec(),
        BinSpec(),
        [ObjectSpec(name, "box", size, pos, [0.0, 0.0, yaw]) for name, size, pos, yaw in BOXES],
    )
    robot = create_pybullet(PybulletConfig(), BuildContext())
    try:
        robot.load_scene(scene)
        yield create_kinect(KinectConfig(), BuildContext(seed=0)).capture(robot)
    finally:
        robot.close()


@pytest.fixture(scope="module")
def result(capture):
    perceive(capture.cloud, DbscanSegmenter(), PerceptionConfig(), seed=0)  # warm-up: first-call costs
    return perceive(capture.cloud, DbscanSegmenter(), PerceptionConfig(), seed=0)


def test_kinect_frame_table_and_objects(capture, result, record_property) -> None:
    cloud = capture.cloud
    assert cloud.shape == (480, 640) and result.labels.shape == (640 * 480,)
    timings = {k: round(1e3 * v, 1) for k, v in result.timings.items()}
    table_timings = {k: round(1e3 * v, 1) for k, v in result.tabletop.timings.items()}
    record_property("timings_ms", timings)
    record_property("tabletop_timings_ms", table_timings)
    print(f"\n{cloud.num_valid} valid points; stages (ms): {timings}; tabletop steps (ms): {table_timings}")

    # the table top is z = 0 in world, normal up
    assert result.plane.normal[2] > 0.999
    assert abs(result.plane.offset) < 0.005

    truth = capture.truth.segmentation.reshape(-1)
    ids = {name: i for i, name in capture.truth.body_names.items()}
    finite = cloud.finite_mask()
    labels = result.labels
    assert (labels[~finite] == -1).all()
    on_table = finite & (truth == ids["table"])
    assert (labels[on_table] == 0).mean() > 0.97
    for other in ("robot", "bin"):  # at or below table height, off the table: never objects
        assert not (labels[finite & (truth == ids[other])] > 0).any()

    assert len(result.objects) == len(BOXES)
    seen = set()
    for name, size, pos, yaw in BOXES:
        pixels = finite & (truth == ids[name])
        got = labels[pixels]
        label = int(np.bincount(got[got > 0]).argmax())
        seen.add(label)
        predicted = labels == label
        precision = (predicted & pixels).sum() / predicted.sum()
        recall = (predicted & pixels).sum() / pixels.sum()
        assert precision > 0.95 and recall > 0.6, (name, precision, recall)
        obj = result.objects[label - 1]
        assert abs(obj.top_height - size[2]) < 0.01, name
        assert np.linalg.norm(obj.top_centroid[:2] - pos[:2]) < 0.015, name
        if size[0] != size[1]:  # a square top has no principal direction
            c, s = np.cos(yaw), np.sin(yaw)
            long_axis = np.array([c, s, 0.0]) if size[0] > size[1] else np.array([-s, c, 0.0])
            assert abs(obj.direction("dir1") @ long_axis) > 0.98, name
            assert abs(obj.box_dims[0] - max(size[:2])) < 0.015 and abs(obj.box_dims[1] - min(size[:2])) < 0.015, name
    assert seen == {1, 2, 3}


def test_kinect_frame_is_deterministic(capture, result) -> None:
    again = perceive(capture.cloud, DbscanSegmenter(), PerceptionConfig(), seed=0)
    assert _digest(again) == _digest(result)
