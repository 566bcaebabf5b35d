"""``predictor=physics``: a push simulated in a separate headless PyBullet world of the *perceived* scene.

Before the chosen first push is executed, a private PyBullet client (DIRECT, its own
``p.connect``, nothing shared with the robot backend) is built from what perception knows:

* the table: a static box under the perceived table plane, spanning the seen table outline
  (the convex hull of the table points), so an object pushed past the seen edge falls;
* each object: its convex hull (already extruded down to the table, Fig. 4.29) shrunk by
  ``hull_shrink`` horizontally (touching objects' perceived hulls overlap by the sensor's noise;
  overlapping bodies would be pushed apart at the start), a mass from the hull's volume and
  ``density`` and ``friction`` for every contact: guesses, since nothing more is known;
* the closed gripper: the fingers' collision boxes of :class:`tcf.state.gripper_model.GripperModel`
  (not the palm, which the thesis's push keeps over the object's top), a dynamic body dragged
  by a fixed constraint (50 N at most) from ``descent`` above the pushing pose down to it,
  along the push to its end at ``speed``, and up again.

After ``settle_time`` the objects' motions are classified (:data:`tcf.interfaces.predictor.OUTCOMES`):
``off_table`` (an object left the seen table or fell below it), ``toppled`` (tilted over
``topple_angle``), ``not_moved`` (the target moved less than ``min_progress`` of the planned
length), ``neighbour_moved`` (another object moved more than ``move_threshold``), else
``as_planned``. The robot backend is never asked: the predictor gets no robot
(:func:`tcf.episode_parts.build_episode_parts` builds it without one). Grasps are not simulated
(None). World frame, metres, seconds, kilograms.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from tcf.interfaces.predictor import Prediction, Predictor
from tcf.perception.geometry import plane_basis
from tcf_pybullet.config import PhysicsPredictorConfig


def _quat(rotation: np.ndarray) -> list[float]:
    """(x, y, z, w) of a rotation matrix."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(np.asarray(rotation, float)).as_quat().tolist()


class PhysicsPredictor(Predictor):
    """Simulates pushes in a private PyBullet world of the perceived models (module docstring)."""

    def __init__(self, cfg: PhysicsPredictorConfig | None = None) -> None:
        self.cfg = cfg or PhysicsPredictorConfig()
        self._client: int | None = None

    def _world(self) -> Any:
        import pybullet as p

        if self._client is None:
            self._client = p.connect(p.DIRECT)
        p.resetSimulation(physicsClientId=self._client)
        return p

    def close(self) -> None:
        """Disconnect the private client."""
        if self._client is not None:
            import pybullet as p

            p.disconnect(self._client)
            self._client = None

    def predict(self, action: Any, scene: Any, gripper: Any) -> Prediction | None:
        """The push's predicted outcome; None for an action without ``pushing`` and ``end`` waypoints."""
        poses = dict(action.waypoints)
        if "pushing" not in poses or "end" not in poses or action.obj not in scene.objects:
            return None
        from tcf.state.gripper_model import GripperModel

        t0 = time.perf_counter()
        c = self.cfg
        p = self._world()
        cid = self._client
        n = np.asarray(scene.table.normal, float)
        p.setGravity(*(-9.81 * n), physicsClientId=cid)
        p.setTimeStep(c.time_step, physicsClientId=cid)
        self._table(p, scene)
        bodies = {name: self._object(p, obj, n) for name, obj in scene.objects.items()}
        grip = self._gripper(p, GripperModel(gripper))
        start, end = poses["pushing"], poses["end"]
        above = start.translation + c.descent * n
        orn = _quat(start.rotation)
        p.resetBasePositionAndOrientation(grip, above.tolist(), orn, physicsClientId=cid)
        hold = p.createConstraint(grip, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], above.tolist(), orn,
                                  physicsClientId=cid)
        self._steps(p, 0.1)  # the objects settle on the table before anything is measured
        before = {k: p.getBasePositionAndOrientation(b, physicsClientId=cid) for k, b in bodies.items()}
        for a, b in ((above, start.translation), (start.translation, end.translation),
                     (end.translation, end.translation + c.descent * n)):
            self._drag(p, hold, np.asarray(a, float), np.asarray(b, float), orn)
        self._steps(p, c.settle_time)
        after = {k: p.getBasePositionAndOrientation(b, physicsClientId=cid) for k, b in bodies.items()}
        direction = np.asarray(end.translation - start.translation, float)
        planned = float(np.linalg.norm(direction))
        return self._classify(action.obj, before, after, direction / max(planned, 1e-9), planned, scene,
                              time.perf_counter() - t0)

    # -- the world ------------------------------------------------------------------------
    def _steps(self, p: Any, seconds: float) -> None:
        for _ in range(int(round(seconds / self.cfg.time_step))):
            p.stepSimulation(physicsClientId=self._client)

    def _table(self, p: Any, scene: Any) -> None:
        n = np.asarray(scene.table.normal, float)
        basis = plane_basis(n)
        outline = scene.outline
        if outline is not None:
            lo, hi = outline[1].min(axis=0), outline[1].max(axis=0)
        else:  # no table points: a 1 m square around the objects
            uv = np.array([basis @ o.centroid for o in scene.objects.values()])
            lo, hi = uv.min(axis=0) - 0.5, uv.max(axis=0) + 0.5
        on_plane = -scene.table.coefficients[3] * n  # a point of the plane
        centre_uv = (lo + hi) / 2 - basis @ on_plane
        centre = on_plane + centre_uv @ basis - 0.025 * n
        half = [float((hi - lo)[0] / 2), float((hi - lo)[1] / 2), 0.025]
        rot = np.column_stack([basis[0], basis[1], n])
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self._client)
        body = p.createMultiBody(0, shape, basePosition=centre.tolist(), baseOrientation=_quat(rot),
                                 physicsClientId=self._client)
        p.changeDynamics(body, -1, lateralFriction=self.cfg.friction, physicsClientId=self._client)

    def _object(self, p: Any, obj: Any, n: np.ndarray) -> int:
        from scipy.spatial import ConvexHull

        v = np.asarray(obj.hull_vertices, float)
        centre = v.mean(axis=0)
        local = v - centre
        horizontal = local - np.outer(local @ n, n)
        radius = np.linalg.norm(horizontal, axis=1)
        scale = np.where(radius > 1e-9, np.maximum(1.0 - self.cfg.hull_shrink / np.maximum(radius, 1e-9), 0.5), 1.0)
        local = local - horizontal * (1.0 - scale)[:, None]
        local = local + 0.0005 * n  # a hair above the table: no initial contact impulse
        try:
            volume = float(ConvexHull(local).volume)
        except Exception:  # a flat hull: a thin plate's volume
            volume = float(np.prod(np.ptp(local, axis=0) + 1e-3))
        shape = p.createCollisionShape(p.GEOM_MESH, vertices=local.tolist(), physicsClientId=self._client)
        body = p.createMultiBody(self.cfg.density * volume, shape, basePosition=centre.tolist(),
                                 physicsClientId=self._client)
        p.changeDynamics(body, -1, lateralFriction=self.cfg.friction, physicsClientId=self._client)
        return body

    def _gripper(self, p: Any, model: Any) -> int:
        shapes, positions = [], []
        # The fingers only: the thesis's palm sits a few millimetres over a pushed box's top (Sec. 5.1),
        # and in the simulation a box that tilts a little under the fingers caught on it and toppled.
        for piece in (pc for pc in model.closed if pc.name != "palm"):
            lo, hi = piece.vertices.min(axis=0), piece.vertices.max(axis=0)
            shapes.append(p.createCollisionShape(p.GEOM_BOX, halfExtents=((hi - lo) / 2).tolist(),
                                                 physicsClientId=self._client))
            positions.append(((hi + lo) / 2).tolist())
        body = p.createMultiBody(
            1.0, -1, basePosition=[0, 0, 1], linkMasses=[0.1] * len(shapes), linkCollisionShapeIndices=shapes,
            linkVisualShapeIndices=[-1] * len(shapes), linkPositions=positions,
            linkOrientations=[[0, 0, 0, 1]] * len(shapes), linkInertialFramePositions=[[0, 0, 0]] * len(shapes),
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * len(shapes), linkParentIndices=[0] * len(shapes),
            linkJointTypes=[p.JOINT_FIXED] * len(shapes), linkJointAxis=[[0, 0, 1]] * len(shapes),
            physicsClientId=self._client)
        for link in range(-1, len(shapes)):
            p.changeDynamics(body, link, lateralFriction=self.cfg.friction, physicsClientId=self._client)
        return body

    def _drag(self, p: Any, hold: int, a: np.ndarray, b: np.ndarray, orn: list[float]) -> None:
        """Move the constraint's target from ``a`` to ``b`` (world, m) at ``speed``."""
        steps = max(1, int(np.linalg.norm(b - a) / self.cfg.speed / self.cfg.time_step))
        for k in range(1, steps + 1):
            target = a + (b - a) * k / steps
            p.changeConstraint(hold, target.tolist(), orn, maxForce=50.0, physicsClientId=self._client)
            p.stepSimulation(physicsClientId=self._client)

    # -- the outcome ----------------------------------------------------------------------
    def _classify(self, target: str, before: dict, after: dict, direction: np.ndarray, planned: float,
                  scene: Any, seconds: float) -> Prediction:
        from scipy.spatial.transform import Rotation

        c = self.cfg
        n = np.asarray(scene.table.normal, float)
        moved, off, toppled = {}, [], []
        progress = 0.0
        for name, (pos0, orn0) in before.items():
            pos1, orn1 = after[name]
            d = np.asarray(pos1, float) - np.asarray(pos0, float)
            flat = d - (d @ n) * n
            if np.linalg.norm(flat) > 0.005:
                moved[name] = round(float(np.linalg.norm(flat)), 4)
            if name == target:
                progress = float(flat @ direction)
            inside = scene.inside_table(np.asarray(pos1, float))
            fell = float(scene.table.signed_distance(np.asarray(pos1, float)[None])[0]) < -0.02
            if fell or (inside is not None and inside < 0):
                off.append(name)
            tilt = Rotation.from_quat(orn1) * Rotation.from_quat(orn0).inv()
            z = tilt.apply(n)
            if float(np.arccos(np.clip(z @ n, -1.0, 1.0))) > c.topple_angle:
                toppled.append(name)
        others = [k for k, v in moved.items() if k != target and v > c.move_threshold]
        if off:
            outcome = "off_table"
        elif toppled:
            outcome = "toppled"
        elif progress < c.min_progress * planned:
            outcome = "not_moved"
        elif others:
            outcome = "neighbour_moved"
        else:
            outcome = "as_planned"
        return Prediction(outcome, moved, off, toppled, round(seconds, 4))


def create(cfg: PhysicsPredictorConfig, ctx: Any = None) -> PhysicsPredictor:
    """Factory of ``predictor/physics``."""
    return PhysicsPredictor(cfg)
