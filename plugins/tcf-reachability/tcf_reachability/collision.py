"""Collision model of the arm and its environment for joint-space planning (pinocchio + coal).

Frames and units: environment shapes are in ``world`` (the robot base frame, the URDF root);
lengths are metres, joint values radians in ``ArmModel.joint_names`` order.

How the arm's model is built: pinocchio loads the collision meshes of the robot backend's
URDF (``buildGeomFromUrdf``) and reduces them with the kinematic model (fingers locked at
the gripper's opening). Each link mesh is replaced by its convex hull (``coal`` over Qhull):
the Panda's collision meshes in pybullet_data are already convex approximations (18-260
vertices), and a convex-convex GJK query costs about a microsecond where a BVH mesh query
costs far more. A configuration is checked by ``pinocchio.computeCollisions`` with a
dynamic-AABB-tree broad phase (forward kinematics, placements, AABB culling, GJK, all in
C++): about 15-20 microseconds per configuration, a third of checking every pair.

Pairs checked:
- every moving link (not the fixed base link) against every environment shape (table, bin
  parts, obstacle hulls);
- with ``self_collision``, link pairs that are not on the same or adjacent joints and that
  do not already touch at the home configuration (the URDF's convex approximations of
  neighbouring links overlap).

Clearance: every environment shape is grown by ``padding`` (m) along each axis (Minkowski
sum with a cube of half-side ``padding``), so the arm keeps at least ``padding`` from it
(up to ``padding * sqrt(3)`` at corners). Growing the shapes, rather than coal's per-pair
security margin, keeps the broad phase exact: its AABBs know nothing of that margin.
Obstacle hulls are given as world vertices; degenerate sets (flat, a segment, a point) are
first padded to ``MIN_THICKNESS`` along their thin principal axes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from tcf.errors import PluginError
from tcf_reachability.kinematics import ArmKinematics

MIN_THICKNESS = 1e-3  # degenerate obstacle vertex sets get this thickness (m)


@dataclass(frozen=True)
class EnvBox:
    """An axis-aligned box of the environment: ``size`` full x, y, z extents (m), ``center`` in world."""

    name: str
    size: tuple[float, float, float]
    center: tuple[float, float, float]


_CUBE = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])


def hull_geometry(vertices: np.ndarray, name: str, padding: float = 0.0) -> Any:
    """A ``coal.Convex``: the convex hull of (K, 3) points (m) grown by ``padding`` (m) per axis.

    Degenerate sets are padded to ``MIN_THICKNESS`` first (Qhull needs a 3D set).
    """
    import coal

    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0 or not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: vertices must be a non-empty (K, 3) array of finite points (m), got shape {v.shape}")
    centred = v - v.mean(axis=0)
    _, axes = np.linalg.eigh(centred.T @ centred)
    extent = np.ptp(centred @ axes, axis=0)
    for k in range(3):  # a flat top surface or a few points: give it a thickness, Qhull needs 3D
        if extent[k] < MIN_THICKNESS:
            offset = 0.5 * MIN_THICKNESS * axes[:, k]
            v = np.concatenate([v + offset, v - offset])
    hull = _qhull(v)
    if padding > 0:  # Minkowski sum with the cube [-padding, padding]^3 (of the hull's vertices)
        v = (v[hull.vertices][:, None, :] + padding * _CUBE[None]).reshape(-1, 3)
        hull = _qhull(v)
    keep = hull.vertices
    remap = np.empty(len(v), dtype=np.int64)
    remap[keep] = np.arange(len(keep))
    tris = remap[hull.simplices]
    pts = v[keep]
    # Outward winding (Qhull's is arbitrary), as coal expects for its neighbour graph.
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), hull.equations[:, :3]) < 0.0
    tris[inward] = tris[inward][:, ::-1]
    points = coal.StdVec_Vec3s()
    points.extend([np.asarray(p, float) for p in pts])
    triangles = coal.StdVec_Triangle()
    triangles.extend([coal.Triangle(int(i), int(j), int(k)) for i, j, k in tris])
    return coal.Convex(points, triangles)


def _qhull(v: np.ndarray) -> ConvexHull:
    try:
        return ConvexHull(v)
    except QhullError:
        return ConvexHull(v, qhull_options="QJ")  # nearly degenerate: joggle the input


def _link_name(geometry_name: str) -> str:
    """``panda_link3_0`` (pinocchio's name of a link's first collision shape) -> ``panda_link3``."""
    return re.sub(r"_\d+$", "", geometry_name)


class ArmCollisionModel:
    """Collision queries of the arm at a joint configuration against the arm itself and the environment.

    Attributes:
        kinematics: the arm (with its collision geometry).
        padding: clearance (m) the arm keeps from the environment (each shape grown by it).
        self_pairs: the link pairs checked for self-collision, by name.
    """

    def __init__(self, kinematics: ArmKinematics, padding: float = 0.01, self_collision: bool = True) -> None:
        import coal  # noqa: F401  (the geometry types below are coal's)
        import pinocchio as pin

        if kinematics.geometry is None:
            raise PluginError("reachability: ArmCollisionModel needs ArmKinematics(with_geometry=True)")
        self.kinematics = kinematics
        self.padding = float(padding)
        self._pin = pin
        self._arm: list[Any] = []
        for go in kinematics.geometry.geometryObjects:
            shape = go.geometry
            if hasattr(shape, "buildConvexHull"):  # a mesh (BVH): its convex hull
                shape.buildConvexHull(False, "Qt")
                shape = shape.convex
            self._arm.append(
                pin.GeometryObject(_link_name(go.name), go.parentJoint, go.parentFrame, go.placement, shape)
            )
        self._boxes: list[EnvBox] = []
        self._hulls: list[Any] = []
        self.self_pairs: list[tuple[str, str]] = []
        self._self_idx: list[tuple[int, int]] = []
        if self_collision:
            self._self_idx = self._self_pairs(kinematics.arm.home)
            self.self_pairs = [(self._arm[i].name, self._arm[j].name) for i, j in self._self_idx]
        self._build()

    # environment -------------------------------------------------------------------
    def set_environment(self, boxes: Sequence[EnvBox], hulls: Sequence[np.ndarray] | None = None) -> None:
        """Replace the environment: ``boxes`` (world, axis-aligned) and obstacle hulls ((K, 3) world vertices)."""
        self._boxes = list(boxes)
        if hulls is not None:
            self._hulls = [hull_geometry(h, f"obstacle {k}", self.padding) for k, h in enumerate(hulls)]
        self._build()

    @property
    def boxes(self) -> list[EnvBox]:
        """The environment's boxes (table, bin parts)."""
        return list(self._boxes)

    @property
    def num_obstacles(self) -> int:
        """How many obstacle hulls are in the environment."""
        return len(self._hulls)

    def _self_pairs(self, home: np.ndarray) -> list[tuple[int, int]]:
        """Non-adjacent link pairs that are apart at ``home`` (touching there = the model's overlap)."""
        pin = self._pin
        candidates = []
        for i in range(len(self._arm)):
            for j in range(i + 1, len(self._arm)):
                if abs(self._arm[i].parentJoint - self._arm[j].parentJoint) > 1:
                    candidates.append((i, j))
        gm = pin.GeometryModel()
        for go in self._arm:
            gm.addGeometryObject(go)
        for i, j in candidates:
            gm.addCollisionPair(pin.CollisionPair(i, j))
        gd = pin.GeometryData(gm)
        data = self.kinematics.model.createData()
        pin.computeCollisions(self.kinematics.model, data, gm, gd, self.kinematics.to_pin(home), False)
        return [c for k, c in enumerate(candidates) if not gd.collisionResults[k].isCollision()]

    def _build(self) -> None:
        """(Re)build the pinocchio GeometryModel/Data with the arm, the environment and the pairs."""
        import coal

        pin = self._pin
        gm = pin.GeometryModel()
        for go in self._arm:
            gm.addGeometryObject(go)
        env: list[int] = []
        for box in self._boxes:
            shape = coal.Box(*(np.asarray(box.size, float) + 2.0 * self.padding))
            placement = pin.SE3(np.eye(3), np.asarray(box.center, float))
            env.append(gm.addGeometryObject(pin.GeometryObject(box.name, 0, 0, placement, shape)))
        for k, shape in enumerate(self._hulls):
            env.append(gm.addGeometryObject(pin.GeometryObject(f"obstacle {k}", 0, 0, pin.SE3.Identity(), shape)))
        for i, go in enumerate(self._arm):
            if go.parentJoint == 0:
                continue  # the fixed base never moves: a base/environment overlap would block everything
            for e in env:
                gm.addCollisionPair(pin.CollisionPair(i, e))
        for i, j in self._self_idx:
            gm.addCollisionPair(pin.CollisionPair(i, j))
        gd = pin.GeometryData(gm)
        for request in gd.collisionRequests:
            request.security_margin = 0.0  # clearance is in the grown shapes (exact broad phase)
            request.enable_contact = False  # boolean answers: GJK only, no EPA
        self._gm, self._gd = gm, gd
        self._data = self.kinematics.model.createData()
        # Holds references to gm and gd, which live as long as it (attributes of self).
        self._broad_phase = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(self.kinematics.model, gm, gd)

    # queries -----------------------------------------------------------------------
    def in_collision(self, q: np.ndarray) -> bool:
        """True when the arm at joints ``q`` (rad) collides with anything checked (environment padded)."""
        return bool(
            self._pin.computeCollisions(
                self.kinematics.model, self._data, self._broad_phase, self.kinematics.to_pin(q), True
            )
        )

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Every colliding pair at ``q`` (rad), as (arm link, other) names (every pair, no broad phase)."""
        pin = self._pin
        pin.computeCollisions(self.kinematics.model, self._data, self._gm, self._gd, self.kinematics.to_pin(q), False)
        names = [go.name for go in self._gm.geometryObjects]
        return [
            (names[p.first], names[p.second])
            for k, p in enumerate(self._gm.collisionPairs)
            if self._gd.collisionResults[k].isCollision()
        ]

    def link_vertices(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """World vertices (m) of every arm link's convex hull at ``q`` (rad), for tests and drawings."""
        pin = self._pin
        model = self.kinematics.model
        pin.forwardKinematics(model, self._data, self.kinematics.to_pin(q))
        gm = pin.GeometryModel()
        for go in self._arm:
            gm.addGeometryObject(go)
        gd = pin.GeometryData(gm)
        pin.updateGeometryPlacements(model, self._data, gm, gd)
        out = {}
        for go, m in zip(self._arm, gd.oMg):
            pts = np.array([go.geometry.points(i) for i in range(go.geometry.num_points)])
            out[go.name] = pts @ m.rotation.T + m.translation
        return out
