"""Object models built by perception: what the state generator reasons about.

All geometry is in the ``world`` frame, metres. ``directions`` are the four pushing
directions dir1..dir4 (DESIGN.md): unit vectors on the table plane; dir1 is the first
principal axis of the (top) surface projected onto the table, dir2 = -dir1, dir3 the second
projected axis with the sign of ``normal x dir1``, dir4 = -dir3.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tcf.plane import Plane
from tcf.stats import median

DIRECTIONS = ("dir1", "dir2", "dir3", "dir4")


@dataclass
class ObjectModel:
    """A segmented object and its models (thesis Sec. 4.4.1, 5.1).

    Attributes:
        name: ``o0``, ``o1``, ... assigned afresh each iteration.
        points: (N, 3) segment points.
        top_points: (M, 3) the surface the principal directions and the grasp come from: the
            top surface when refinement is on, otherwise ``points``.
        projected: (N, 3) ``points`` projected onto the table plane (the ``on`` predicate uses them).
        hull_vertices: (K, 3) vertices of the convex collision model: the convex hull of the
            points plus their projections onto the table.
        centroid: (3,) barycentre of the points and their projections (Fig. 5.1).
        top_centroid: (3,) centroid of ``top_points`` (the grasp reference, Sec. 5.2).
        directions: (4, 3) unit pushing directions dir1..dir4 on the table plane.
        normal: (3,) the table's unit normal, pointing up.
        box_dims: (3,) oriented box extents along dir1, dir3 and the normal.
        top_height: height of the highest point above the table.
        frame: the frame of every array (``world``).
        extra: perception's notes (``top_refined``, ``top_plane``, a scene's ``spec``).
        hull_triangles: (F, 3) int64 triangles of that hull, indexing ``hull_vertices``,
            counter-clockwise seen from outside (perception's own Qhull), or None when not
            known (older pickles, models built elsewhere): state generation then triangulates
            the hull itself. It skips its own Qhull only when the triangles are still the
            closed convex hull of ``hull_vertices`` (:func:`tcf.convex.mesh_from_triangles`), so
            a model whose vertices were replaced and its triangles not is still correct.
    """

    name: str
    points: np.ndarray
    top_points: np.ndarray
    projected: np.ndarray
    hull_vertices: np.ndarray
    centroid: np.ndarray
    top_centroid: np.ndarray
    directions: np.ndarray
    normal: np.ndarray
    box_dims: np.ndarray
    top_height: float
    frame: str = "world"
    extra: dict = field(default_factory=dict)
    # A class-level default: a model pickled before this field existed unpickles with None.
    hull_triangles: np.ndarray | None = None

    def top_level(self, table: Plane) -> float:
        """Median height (m) of ``top_points`` above ``table``: a low, robust estimate of the top
        (``top_height``, the highest point, is the noisiest)."""
        return median(table.signed_distance(np.asarray(self.top_points, float)))

    def resting_height(self, table: Plane) -> float:
        """Height (m) above ``table`` of the surface an object stacked on this one rests on.

        The top plane's median height when perception found one (``extra["top_refined"]``), else
        the highest point. Not ``top_height`` alone: a segment edge takes in a few points of the
        side of the object on top of it, and its highest point then lies centimetres too high.
        """
        return self.top_level(table) if self.extra.get("top_refined") else float(self.top_height)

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
            "top_centroid": [float(v) for v in self.top_centroid],
            "box_dims": [float(v) for v in self.box_dims],
            "top_height": float(self.top_height),
            "directions": {d: [float(v) for v in self.directions[i]] for i, d in enumerate(DIRECTIONS)},
        }
