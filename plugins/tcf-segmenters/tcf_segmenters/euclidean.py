"""Euclidean cluster extraction (the baseline segmenter ``euclidean``).

The cloud is downsampled on a ``cfg.voxel`` grid (voxel centroids), the centroids are
clustered by open3d's DBSCAN with ``eps = cfg.tolerance`` and ``min_points = 1`` -- with
every point a core point DBSCAN is exactly the connected components of the "closer than
tolerance" graph, i.e. PCL's EuclideanClusterExtraction -- and every input point takes its
voxel's label. Clusters outside ``[min_points, max_points]`` input points are -1.

Deterministic: the voxel grid is anchored at the cloud's minimum corner and labels are
renumbered by cluster size (ties by DBSCAN's id, which follows the point order).
Frames/units: the points are metres in the frame of ``table`` (``world``); the plane is not
needed by this segmenter beyond the interface.
"""

from __future__ import annotations

import numpy as np
import open3d as o3d

from tcf.cloud import PointCloud
from tcf.plane import Plane
from tcf.registry import BuildContext
from tcf_segmenters.config import EuclideanConfig
from tcf_segmenters.voxelgrid import compact_labels, voxelize


class EuclideanSegmenter:
    """Connected components of points closer than ``cfg.tolerance``; a :class:`tcf.interfaces.segmenter.Segmenter`."""

    def __init__(self, cfg: EuclideanConfig) -> None:
        self.cfg = cfg

    def segment(self, cloud: PointCloud, table: Plane) -> np.ndarray:
        """(N,) int32 segment ids 0..K-1 (largest first), -1 for non-finite points and rejected clusters."""
        n = len(cloud)
        labels = np.full(n, -1, dtype=np.int64)
        finite = np.nonzero(cloud.finite_mask())[0]
        if len(finite) == 0:
            return labels.astype(np.int32)
        xyz = cloud.xyz[finite]
        if self.cfg.voxel > 0.0:
            grid = voxelize(xyz, self.cfg.voxel)
            centres, point_voxel = grid.centroid, grid.point_voxel
        else:
            centres, point_voxel = xyz, np.arange(len(xyz))
        pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(centres))
        voxel_labels = np.asarray(pcd.cluster_dbscan(eps=self.cfg.tolerance, min_points=1, print_progress=False))
        labels[finite] = voxel_labels[point_voxel]
        return compact_labels(labels, self.cfg.min_points, self.cfg.max_points)

    def __repr__(self) -> str:
        return f"EuclideanSegmenter(tolerance={self.cfg.tolerance} m, voxel={self.cfg.voxel} m)"


def create(cfg: EuclideanConfig, ctx: BuildContext | None = None) -> EuclideanSegmenter:
    """The registry factory of ``segmenter/euclidean`` (the context is not needed: no randomness)."""
    return EuclideanSegmenter(cfg)
