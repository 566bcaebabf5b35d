"""The depth sensor: turns what the robot backend renders into a measured point cloud.

Contract (``tcf.testing.contracts.SensorContract``):
- ``capture(robot)`` returns a :class:`Capture` whose cloud is in ``world`` (the sensor
  knows its own pose), organized with the sensor's image shape, NaN where there is no
  measurement; colours are the RGB image's.
- The noise is drawn from the sensor's own generator seeded from the config, so the same
  seed and scene give the same clouds in the same order.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from tcf.camera import Intrinsics, RenderedFrame
from tcf.cloud import PointCloud
from tcf.interfaces.robot import RobotBackend
from tcf.pose import Pose


@dataclass
class Capture:
    """One measurement of the scene.

    Attributes:
        cloud: organized point cloud in ``world`` (m), NaN where invalid.
        rgb: (H, W, 3) uint8 colour image.
        depth: (H, W) float32 measured z-depth in the camera frame (m), NaN where invalid.
        intrinsics: the camera's pinhole intrinsics (pixels).
        pose: the camera pose in ``world`` (child frame = camera frame).
        truth: the renderer's noise-free frame (ground-truth depth and segmentation), for evaluation.
        timings: seconds per stage, e.g. ``{"render": 0.1, "noise": 0.01}``.
    """

    cloud: PointCloud
    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: Intrinsics
    pose: Pose
    truth: RenderedFrame | None = None
    timings: dict[str, float] = field(default_factory=dict)


@runtime_checkable
class DepthSensor(Protocol):
    """A depth camera mounted in the world."""

    def capture(self, robot: RobotBackend) -> Capture:
        """Render the current scene through ``robot`` and return the measured cloud in ``world``."""
