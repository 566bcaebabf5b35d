"""The python-fcl collision checker: convex hulls, boolean collision and distance.

Frames and units: a shape's vertices are in its own frame (m); a query places each shape
with a :class:`tcf.pose.Pose` (``frame`` <- shape frame) in one common frame, normally
``world``. Distances are in metres.

What python-fcl 0.7 (FCL 0.7) does and how this module uses it:

- ``fcl.Convex(vertices, num_faces, faces)`` takes the faces as one flat int list, each face
  written as its vertex count followed by its vertex indices (``[3, i, j, k, 3, ...]``);
  FCL does not compute a hull, so :mod:`tcf.convex` does (Qhull, outward triangles).
- Queries take ``fcl.CollisionObject`` (a geometry plus a transform), not a geometry and a
  pose. Every :class:`FclShape` owns two objects over its one geometry, one for each side
  of a query, so a shape can be tested against itself at another pose.
- ``fcl.collide`` appends a Python ``Contact`` to ``result.contacts`` on every call that
  collides (even with ``enable_contact=False``), so the reused result's list is cleared.
- ``fcl.distance`` keeps the smaller of ``result.min_distance`` and the new distance, and
  builds numpy nearest points whenever it replaces it; the reused result starts (and
  stays) at ``-inf``, so nothing is copied and the call's return value is the distance.
- Signed distance is off: FCL's EPA (``enable_signed_distance=True``) throws a C++
  ``std::logic_error`` in near-contact configurations ("validateNearestFeatureOfPolytope-
  BeingEdge(): The origin is outside of the polytope", flexible-collision-library/fcl
  #445, #493), which python-fcl does not catch: it aborts the interpreter. Unsigned FCL
  distance returns -1 for intersecting shapes; this checker reports 0.0 for them.
- Distance always runs libccd's GJK with FCL's default tolerance: python-fcl declares
  ``DistanceRequestd(enable_nearest_points, enable_signed_distance, gjk_solver_type)`` while
  FCL's third constructor parameter is ``rel_err``, so the solver type never arrives
  (measured: identical distances with either ``gjk_solver``). libccd's distances are
  accurate to a few micrometres (worst 3.7e-6 m over the 2000 pairs of the fcl/coal
  agreement test, most often on thin padded slabs; coal matches a QP reference to 1e-16 m).

A checker and its shapes are not thread-safe (shared request/result objects, per-shape
placement slots): use one checker per thread.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import fcl
import numpy as np

from tcf.errors import ConfigError
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf_fcl.config import GJK_SOLVERS, FclConfig
from tcf.convex import HullShapes, InvalidShapeError

_SOLVER_TYPES = {"libccd": fcl.GJKSolverType.GST_LIBCCD, "indep": fcl.GJKSolverType.GST_INDEP}


class FclShape:
    """A convex hull in its own frame, ready for fcl queries.

    Attributes:
        vertices: (K, 3) hull vertices in the shape's frame (m), after degenerate padding.
        triangles: (F, 3) outward (counter-clockwise) triangles indexing ``vertices``.
        geometry: the ``fcl.Convex``.
        source: (K,) the input row of each vertex (:class:`tcf.convex.HullMesh`), or None.
    """

    __slots__ = ("vertices", "triangles", "geometry", "source", "_objects", "_marks")

    def __init__(self, vertices: np.ndarray, triangles: np.ndarray, source: np.ndarray | None = None) -> None:
        self.vertices = vertices
        self.triangles = triangles
        self.source = source
        faces = np.empty((len(triangles), 4), dtype=np.int64)
        faces[:, 0] = 3
        faces[:, 1:] = triangles
        self.geometry = fcl.Convex(vertices, len(triangles), faces.ravel().tolist())
        # Slot 0 places the shape as the first argument of a query, slot 1 as the second.
        self._objects = (fcl.CollisionObject(self.geometry), fcl.CollisionObject(self.geometry))
        # Per slot: (batch token, Pose) of its last placement by a batch, else None. A token is
        # a fresh object per batch call that the mark keeps alive, so a mark never matches a
        # later batch, and single calls (which re-place both sides anyway) need not reset it.
        self._marks: list[tuple[object, Pose] | None] = [None, None]

    def __repr__(self) -> str:
        return f"FclShape({len(self.vertices)} vertices, {len(self.triangles)} triangles)"


class FclChecker(HullShapes):
    """:class:`tcf.interfaces.collision.CollisionChecker` on python-fcl (see the module notes)."""

    shape_type = FclShape

    def __init__(self, cfg: FclConfig) -> None:
        problems = []
        if cfg.gjk_solver not in GJK_SOLVERS:
            problems.append(f"collision.gjk_solver must be one of {', '.join(GJK_SOLVERS)}, got {cfg.gjk_solver!r}")
        if not (isinstance(cfg.min_thickness, (int, float)) and 0.0 < cfg.min_thickness < 0.01):
            problems.append(f"collision.min_thickness must be in (0, 0.01) m, got {cfg.min_thickness!r}")
        if problems:
            raise ConfigError("invalid fcl config: " + "; ".join(problems), "fix the collision.* values named")
        self.cfg = cfg
        solver = _SOLVER_TYPES[cfg.gjk_solver]
        # One request/result pair per query type, reused by every call.
        self._creq = fcl.CollisionRequest(num_max_contacts=1, enable_contact=False, gjk_solver_type=solver)
        self._cres = fcl.CollisionResult()
        self._dreq = fcl.DistanceRequest(
            enable_nearest_points=False, enable_signed_distance=False, gjk_solver_type=solver
        )
        self._dres = fcl.DistanceResult(-math.inf)  # never replaced: see the module notes
        self._tf = fcl.Transform()

    # shapes: tcf.convex.HullShapes (convex, convex_mesh, convex_like and their batches)

    # errors --------------------------------------------------------------------------
    def _bad_query(self, exc: Exception, a: Any, pose_a: Any, b: Any, pose_b: Any) -> InvalidShapeError:
        for what, value, kind in (("a", a, FclShape), ("b", b, FclShape), ("pose_a", pose_a, Pose), ("pose_b", pose_b, Pose)):
            if not isinstance(value, kind):
                return InvalidShapeError(
                    f"fcl checker: argument {what} is a {type(value).__name__}, not a {kind.__name__}",
                    "build shapes with this checker's convex() and place them with tcf.pose.Pose",
                )
        return InvalidShapeError(f"fcl checker: query failed: {type(exc).__name__}: {exc}")

    # queries ------------------------------------------------------------------------
    def collide(self, a: FclShape, pose_a: Pose, b: FclShape, pose_b: Pose) -> bool:
        """True when the placed shapes intersect; gaps within the solver's tolerance (below 1e-7 m
        with libccd, about 1e-6 m with indep) may count as contact."""
        tf = self._tf
        try:  # placement inlined: this is the hot path
            tf.setRotation(pose_a.rotation)
            tf.setTranslation(pose_a.translation)
            oa = a._objects[0]
            oa.setTransform(tf)
            tf.setRotation(pose_b.rotation)
            tf.setTranslation(pose_b.translation)
            ob = b._objects[1]
            ob.setTransform(tf)
        except (AttributeError, TypeError, ValueError) as exc:
            raise self._bad_query(exc, a, pose_a, b, pose_b) from None
        self._cres.contacts.clear()
        return fcl.collide(oa, ob, self._creq, self._cres) > 0

    def distance(self, a: FclShape, pose_a: Pose, b: FclShape, pose_b: Pose) -> float:
        """Minimum distance (m) between the placed shapes; 0.0 when they touch or overlap."""
        tf = self._tf
        try:  # placement inlined: this is the hot path
            tf.setRotation(pose_a.rotation)
            tf.setTranslation(pose_a.translation)
            oa = a._objects[0]
            oa.setTransform(tf)
            tf.setRotation(pose_b.rotation)
            tf.setTranslation(pose_b.translation)
            ob = b._objects[1]
            ob.setTransform(tf)
        except (AttributeError, TypeError, ValueError) as exc:
            raise self._bad_query(exc, a, pose_a, b, pose_b) from None
        d = fcl.distance(oa, ob, self._dreq, self._dres)
        return d if d > 0.0 else 0.0

    def _batch(self, pairs: Sequence[tuple[FclShape, Pose, FclShape, Pose]], query: Any, req: Any, res: Any, dtype: type) -> np.ndarray:
        """Run ``query`` on each pair. Within one call a shape's slot is re-placed only when it
        appears with a different Pose object on that side, so one moving shape against many
        static ones costs one placement per pose, not per pair."""
        token = object()  # identifies this batch in the slots' marks
        tf = self._tf
        contacts = self._cres.contacts
        out = np.empty(len(pairs), dtype=dtype)
        for i, (a, pa, b, pb) in enumerate(pairs):
            try:  # both sides, inlined
                oa = a._objects[0]
                mark = a._marks[0]
                if mark is None or mark[0] is not token or mark[1] is not pa:
                    tf.setRotation(pa.rotation)
                    tf.setTranslation(pa.translation)
                    oa.setTransform(tf)
                    a._marks[0] = (token, pa)
                ob = b._objects[1]
                mark = b._marks[1]
                if mark is None or mark[0] is not token or mark[1] is not pb:
                    tf.setRotation(pb.rotation)
                    tf.setTranslation(pb.translation)
                    ob.setTransform(tf)
                    b._marks[1] = (token, pb)
            except (AttributeError, TypeError, ValueError) as exc:
                raise self._bad_query(exc, a, pa, b, pb) from None
            contacts.clear()  # only collide appends to it; cheap for distance
            out[i] = query(oa, ob, req, res)
        return out

    def collide_many(self, pairs: Sequence[tuple[FclShape, Pose, FclShape, Pose]]) -> np.ndarray:
        """(len(pairs),) bool: :meth:`collide` of each ``(a, pose_a, b, pose_b)``."""
        return self._batch(pairs, fcl.collide, self._creq, self._cres, np.int64) > 0

    def distance_many(self, pairs: Sequence[tuple[FclShape, Pose, FclShape, Pose]]) -> np.ndarray:
        """(len(pairs),) float64: :meth:`distance` (m) of each ``(a, pose_a, b, pose_b)``."""
        out = self._batch(pairs, fcl.distance, self._dreq, self._dres, np.float64)
        np.maximum(out, 0.0, out=out)  # FCL's -1 for intersecting shapes -> 0.0
        return out


def create(cfg: FclConfig, ctx: BuildContext | None = None) -> FclChecker:
    """Factory of ``collision/fcl`` (called by the registry; ``ctx`` is unused: no randomness)."""
    return FclChecker(cfg)
