"""Point clouds: numpy arrays with a frame name.

Points are metres in the named frame. An organized cloud (from a depth image) keeps its
image shape in ``shape`` and invalid pixels as NaN, so point ``i`` is pixel
``(i // width, i % width)``; code that cannot take NaNs drops them and keeps the index map
(:meth:`PointCloud.finite_mask`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tcf.errors import InputFileError
from tcf.pose import Pose


@dataclass
class PointCloud:
    """A set of 3D points in one frame.

    Attributes:
        xyz: (N, 3) float64 coordinates in metres, NaN for invalid points.
        frame: name of the frame the coordinates are expressed in.
        rgb: optional (N, 3) uint8 colours.
        labels: optional (N,) int32 labels (-1 unassigned, 0 table, k >= 1 object o{k-1}).
        shape: (height, width) when the cloud is organized (one point per pixel), else None.
        viewpoint: (3,) the sensor's position in ``frame`` (m) when known; a ``camera``-frame cloud
            without one has the sensor at its origin (:attr:`sensor_position`). Carried by :meth:`transformed`.
    """

    xyz: np.ndarray
    frame: str = "world"
    rgb: np.ndarray | None = None
    labels: np.ndarray | None = None
    shape: tuple[int, int] | None = None
    viewpoint: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.xyz = np.asarray(self.xyz, dtype=np.float64).reshape(-1, 3)
        n = len(self.xyz)
        if self.rgb is not None:
            self.rgb = np.asarray(self.rgb, dtype=np.uint8).reshape(-1, 3)
            if len(self.rgb) != n:
                raise ValueError(f"rgb has {len(self.rgb)} rows for {n} points")
        if self.labels is not None:
            self.labels = np.asarray(self.labels, dtype=np.int32).reshape(-1)
            if len(self.labels) != n:
                raise ValueError(f"labels has {len(self.labels)} entries for {n} points")
        if self.viewpoint is not None:
            self.viewpoint = np.asarray(self.viewpoint, dtype=np.float64).reshape(3)
        if self.shape is not None:
            self.shape = (int(self.shape[0]), int(self.shape[1]))
            if self.shape[0] * self.shape[1] != n:
                raise ValueError(f"organized shape {self.shape} does not hold {n} points")

    def __len__(self) -> int:
        return len(self.xyz)

    def finite_mask(self) -> np.ndarray:
        """(N,) bool: points whose three coordinates are finite."""
        return np.isfinite(self.xyz).all(axis=1)

    @property
    def num_valid(self) -> int:
        """Number of finite points."""
        return int(self.finite_mask().sum())

    def select(self, mask_or_index: np.ndarray) -> PointCloud:
        """A new unorganized cloud with the chosen points (bool mask or index array)."""
        return PointCloud(
            self.xyz[mask_or_index],
            self.frame,
            None if self.rgb is None else self.rgb[mask_or_index],
            None if self.labels is None else self.labels[mask_or_index],
        )

    @property
    def sensor_position(self) -> np.ndarray | None:
        """(3,) the sensor's position in ``frame`` (m): :attr:`viewpoint`, the origin of a ``camera`` frame, or None."""
        if self.viewpoint is not None:
            return self.viewpoint
        return np.zeros(3) if self.frame == "camera" else None

    def transformed(self, pose: Pose) -> PointCloud:
        """The cloud in ``pose.frame``; ``pose.child`` must be this cloud's frame. The sensor position goes along."""
        if pose.child and pose.child != self.frame:
            raise ValueError(f"pose maps {pose.child!r} but the cloud is in {self.frame!r}")
        sensor = self.sensor_position
        viewpoint = None if sensor is None else pose.apply(sensor[None])[0]
        return PointCloud(pose.apply(self.xyz), pose.frame, self.rgb, self.labels, self.shape, viewpoint)

    def to_open3d(self, finite_only: bool = True):
        """An ``open3d.geometry.PointCloud`` (colours scaled to [0, 1]); NaNs dropped by default."""
        import open3d as o3d

        mask = self.finite_mask() if finite_only else slice(None)
        pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(self.xyz[mask]))
        if self.rgb is not None:
            pc.colors = o3d.utility.Vector3dVector(self.rgb[mask].astype(np.float64) / 255.0)
        return pc

    def write_ply(self, path: str | Path) -> None:
        """Write as PLY with open3d, keeping NaN points so indices match the organized order."""
        import open3d as o3d

        pc = self.to_open3d(finite_only=False)
        if not o3d.io.write_point_cloud(str(path), pc, write_ascii=False):
            raise InputFileError(f"could not write point cloud {path}", "check the folder exists and is writable")
