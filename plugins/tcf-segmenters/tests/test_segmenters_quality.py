"""The issue's quality criterion: over 20 seeded clutter scenes of 6-10 objects with touching
pairs and stacks, LCCP's best segment has IoU >= 0.5 with at least 90% of the objects
(objects with fewer than 30 visible points are not scored). The same figures, with timings
and the Euclidean baseline, come from ``benchmarks/segmentation_quality.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)

from tcf.evaluation.segmentation import object_ious, tabletop_from_capture  # noqa: E402
from tcf.registry import BuildContext, discover  # noqa: E402
from tcf_kinect.config import KinectConfig  # noqa: E402
from tcf_segmenters.config import EuclideanConfig, LccpConfig  # noqa: E402
from tcf_segmenters.quality import quality_scene  # noqa: E402

from segmenters_sim import TABLE, make_robot  # noqa: E402

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.render]

SCENES = range(20)


def test_lccp_iou_on_clutter_scenes() -> None:
    registry = discover()
    lccp = registry.create("segmenter", LccpConfig())
    euclidean = registry.create("segmenter", EuclideanConfig())
    robot = make_robot()
    ious: dict[str, list[float]] = {"lccp": [], "euclidean": []}
    try:
        for seed in SCENES:
            robot.load_scene(quality_scene(seed))
            top = tabletop_from_capture(registry.create("sensor", KinectConfig(), BuildContext(seed=seed)).capture(robot))
            for name, seg in (("lccp", lccp), ("euclidean", euclidean)):
                ious[name] += [s.iou for s in object_ious(seg.segment(top.cloud, TABLE), top.truth)]
    finally:
        robot.close()
    lccp_ok = np.mean(np.asarray(ious["lccp"]) >= 0.5)
    euclid_ok = np.mean(np.asarray(ious["euclidean"]) >= 0.5)
    assert len(ious["lccp"]) >= 140  # about 8 scored objects per scene
    assert lccp_ok >= 0.9, f"LCCP: {100 * lccp_ok:.1f}% of {len(ious['lccp'])} objects with IoU >= 0.5"
    assert lccp_ok > euclid_ok + 0.3, (lccp_ok, euclid_ok)  # touching clutter defeats Euclidean clustering
