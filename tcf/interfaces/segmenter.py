"""The segmenter: splits the points above the table into one cluster per object.

Contract: ``segment(cloud, table)`` gets the tabletop points (finite, in the frame of
``table``) and returns an (N,) int32 array of segment ids ``0..K-1`` per point, ``-1`` for
points it leaves out. Deterministic for the same input.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from tcf.cloud import PointCloud
from tcf.plane import Plane


@runtime_checkable
class Segmenter(Protocol):
    """Point-cloud object segmentation."""

    def segment(self, cloud: PointCloud, table: Plane) -> np.ndarray:
        """Segment ids (N,) for the points of ``cloud`` (m, frame of ``table``); -1 = unassigned."""
