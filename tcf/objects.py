"""Object models built by perception: what the state generator reasons about.

All geometry is in the ``world`` frame, metres. ``directions`` are the four pushing
directions dir1..dir4 (DESIGN.md): unit vectors on the table plane.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

DIRECTIONS = ("dir1", "dir2", "dir3", "dir4")


@dataclass
class ObjectModel:
    """A segmented object.

    Attributes:
        name: ``o0``, ``o1``, ... assigned afresh each iteration.
        points: (N, 3) segment points in ``frame``.
        hull_vertices: (M, 3) vertices of the convex collision model (points + table projections).
        centroid: (3,) centroid of the points.
        directions: (4, 3) unit pushing directions dir1..dir4 on the table plane.
        box_dims: (3,) oriented box extents along dir1, dir3 and the table normal.
        top_height: height of the highest point above the table (m).
    """

    name: str
    points: np.ndarray
    hull_vertices: np.ndarray
    centroid: np.ndarray
    directions: np.ndarray
    box_dims: np.ndarray
    top_height: float
    frame: str = "world"
    extra: dict = field(default_factory=dict)

    def direction(self, name: str) -> np.ndarray:
        """The unit vector of pushing direction ``dir1``..``dir4``."""
        return self.directions[DIRECTIONS.index(name)]

    def to_dict(self) -> dict:
        """JSON-friendly summary (no point arrays)."""
        return {
            "name": self.name,
            "frame": self.frame,
            "num_points": int(len(self.points)),
            "centroid": [float(v) for v in self.centroid],
            "box_dims": [float(v) for v in self.box_dims],
            "top_height": float(self.top_height),
            "directions": {d: [float(v) for v in self.directions[i]] for i, d in enumerate(DIRECTIONS)},
        }
