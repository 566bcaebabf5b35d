"""Simulated test data for the segmenter tests: PyBullet scenes seen by the simulated Kinect.

A helper module with a unique name (imported by the ``test_segmenters_*`` modules; pytest's
rootdir-relative import puts this folder on ``sys.path``). Everything is in ``world`` (m);
the table top is the plane z = 0 of the default :class:`TableSpec`.
"""

from __future__ import annotations

import math

import numpy as np

from tcf.evaluation.segmentation import Tabletop, object_ious, tabletop_from_capture
from tcf.plane import Plane
from tcf.registry import BuildContext, discover
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

#: The table plane of the default scene (z = 0 in world, normal up).
TABLE = Plane([0.0, 0.0, 1.0, 0.0], "world")


def make_robot():  # type: ignore[no-untyped-def]
    """A PyBullet robot backend with the default config (the caller closes it)."""
    from tcf_pybullet.config import PybulletConfig

    return discover().create("robot", PybulletConfig(), BuildContext(seed=0))


def capture(robot, objects: list[ObjectSpec], seed: int = 0, name: str = "scene") -> Tabletop:  # type: ignore[no-untyped-def]
    """Load ``objects`` on the default table, capture one Kinect frame with noise seed ``seed``,
    and return the tabletop points (finite points whose ground truth is an object)."""
    from tcf_kinect.config import KinectConfig

    robot.load_scene(SceneSpec(name, TableSpec(), BinSpec(), list(objects)))
    sensor = discover().create("sensor", KinectConfig(), BuildContext(seed=seed))
    return tabletop_from_capture(sensor.capture(robot))


def box(name: str, size: list[float], xy: list[float], yaw: float = 0.0, z0: float = 0.0, **kw: object) -> ObjectSpec:
    """An upright box of ``size`` (x, y, z edges, m) standing at ``z0`` (m) with its centre over ``xy``."""
    return ObjectSpec(name=name, shape="box", size=list(size), position=[xy[0], xy[1], z0 + size[2] / 2],
                      rpy=[0.0, 0.0, yaw], **kw)  # fmt: skip


def leaning_box(name: str, size: list[float], against_x: float, y: float, tilt: float) -> ObjectSpec:
    """A box of ``size`` standing on the table with its top tilted ``tilt`` rad towards -x, its
    highest -x corner at ``against_x`` (the +x face of the box it leans on)."""
    t, _, h = size
    c, s = math.cos(tilt), math.sin(tilt)
    # Rotation about y by -tilt: local (x, z) -> (x c - z s, x s + z c).
    corners = np.array([[sx * t / 2, sz * h / 2] for sx in (-1, 1) for sz in (-1, 1)])
    world = np.stack([corners[:, 0] * c - corners[:, 1] * s, corners[:, 0] * s + corners[:, 1] * c], axis=1)
    cx = against_x - world[:, 0].min() + 1e-4
    cz = -world[:, 1].min() + 1e-4
    return ObjectSpec(name=name, shape="box", size=list(size), position=[cx, y, cz], rpy=[0.0, -tilt, 0.0])


def best_segments(labels: np.ndarray, truth: np.ndarray) -> dict[int, tuple[int, float]]:
    """Ground-truth object -> (its best segment, IoU), over the given points."""
    return {s.object_id: (s.segment, s.iou) for s in object_ious(labels, truth, min_points=30)}
