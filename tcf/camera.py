"""Pinhole cameras and rendered frames.

Camera frames follow OpenCV: x right, y down, z forward (the optical axis). Depth images
hold the z coordinate in the camera frame in metres (not the ray length), NaN where the
sensor returns nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tcf.pose import Pose


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels for an image of ``width`` x ``height``."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fov(cls, width: int, height: int, fov_x_deg: float, fov_y_deg: float) -> Intrinsics:
        """Intrinsics from the horizontal and vertical field of view (degrees), centred."""
        fx = (width / 2.0) / math.tan(math.radians(fov_x_deg) / 2.0)
        fy = (height / 2.0) / math.tan(math.radians(fov_y_deg) / 2.0)
        return cls(width, height, fx, fy, (width - 1) / 2.0, (height - 1) / 2.0)

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 camera matrix K."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def fov_deg(self) -> tuple[float, float]:
        """Horizontal and vertical field of view in degrees."""
        return (
            math.degrees(2 * math.atan(self.width / (2 * self.fx))),
            math.degrees(2 * math.atan(self.height / (2 * self.fy))),
        )

    def to_dict(self) -> dict:
        """JSON-friendly form (pixels)."""
        return {k: getattr(self, k) for k in ("width", "height", "fx", "fy", "cx", "cy")}


@dataclass(frozen=True)
class CameraSpec:
    """A camera to render: intrinsics, pose in ``world`` (child frame = camera name), clip range (m)."""

    intrinsics: Intrinsics
    pose: Pose
    near: float = 0.05
    far: float = 10.0
    name: str = "camera"


@dataclass
class RenderedFrame:
    """What a robot backend's renderer returns for one camera.

    Attributes:
        rgb: (H, W, 3) uint8.
        depth: (H, W) float32 z-depth in metres in the camera frame, NaN where nothing was hit.
        segmentation: (H, W) int32 body ids: -1 background, otherwise ids of ``body_names``.
        body_names: id -> scene name ("table", "bin", "robot", or an object's name).
        camera: the camera that rendered the frame.
        body_materials: id -> the scene's material tag ("diffuse", "transparent", "specular")
            of every body in ``body_names``; sensors use it for material effects (Sec. 4.2).
    """

    rgb: np.ndarray
    depth: np.ndarray
    segmentation: np.ndarray
    body_names: dict[int, str]
    camera: CameraSpec
    body_materials: dict[int, str] = field(default_factory=dict)


def depth_to_points(depth: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    """Back-project a z-depth image (m) to (H*W, 3) points in the camera frame; NaN stays NaN."""
    h, w = depth.shape
    u = np.arange(w, dtype=np.float64)[None, :]
    v = np.arange(h, dtype=np.float64)[:, None]
    z = depth.astype(np.float64)
    x = (u - intrinsics.cx) / intrinsics.fx * z
    y = (v - intrinsics.cy) / intrinsics.fy * z
    return np.stack([x, y, z], axis=-1).reshape(-1, 3)


def cloud_from_depth(depth: np.ndarray, rgb: np.ndarray | None, camera: CameraSpec):
    """The organized :class:`tcf.cloud.PointCloud` in ``camera.pose.frame`` (``world``) of a z-depth image (m),
    with the camera's position as its viewpoint."""
    from tcf.cloud import PointCloud

    points = camera.pose.apply(depth_to_points(depth, camera.intrinsics))
    return PointCloud(points, camera.pose.frame, None if rgb is None else rgb.reshape(-1, 3), shape=depth.shape,
                      viewpoint=camera.pose.translation)
