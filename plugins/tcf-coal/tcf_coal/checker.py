"""The coal collision checker: convex hulls, boolean collision and signed distance.

Frames and units: a shape's vertices are in its own frame (m); a query places each shape
with a :class:`tcf.pose.Pose` (``frame`` <- shape frame) in one common frame, normally
``world``. Distances are in metres.

What coal 3.0 does and how this module uses it:

- ``coal.Convex(points, triangles)`` takes a ``coal.StdVec_Vec3s`` of points and a
  ``coal.StdVec_Triangle`` (numpy arrays are not converted implicitly) and builds the
  vertex neighbour graph GJK's support function walks. The same Convex is made from numpy
  arrays by ``BVHModelOBBRSS.addVertices`` / ``addTriangles`` and
  ``buildConvexRepresentation(False)``, ~4x cheaper (:class:`CoalShape`). coal can build hulls itself
  (``ConvexBase.convexHull(points, keepTriangles, qhullCommand)``); this checker uses the
  scipy hull of :mod:`tcf.convex` instead, so that the fcl and coal checkers query
  identical polytopes. With outward triangles ``computeVolume()`` is the hull's volume.
- ``coal.collide(geom_a, tf_a, geom_b, tf_b, request, result)`` and ``coal.distance(...)``
  take geometries and ``coal.Transform3s`` directly (request and transforms are copied
  per call, cheaply). Results accumulate: ``distance`` returns the minimum of the new
  distance and the one already in the result, so the reused results are ``clear()``-ed
  before every call.
- ``gjk_tolerance`` (default 1e-6 in coal) makes GJK report gaps of about that size as
  contact; with it, a 1e-6 m gap between parallel faces can even end in an EPA failure
  whose distance is ``-DBL_MAX``. The default here is 1e-8 (see CoalConfig). An EPA
  failure still reported as ``-DBL_MAX`` means touching within tolerance: 0.0.
- ``enable_contact=False``: boolean queries stop at GJK and skip EPA. Nearest points are
  always computed by coal 3 (``enable_nearest_points`` is deprecated and not set).

A checker is not thread-safe (shared request/result/transform objects): use one per thread.
"""

from __future__ import annotations

from typing import Any, Sequence

import coal
import numpy as np

from tcf.errors import ConfigError
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf_coal.config import CoalConfig
from tcf.convex import HullShapes, InvalidShapeError

# coal reports an EPA failure as -DBL_MAX; anything below this is such a failure.
_EPA_FAILED = -1e300
_UNSET = object()


class CoalShape:
    """A convex hull in its own frame, ready for coal queries.

    Attributes:
        vertices: (K, 3) hull vertices in the shape's frame (m), after degenerate padding.
        triangles: (F, 3) outward (counter-clockwise) triangles indexing ``vertices``.
        geometry: the ``coal.Convex``.
        source: (K,) the input row of each vertex (:class:`tcf.convex.HullMesh`), or None.
    """

    __slots__ = ("vertices", "triangles", "geometry", "source")

    def __init__(self, vertices: np.ndarray, triangles: np.ndarray, source: np.ndarray | None = None) -> None:
        self.vertices = vertices
        self.triangles = triangles
        self.source = source
        # The arrays go to C++ in two numpy calls through a BVH model, whose
        # buildConvexRepresentation(False) makes the same Convex(points, triangles) as the
        # StdVec_Vec3s / StdVec_Triangle constructor, from copies; building those vectors one
        # coal.Triangle at a time from Python cost ~4x more. The BVH tree itself is not needed
        # (no endModel) and the model can go: the Convex owns its copies.
        model = coal.BVHModelOBBRSS()
        model.beginModel(len(triangles), len(vertices))
        model.addVertices(np.ascontiguousarray(vertices, dtype=np.float64))
        model.addTriangles(np.ascontiguousarray(triangles, dtype=np.int64))
        model.buildConvexRepresentation(False)
        self.geometry = model.convex

    def __repr__(self) -> str:
        return f"CoalShape({len(self.vertices)} vertices, {len(self.triangles)} triangles)"


class CoalChecker(HullShapes):
    """:class:`tcf.interfaces.collision.CollisionChecker` on coal (see the module notes)."""

    shape_type = CoalShape

    def __init__(self, cfg: CoalConfig) -> None:
        problems = []
        if not (isinstance(cfg.gjk_tolerance, (int, float)) and 0.0 < cfg.gjk_tolerance <= 1e-3):
            problems.append(f"collision.gjk_tolerance must be in (0, 1e-3], got {cfg.gjk_tolerance!r}")
        if not (isinstance(cfg.min_thickness, (int, float)) and 0.0 < cfg.min_thickness < 0.01):
            problems.append(f"collision.min_thickness must be in (0, 0.01) m, got {cfg.min_thickness!r}")
        if not isinstance(cfg.signed_distance, bool):
            problems.append(f"collision.signed_distance must be true or false, got {cfg.signed_distance!r}")
        if problems:
            raise ConfigError("invalid coal config: " + "; ".join(problems), "fix the collision.* values named")
        self.cfg = cfg
        creq = coal.CollisionRequest()
        creq.enable_contact = False
        creq.num_max_contacts = 1
        creq.gjk_tolerance = cfg.gjk_tolerance
        dreq = coal.DistanceRequest()
        dreq.enable_signed_distance = cfg.signed_distance
        dreq.gjk_tolerance = cfg.gjk_tolerance
        self._creq, self._dreq = creq, dreq
        self._cres, self._dres = coal.CollisionResult(), coal.DistanceResult()
        self._ta, self._tb = coal.Transform3s(), coal.Transform3s()

    # shapes: tcf.convex.HullShapes (convex, convex_mesh, convex_like and their batches)

    # errors --------------------------------------------------------------------------
    def _bad_query(self, exc: Exception, a: Any, pose_a: Any, b: Any, pose_b: Any) -> InvalidShapeError:
        for what, value, kind in (("a", a, CoalShape), ("b", b, CoalShape), ("pose_a", pose_a, Pose), ("pose_b", pose_b, Pose)):
            if not isinstance(value, kind):
                return InvalidShapeError(
                    f"coal checker: argument {what} is a {type(value).__name__}, not a {kind.__name__}",
                    "build shapes with this checker's convex() and place them with tcf.pose.Pose",
                )
        return InvalidShapeError(f"coal checker: query failed: {type(exc).__name__}: {exc}")

    def _distance_value(self, d: float) -> float:
        if d < 0.0:
            return 0.0 if (d < _EPA_FAILED or not self.cfg.signed_distance) else d
        return d

    # queries ------------------------------------------------------------------------
    def collide(self, a: CoalShape, pose_a: Pose, b: CoalShape, pose_b: Pose) -> bool:
        """True when the placed shapes intersect (gaps below about ``gjk_tolerance`` m count as contact)."""
        ta, tb, res = self._ta, self._tb, self._cres
        try:  # inlined placement: this is the hot path
            ta.setRotation(pose_a.rotation)
            ta.setTranslation(pose_a.translation)
            tb.setRotation(pose_b.rotation)
            tb.setTranslation(pose_b.translation)
            ga, gb = a.geometry, b.geometry
        except (AttributeError, TypeError, ValueError) as exc:
            raise self._bad_query(exc, a, pose_a, b, pose_b) from None
        res.clear()
        return coal.collide(ga, ta, gb, tb, self._creq, res) > 0

    def distance(self, a: CoalShape, pose_a: Pose, b: CoalShape, pose_b: Pose) -> float:
        """Minimum distance (m) between the placed shapes; <= 0 when they touch or overlap
        (minus the penetration depth when ``signed_distance``, else 0.0)."""
        ta, tb, res = self._ta, self._tb, self._dres
        try:
            ta.setRotation(pose_a.rotation)
            ta.setTranslation(pose_a.translation)
            tb.setRotation(pose_b.rotation)
            tb.setTranslation(pose_b.translation)
            ga, gb = a.geometry, b.geometry
        except (AttributeError, TypeError, ValueError) as exc:
            raise self._bad_query(exc, a, pose_a, b, pose_b) from None
        res.clear()
        d = coal.distance(ga, ta, gb, tb, self._dreq, res)
        return d if d >= 0.0 else self._distance_value(d)

    def _batch(self, pairs: Sequence[tuple[CoalShape, Pose, CoalShape, Pose]], query: Any, req: Any, res: Any, dtype: type) -> np.ndarray:
        """Run ``query`` on each pair; a side's transform is set only when its Pose object changes."""
        ta, tb = self._ta, self._tb
        out = np.empty(len(pairs), dtype=dtype)
        last_a: object = _UNSET  # not None: a None pose must still reach the type check
        last_b: object = _UNSET
        clear = res.clear
        for i, (a, pa, b, pb) in enumerate(pairs):
            try:
                if pa is not last_a:
                    ta.setRotation(pa.rotation)
                    ta.setTranslation(pa.translation)
                    last_a = pa
                if pb is not last_b:
                    tb.setRotation(pb.rotation)
                    tb.setTranslation(pb.translation)
                    last_b = pb
                ga, gb = a.geometry, b.geometry
            except (AttributeError, TypeError, ValueError) as exc:
                raise self._bad_query(exc, a, pa, b, pb) from None
            clear()
            out[i] = query(ga, ta, gb, tb, req, res)
        return out

    def collide_many(self, pairs: Sequence[tuple[CoalShape, Pose, CoalShape, Pose]]) -> np.ndarray:
        """(len(pairs),) bool: :meth:`collide` of each ``(a, pose_a, b, pose_b)``."""
        counts = self._batch(pairs, coal.collide, self._creq, self._cres, np.int64)
        return counts > 0

    def distance_many(self, pairs: Sequence[tuple[CoalShape, Pose, CoalShape, Pose]]) -> np.ndarray:
        """(len(pairs),) float64: :meth:`distance` (m) of each ``(a, pose_a, b, pose_b)``."""
        out = self._batch(pairs, coal.distance, self._dreq, self._dres, np.float64)
        out[out < _EPA_FAILED] = 0.0
        if not self.cfg.signed_distance:
            np.maximum(out, 0.0, out=out)
        return out


def create(cfg: CoalConfig, ctx: BuildContext | None = None) -> CoalChecker:
    """Factory of ``collision/coal`` (called by the registry; ``ctx`` is unused: no randomness)."""
    return CoalChecker(cfg)
