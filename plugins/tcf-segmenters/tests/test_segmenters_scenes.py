"""Both segmenters on simulated Kinect frames of PyBullet scenes (tcf-pybullet + tcf-kinect).

The tabletop points are the finite points the renderer labels as objects (the real pipeline
gives the prism points); the table is the plane z = 0. The camera is the default Kinect, at
x = 0.9 m looking towards -x at the objects around x = 0.5 m, so "in front" means larger x.
"""

from __future__ import annotations

import math
from typing import Iterator

import numpy as np
import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)

from tcf.interfaces.segmenter import Segmenter  # noqa: E402
from tcf.registry import discover  # noqa: E402
from tcf.scenes.spec import ObjectSpec  # noqa: E402
from tcf_segmenters.config import EuclideanConfig, LccpConfig  # noqa: E402

from segmenters_sim import TABLE, Tabletop, best_segments, box, capture, leaning_box, make_robot  # noqa: E402

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.render]


@pytest.fixture(scope="module")
def robot() -> Iterator[object]:
    """One PyBullet world for the module; every test loads its own scene."""
    backend = make_robot()
    yield backend
    backend.close()


@pytest.fixture(scope="module")
def lccp() -> Segmenter:
    return discover().create("segmenter", LccpConfig())


@pytest.fixture(scope="module")
def euclidean() -> Segmenter:
    return discover().create("segmenter", EuclideanConfig())


def _separated(top: Tabletop, labels: np.ndarray, min_iou: float = 0.7) -> bool:
    """Every object has its own best segment, overlapping it with at least ``min_iou``."""
    best = best_segments(labels, top.truth)
    segments = [s for s, _ in best.values()]
    return len(best) == len(top.names) and len(set(segments)) == len(segments) and all(
        iou >= min_iou for _, iou in best.values()
    )


def _merged(top: Tabletop, labels: np.ndarray) -> bool:
    """All objects have the same best segment."""
    return len({s for s, _ in best_segments(labels, top.truth).values()}) == 1


TOUCHING = [  # gap 0: the 8 cm box behind the 5 cm box, faces in contact at x = 0.5
    box("obj0", [0.06, 0.06, 0.08], [0.47, 0.0]),
    box("obj1", [0.06, 0.06, 0.05], [0.53, 0.0]),
]


def test_touching_boxes_euclidean_merges_lccp_separates(robot, lccp: Segmenter, euclidean: Segmenter) -> None:  # type: ignore[no-untyped-def]
    """The issue's acceptance test: two boxes side by side with no gap."""
    top = capture(robot, TOUCHING, seed=1, name="touching")
    assert _merged(top, euclidean.segment(top.cloud, TABLE))
    labels = lccp.segment(top.cloud, TABLE)
    assert _separated(top, labels), best_segments(labels, top.truth)


def test_touching_boxes_side_by_side_across_the_view(robot, lccp: Segmenter, euclidean: Segmenter) -> None:  # type: ignore[no-untyped-def]
    """Touching along y (the view's across direction), the lower box standing 2 cm further forward.

    With the fronts flush (coplanar) no geometric cue separates the boxes -- LCCP merges
    coplanar patches by design -- so the scene keeps a 2 cm offset.
    """
    objects = [box("obj0", [0.06, 0.06, 0.08], [0.50, 0.03]), box("obj1", [0.06, 0.06, 0.05], [0.52, -0.03])]
    top = capture(robot, objects, seed=2, name="touching-y")
    assert _merged(top, euclidean.segment(top.cloud, TABLE))
    labels = lccp.segment(top.cloud, TABLE)
    assert _separated(top, labels), best_segments(labels, top.truth)


def test_box_on_a_larger_box(robot, lccp: Segmenter, euclidean: Segmenter) -> None:  # type: ignore[no-untyped-def]
    objects = [box("obj0", [0.10, 0.08, 0.05], [0.50, 0.0]), box("obj1", [0.05, 0.04, 0.05], [0.50, 0.0], z0=0.05)]
    top = capture(robot, objects, seed=3, name="stack")
    assert _merged(top, euclidean.segment(top.cloud, TABLE))
    labels = lccp.segment(top.cloud, TABLE)
    assert _separated(top, labels, min_iou=0.6), best_segments(labels, top.truth)


def test_box_leaning_on_a_box(robot, lccp: Segmenter, euclidean: Segmenter) -> None:  # type: ignore[no-untyped-def]
    objects = [
        box("obj0", [0.06, 0.08, 0.12], [0.47, 0.0]),
        leaning_box("obj1", [0.03, 0.06, 0.10], against_x=0.50, y=0.0, tilt=math.radians(20)),
    ]
    top = capture(robot, objects, seed=4, name="leaning")
    tilt = robot.object_poses()["obj1"].rotation[2, 2]  # cos of the settled tilt
    assert 0.8 < tilt < 0.99, "the box should still lean after settling"
    assert _merged(top, euclidean.segment(top.cloud, TABLE))
    labels = lccp.segment(top.cloud, TABLE)
    assert _separated(top, labels), best_segments(labels, top.truth)


ISOLATED = [
    box("obj0", [0.06, 0.04, 0.07], [0.45, -0.10], yaw=0.4),
    ObjectSpec(name="obj1", shape="cylinder", size=[0.05, 0.05, 0.08], position=[0.55, 0.05, 0.04]),
    box("obj2", [0.10, 0.05, 0.04], [0.60, -0.12], yaw=-0.3),
    box("obj3", [0.04, 0.04, 0.10], [0.42, 0.12]),
]


@pytest.mark.parametrize("name", ["euclidean", "lccp"])
def test_isolated_objects_one_segment_each(robot, name: str, lccp: Segmenter, euclidean: Segmenter) -> None:  # type: ignore[no-untyped-def]
    top = capture(robot, ISOLATED, seed=5, name="isolated")
    labels = (lccp if name == "lccp" else euclidean).segment(top.cloud, TABLE)
    assert labels.max() + 1 == len(ISOLATED)
    assert _separated(top, labels, min_iou=0.9), best_segments(labels, top.truth)


@pytest.mark.parametrize("config", [EuclideanConfig(), LccpConfig()], ids=["euclidean", "lccp"])
def test_deterministic(robot, config: object) -> None:  # type: ignore[no-untyped-def]
    """Same input, same labels: twice with one instance and once with a fresh one."""
    top = capture(robot, TOUCHING + ISOLATED[2:], seed=6, name="determinism")
    registry = discover()
    seg = registry.create("segmenter", config)
    first = seg.segment(top.cloud, TABLE)
    assert np.array_equal(first, seg.segment(top.cloud, TABLE))
    assert np.array_equal(first, registry.create("segmenter", config).segment(top.cloud, TABLE))
    assert first.dtype == np.int32 and first.shape == (len(top.truth),)
    k = int(first.max()) + 1
    assert set(np.unique(first).tolist()) <= set(range(-1, k)) and set(range(k)) <= set(first.tolist())
