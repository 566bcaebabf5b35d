"""The collision checker: convex shapes, placements, boolean collision and distance.

Contract: shapes are convex hulls of (N, 3) vertices given in the shape's own frame (m);
placements are :class:`Pose` in one common frame. ``distance`` is the minimum separation
(m), 0 or negative when the shapes touch or overlap (backends differ inside, so only its
sign is compared there; whether exactly touching shapes "collide" is within solver
tolerance and may differ between backends). ``collide_many`` / ``distance_many`` answer a
batch of pairs in one call. ``convex`` accepts one or more points and gives thin sets (a flat
top surface) a tiny thickness (:mod:`tcf.convex`); unusable vertices raise
:class:`tcf.errors.CollisionError`. A shape works only with the checker that built it, and
checkers are not thread-safe: use one per thread.

Optional, for speed (state generation uses them when a checker has them, else ``convex``):
``convex_mesh(vertices, triangles)`` (a hull whose outward triangles are known, e.g.
perception's ``ObjectModel.hull_triangles``), ``convex_like(shape, vertices)`` (the hull of
``shape``'s vertices under an affine map, its triangles reused) and their batches
``convex_meshes`` / ``convex_like_many``; a checker whose shapes wrap a
:class:`tcf.convex.HullMesh` gets all five from :class:`tcf.convex.HullShapes`.
"""

from __future__ import annotations

from typing import Any, Protocol, Sequence, runtime_checkable

import numpy as np

from tcf.pose import Pose


@runtime_checkable
class CollisionChecker(Protocol):
    """Narrow-phase queries between convex shapes."""

    def convex(self, vertices: np.ndarray) -> Any:
        """A backend shape for the convex hull of (N, 3) vertices in its own frame (m)."""

    def collide(self, a: Any, pose_a: Pose, b: Any, pose_b: Pose) -> bool:
        """True when the placed shapes intersect."""

    def distance(self, a: Any, pose_a: Pose, b: Any, pose_b: Pose) -> float:
        """Minimum distance (m) between the placed shapes; <= 0 when they touch."""

    def collide_many(self, pairs: Sequence[tuple[Any, Pose, Any, Pose]]) -> np.ndarray:
        """(len(pairs),) bool: ``collide`` for each pair."""

    def distance_many(self, pairs: Sequence[tuple[Any, Pose, Any, Pose]]) -> np.ndarray:
        """(len(pairs),) float64: ``distance`` (m) for each pair; equal to the single calls."""
