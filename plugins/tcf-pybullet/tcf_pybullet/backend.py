"""The PyBullet robot backend: a Franka Panda (7-DoF arm + parallel gripper) at a table.

Frames and units: every pose is in ``world``, the robot base frame (z up); metres,
radians, seconds, kilograms. The engine runs in DIRECT mode with its own physics client,
so several instances coexist in one process; stepping is fixed-step and deterministic.

Tool frame and gripper model (measured at start-up from the Panda's collision meshes, in
``panda_hand``; values for the stock ``franka_panda/panda.urdf`` of pybullet_data):

- The tool frame has the orientation of ``panda_hand``: z is the approach direction (out
  of the palm) and y the closing direction (the finger joints slide along +-y). Its origin
  is the closing point: midway between the two inner finger faces, at mid-height of the
  pads. A pad is the flat inner face of a finger hull (the vertices within 1 mm of the
  face closest to the other finger); it spans z = 0.0946..0.1121 m in ``panda_hand``, so
  ``tool_offset`` = translation (0, 0, 0.1034) m, identity rotation. The fingertips are
  8.8 mm beyond the tool origin along z.
- Opening: each finger joint value is (nearly) the distance of its inner face from the
  closing point, so the width between the pads is ``q1 + q2 + width_offset``, with the
  offset measured from the hulls (-0.27 mm: the hulls reach 0.13 mm past the joint frames).
  The two fingers are coupled (q1 = q2) as in the real hand. The Panda opens 8 cm; the
  finger travel is limited so the pads open to ``opening_width`` at most (7 cm by default,
  the thesis gripper) and the simulated gripper is what GripperParams describes.
  ``closing_width`` (3 cm) is the thesis model's closed width, used by the planner's
  gripper model; the Panda fingers themselves close fully (to 0).
- :class:`GripperParams` from the Panda's geometry: ``finger_width`` = finger extent along
  x (across the closing direction) = 0.021 m; ``finger_thickness`` = finger extent along
  y (closing direction) at its root = 0.027 m; ``finger_height`` = length of the finger
  protruding from the hand's body along z = 0.046 m (close to the thesis's 4.5 cm);
  ``palm_width`` / ``palm_depth`` / ``palm_height`` = the hand body's extents along y / x /
  z = 0.204 / 0.063 / 0.092 m.

Grasping is by friction by default (``grasp_mode="friction"``): the fingers squeeze the
object with ``gripper_force`` per finger and friction holds it. ``grasp_mode="constraint"``
adds a fixed joint between the hand and the object the fingers close on (explicit option).
"""

from __future__ import annotations

import hashlib
import logging
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as p
import pybullet_data

from tcf.camera import CameraSpec, RenderedFrame
from tcf.errors import RobotError, SceneError
from tcf.gripper import GripperParams
from tcf.interfaces.robot import ArmModel, TrajectoryResult
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.scenes.spec import ObjectSpec, SceneSpec
# The texture generator is tcf's (shared with the other backends, so a body gets the same image in
# every engine); procedural_texture and texture_size stay importable from here.
from tcf.textures import body_texture, procedural_texture, texture_size  # noqa: F401
from tcf.trajectory import checked_waypoints, follow_joint_path
from tcf_pybullet.config import PybulletConfig

log = logging.getLogger(__name__)

ARM_JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
FINGER_JOINTS = ["panda_finger_joint1", "panda_finger_joint2"]  # +y (left) and -y (right) in panda_hand
HAND_LINK = "panda_hand"
PAD_TOLERANCE = 1e-3  # hull vertices this close to a finger's inner face belong to its pad (m)


class SceneLoadError(RobotError, SceneError):
    """A scene object cannot be built (bad shape, missing mesh): both a robot and a scene error."""


def create(cfg: PybulletConfig, ctx: BuildContext | None = None) -> PybulletRobot:
    """Registry factory: a connected PyBullet world with the Panda at home and no scene yet."""
    return PybulletRobot(cfg, ctx)


def _resolve_urdf(urdf: str) -> str:
    """Absolute path of the arm's URDF: absolute as given, else inside pybullet_data."""
    path = urdf if os.path.isabs(urdf) else os.path.join(pybullet_data.getDataPath(), urdf)
    path = os.path.abspath(path)
    if not os.path.isfile(path):
        raise RobotError(
            f"pybullet robot: URDF {path!r} does not exist",
            "set robot.urdf to a file inside pybullet_data (e.g. franka_panda/panda.urdf) or an absolute path",
        )
    return path


class PybulletRobot:
    """A Franka Panda, a table, a bin and the scene's objects in a PyBullet DIRECT world.

    Implements :class:`tcf.interfaces.robot.RobotBackend`. Poses are in ``world`` (the robot
    base frame), joint values in rad, widths in m, times in simulated seconds.
    """

    arm: ArmModel

    def __init__(self, cfg: PybulletConfig, ctx: BuildContext | None = None) -> None:
        self.cfg = cfg
        self.ctx = ctx or BuildContext()
        self._cid: int | None = None
        self._urdf = _resolve_urdf(cfg.urdf)
        cid = p.connect(p.DIRECT)
        if cid < 0:
            raise RobotError("pybullet robot: p.connect(p.DIRECT) failed", "check the pybullet installation")
        self._cid = cid
        self._c = {"physicsClientId": cid}
        self._scene: SceneSpec | None = None
        self._objects: dict[str, int] = {}
        self._body_names: dict[int, str] = {}
        self._body_materials: dict[int, str] = {}
        self._steps = 0
        self._grasp_constraint: int | None = None
        self._arm_model: ArmModel | None = None
        self._reset_world()

    # ------------------------------------------------------------------------------------
    # world construction
    # ------------------------------------------------------------------------------------
    def _reset_world(self) -> None:
        """Empty the world and load the arm at home (gripper open); sim_time restarts at 0."""
        c = self._c
        p.resetSimulation(**c)
        p.setPhysicsEngineParameter(
            fixedTimeStep=self.cfg.time_step,
            numSolverIterations=self.cfg.solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,  # contact order independent of memory layout: reproducible runs
            **c,
        )
        p.setGravity(*self.cfg.gravity, **c)
        self._objects = {}
        self._body_names = {}
        self._body_materials = {}
        self._grasp_constraint = None
        self._steps = 0

        quat = Pose.from_rpy(np.zeros(3), self.cfg.base_rpy).quat_xyzw
        try:
            # No self-collision: the Panda's adjacent hulls overlap, and planning keeps the arm clear.
            self._robot = p.loadURDF(self._urdf, self.cfg.base_position, quat, useFixedBase=True, **c)
        except p.error as exc:
            raise RobotError(f"pybullet robot: loading {self._urdf!r} failed: {exc}") from exc
        self._body_names[self._robot] = "robot"
        joints: dict[str, int] = {}
        links: dict[str, int] = {}
        for j in range(p.getNumJoints(self._robot, **c)):
            info = p.getJointInfo(self._robot, j, **c)
            joints[info[1].decode()] = j
            links[info[12].decode()] = j
        missing = [n for n in ARM_JOINTS + FINGER_JOINTS if n not in joints] + (
            [HAND_LINK] if HAND_LINK not in links else []
        )
        if missing:
            raise RobotError(f"pybullet robot: {self._urdf!r} has no joint/link {', '.join(missing)}",
                             "use a Franka Panda URDF (pybullet_data franka_panda/panda.urdf)")
        self._arm_idx = [joints[n] for n in ARM_JOINTS]
        self._finger_idx = [joints[n] for n in FINGER_JOINTS]
        self._hand_idx = links[HAND_LINK]
        if self._arm_model is None:  # geometry is measured once, from the freshly loaded URDF
            self._arm_model = self._measure_arm()
            self.arm = self._arm_model

        # Limit the finger travel to the configured opening: the simulated gripper is then
        # exactly what GripperParams(opening_width) describes.
        finger_upper = self._finger_q(self.cfg.opening_width)
        for j in self._finger_idx:
            p.changeDynamics(
                self._robot,
                j,
                jointLowerLimit=0.0,
                jointUpperLimit=finger_upper,
                lateralFriction=self.cfg.finger_friction,
                spinningFriction=self.cfg.finger_spinning_friction,
                frictionAnchor=1,
                **c,
            )
        if self.cfg.finger_coupling:
            # The Franka hand's fingers are coupled mechanically (a mimic joint in the URDF,
            # which PyBullet ignores): a gear constraint keeps q1 = q2, so a squeezed object is
            # centred between the pads instead of drifting along the closing direction.
            gear = p.createConstraint(
                self._robot, self._finger_idx[0], self._robot, self._finger_idx[1],
                p.JOINT_GEAR, [1, 0, 0], [0, 0, 0], [0, 0, 0], **c,
            )
            p.changeConstraint(gear, gearRatio=-1, erp=0.1, maxForce=self.cfg.finger_coupling_force, **c)
        home = np.asarray(self.cfg.home, float)
        for j, q in zip(self._arm_idx, home):
            p.resetJointState(self._robot, j, float(q), 0.0, **c)
        for j in self._finger_idx:
            p.resetJointState(self._robot, j, finger_upper, 0.0, **c)
        self._command_arm(home, np.zeros(7))
        self._command_fingers(finger_upper)

    def _measure_arm(self) -> ArmModel:
        """Build the ArmModel: limits from PyBullet, tool frame and gripper from the finger/hand hulls."""
        c = self._c
        lower = np.array([p.getJointInfo(self._robot, j, **c)[8] for j in self._arm_idx])
        upper = np.array([p.getJointInfo(self._robot, j, **c)[9] for j in self._arm_idx])
        home = np.asarray(self.cfg.home, float)
        if np.any(home < lower) or np.any(home > upper):
            raise RobotError(
                f"pybullet robot: home {home.tolist()} is outside the joint limits "
                f"[{lower.round(4).tolist()}, {upper.round(4).tolist()}]",
                "fix robot.home",
            )
        world_T_hand = self._link_frame(self._hand_idx)
        hand_T_world = world_T_hand.inverse()
        left = hand_T_world.apply(self._hull_world(self._finger_idx[0]))
        right = hand_T_world.apply(self._hull_world(self._finger_idx[1]))
        palm = hand_T_world.apply(self._hull_world(self._hand_idx))
        q_left, q_right = (p.getJointState(self._robot, j, **c)[0] for j in self._finger_idx)

        # The inner faces: the left finger (+y) faces -y, the right finger faces +y.
        y_in_left, y_in_right = left[:, 1].min(), right[:, 1].max()
        pad_l = left[left[:, 1] < y_in_left + PAD_TOLERANCE]
        pad_r = right[right[:, 1] > y_in_right - PAD_TOLERANCE]
        z_lo = max(pad_l[:, 2].min(), pad_r[:, 2].min())
        z_hi = min(pad_l[:, 2].max(), pad_r[:, 2].max())
        closing_point = np.array(
            [
                0.5 * (0.5 * (pad_l[:, 0].min() + pad_l[:, 0].max()) + 0.5 * (pad_r[:, 0].min() + pad_r[:, 0].max())),
                0.5 * (y_in_left + y_in_right),
                0.5 * (z_lo + z_hi),
            ]
        )
        # Width between the pads = q_left + q_right + this (-0.27 mm for the stock Panda).
        self._width_offset = float((y_in_left - y_in_right) - (q_left + q_right))
        self._tool_offset = Pose(np.eye(3), closing_point, HAND_LINK, "tool")
        fingers = np.vstack([left, right])
        tip = fingers[:, 2].max()
        self._pad_span = (float(z_lo), float(z_hi))
        gripper = GripperParams(
            opening_width=self.cfg.opening_width,
            closing_width=self.cfg.closing_width,
            finger_width=float(np.ptp(left[:, 0])),
            finger_thickness=float(np.ptp(left[:, 1])),
            finger_height=float(tip - palm[:, 2].max()),
            closing_point_to_tip=float(tip - closing_point[2]),
            palm_width=float(np.ptp(palm[:, 1])),
            palm_height=float(np.ptp(palm[:, 2])),
            palm_depth=float(np.ptp(palm[:, 0])),
        )
        return ArmModel(
            urdf_path=self._urdf,
            joint_names=list(ARM_JOINTS),
            lower=lower,
            upper=upper,
            home=home.copy(),
            ee_link=HAND_LINK,
            tool_offset=self._tool_offset,
            gripper=gripper,
        )

    def _hull_world(self, link: int) -> np.ndarray:
        """(N, 3) vertices (m, world) of the collision hull of one robot link."""
        c = self._c
        _, verts = p.getMeshData(self._robot, link, **c)
        # getMeshData gives vertices in the link's inertial (centre-of-mass) frame.
        pos, orn = p.getLinkState(self._robot, link, computeForwardKinematics=True, **c)[:2]
        return Pose.from_quat(pos, orn).apply(np.asarray(verts, float))

    def _link_frame(self, link: int, child: str = HAND_LINK) -> Pose:
        """Pose (world <- URDF link frame ``child``) of a robot link, from forward kinematics."""
        st = p.getLinkState(self._robot, link, computeForwardKinematics=True, **self._c)
        return Pose.from_quat(st[4], st[5], "world", child)

    def load_scene(self, scene: SceneSpec) -> None:
        """Build the table, the bin and the objects of ``scene`` (world frame), replacing any
        previous scene, with the arm at home and the gripper open; the objects then settle for
        ``load_settle_time`` s of simulated time and ``sim_time`` restarts at 0.

        On an error (:class:`RobotError`, naming the object and the fix) the world is left
        empty (arm at home, no scene), never half built.
        """
        self._check_open()
        self._scene = None
        try:
            self._reset_world()
            self._build_scene(scene)
        except BaseException:
            self._scene = None
            self._reset_world()
            raise
        self._scene = scene
        self._step_n(int(round(self.cfg.load_settle_time / self.cfg.time_step)))
        self._steps = 0

    def _build_scene(self, scene: SceneSpec) -> None:
        """Create the table, bin and object bodies of ``scene`` in the (empty) world."""
        c = self._c
        t = scene.table
        if len(t.size) != 2 or len(t.center) != 2 or min(t.size) <= 0 or t.thickness <= 0:
            raise SceneLoadError(f"scene {scene.name!r}: table size {t.size}, center {t.center}, "
                                 f"thickness {t.thickness} are not a valid block", "use positive sizes in m")
        half = [t.size[0] / 2, t.size[1] / 2, t.thickness / 2]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, **c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(t.color), **c)
        table = p.createMultiBody(0.0, col, vis, [t.center[0], t.center[1], t.height - t.thickness / 2], **c)
        p.changeDynamics(table, -1, lateralFriction=t.friction, **c)
        self._texture(table, "table", list(t.color), max(t.size))
        self._body_names[table] = "table"
        self._body_materials[table] = t.material
        bin_body = self._make_bin(scene)
        self._texture(bin_body, "bin", list(scene.bin.color), max(scene.bin.size))
        self._body_names[bin_body] = "bin"

        for obj in scene.objects:
            if obj.name in self._objects or obj.name in ("table", "bin", "robot"):
                raise SceneLoadError(f"scene {scene.name!r}: object name {obj.name!r} is used twice or reserved",
                                     "give every object a unique name")
            body = self._make_object(obj)
            self._texture(body, obj.name, list(obj.color), max(obj.size) if obj.shape != "mesh" else 0.1)
            self._objects[obj.name] = body
            self._body_names[body] = obj.name
            self._body_materials[body] = obj.material

    def _texture(self, body: int, name: str, rgba: list[float], extent: float) -> None:
        """Give ``body`` its procedural texture (see ``PybulletConfig.textures``): the PNG is made once
        per (seed, name, colour, size, contrast) and cached; the visual colour becomes white with the
        body's alpha, since TinyRenderer multiplies the texture by it. No-op when textures are off."""
        cfg = self.cfg
        if not cfg.textures or cfg.texture_contrast <= 0:
            return
        import cv2

        texture = body_texture(name, rgba, extent, seed=cfg.texture_seed, contrast=cfg.texture_contrast,
                               feature=cfg.texture_feature, texel=cfg.texture_texel, max_size=cfg.texture_max_size)
        digest = hashlib.sha1(texture.key.encode()).hexdigest()[:16]
        folder = Path(cfg.texture_dir) if cfg.texture_dir else Path(tempfile.gettempdir()) / f"tcf-textures-{os.getuid()}"
        path = folder / f"{digest}.png"
        if not path.is_file():
            tex = texture.image()
            try:
                folder.mkdir(parents=True, exist_ok=True)
                tmp = folder / f".{digest}.{os.getpid()}.png"
                if not cv2.imwrite(str(tmp), cv2.cvtColor(tex, cv2.COLOR_RGB2BGR)):
                    raise OSError(f"cv2.imwrite failed for {tmp}")
                os.replace(tmp, path)  # atomic: concurrent processes write the same bytes
            except OSError as exc:
                raise RobotError(
                    f"pybullet robot: cannot write the texture of {name!r} into {folder}: {exc}",
                    "set robot.texture_dir to a writable folder, or robot.textures=false",
                ) from exc
        c = self._c
        try:
            tid = p.loadTexture(str(path), **c)
            p.changeVisualShape(body, -1, textureUniqueId=tid, rgbaColor=[1.0, 1.0, 1.0, float(rgba[3])], **c)
        except p.error as exc:  # e.g. a mesh without texture coordinates: keep its flat colour
            log.debug("pybullet robot: no texture on %s: %s", name, exc)

    def _make_bin(self, scene: SceneSpec) -> int:
        """A static open box: a floor and four walls, rim at ``rim_height`` (one body)."""
        b = scene.bin
        sx, sy, depth = b.size
        w = b.wall
        if w <= 0 or sx <= 2 * w or sy <= 2 * w or depth <= w:
            raise SceneLoadError(f"scene {scene.name!r}: bin size {b.size} with wall {w} m is not an open box")
        h = depth - w  # wall height above the floor
        zc = b.rim_height - h / 2
        halves = [
            [sx / 2, sy / 2, w / 2],  # floor
            [w / 2, sy / 2, h / 2],  # -x / +x walls
            [w / 2, sy / 2, h / 2],
            [sx / 2 - w, w / 2, h / 2],  # -y / +y walls (between the x walls)
            [sx / 2 - w, w / 2, h / 2],
        ]
        centres = [
            [0, 0, b.rim_height - depth + w / 2],
            [-(sx - w) / 2, 0, zc],
            [(sx - w) / 2, 0, zc],
            [0, -(sy - w) / 2, zc],
            [0, (sy - w) / 2, zc],
        ]
        c = self._c
        col = p.createCollisionShapeArray(
            [p.GEOM_BOX] * 5, halfExtents=halves, collisionFramePositions=centres, **c
        )
        vis = p.createVisualShapeArray([p.GEOM_BOX] * 5, halfExtents=halves, visualFramePositions=centres, **c)
        body = p.createMultiBody(0.0, col, vis, [b.center[0], b.center[1], 0.0], **c)
        p.changeVisualShape(body, -1, rgbaColor=list(b.color), **c)
        return body

    def _make_object(self, obj: ObjectSpec) -> int:
        """One dynamic body from an ObjectSpec; its frame is the centre of its bounding box."""
        c = self._c
        size = [float(s) for s in obj.size]
        if len(size) != 3 or min(size) <= 0:
            raise SceneLoadError(f"object {obj.name!r}: size {obj.size} must be 3 positive lengths (m)")
        if obj.mass <= 0:
            raise SceneLoadError(f"object {obj.name!r}: mass {obj.mass} kg must be positive")
        rgba = list(obj.color)
        offset = [0.0, 0.0, 0.0]
        try:
            if obj.shape == "box":
                half = [s / 2 for s in size]
                col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, **c)
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, **c)
            elif obj.shape == "cylinder":
                if abs(size[0] - size[1]) > 1e-9:
                    raise SceneLoadError(
                        f"object {obj.name!r}: a cylinder's size is (diameter, diameter, height), got {obj.size}",
                        "give the same diameter twice",
                    )
                col = p.createCollisionShape(p.GEOM_CYLINDER, radius=size[0] / 2, height=size[2], **c)
                vis = p.createVisualShape(p.GEOM_CYLINDER, radius=size[0] / 2, length=size[2], rgbaColor=rgba, **c)
            elif obj.shape == "mesh":
                path = os.path.abspath(obj.mesh) if obj.mesh else ""
                if not obj.mesh or not os.path.isfile(path):
                    raise SceneLoadError(
                        f"object {obj.name!r}: mesh file {obj.mesh!r} does not exist"
                        + (f" (resolved to {path})" if obj.mesh else ""),
                        "set the object's `mesh` to an existing .obj/.stl file",
                    )
                # Centre the body frame on the scaled mesh's bounding box (the spec's `position`).
                probe = p.createCollisionShape(p.GEOM_MESH, fileName=path, meshScale=size, **c)
                tmp = p.createMultiBody(0.0, probe, -1, [0, 0, 0], **c)
                lo, hi = p.getAABB(tmp, -1, **c)
                p.removeBody(tmp, **c)
                offset = [-(a + b) / 2 for a, b in zip(lo, hi)]
                col = p.createCollisionShape(
                    p.GEOM_MESH, fileName=path, meshScale=size, collisionFramePosition=offset, **c
                )
                vis = p.createVisualShape(
                    p.GEOM_MESH, fileName=path, meshScale=size, visualFramePosition=offset, rgbaColor=rgba, **c
                )
            else:
                raise SceneLoadError(f"object {obj.name!r}: unknown shape {obj.shape!r}", "use box, cylinder or mesh")
        except p.error as exc:
            raise RobotError(f"object {obj.name!r}: PyBullet could not build its {obj.shape} shape: {exc}") from exc
        if col < 0 or vis < 0:
            raise RobotError(f"object {obj.name!r}: PyBullet could not build its {obj.shape} shape ({obj.mesh or size})")
        quat = Pose.from_rpy(np.zeros(3), obj.rpy).quat_xyzw
        body = p.createMultiBody(obj.mass, col, vis, list(obj.position), list(quat), **c)
        p.changeDynamics(
            body,
            -1,
            lateralFriction=obj.friction,
            spinningFriction=self.cfg.object_spinning_friction,
            rollingFriction=self.cfg.object_rolling_friction,
            **c,
        )
        return body

    # ------------------------------------------------------------------------------------
    # control and stepping
    # ------------------------------------------------------------------------------------
    def _command_arm(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Position-control the 7 arm joints towards ``q`` (rad) with feed-forward ``qd`` (rad/s)."""
        p.setJointMotorControlArray(
            self._robot,
            self._arm_idx,
            p.POSITION_CONTROL,
            targetPositions=[float(v) for v in q],
            targetVelocities=[float(v) for v in qd],
            forces=list(self.cfg.joint_forces),
            positionGains=[self.cfg.position_gain] * 7,
            velocityGains=[self.cfg.velocity_gain] * 7,
            **self._c,
        )

    def _command_fingers(self, q_finger: float) -> None:
        """Drive both finger joints to ``q_finger`` (m each) with the gripper force limit."""
        for j in self._finger_idx:
            p.setJointMotorControl2(
                self._robot,
                j,
                p.POSITION_CONTROL,
                targetPosition=q_finger,
                force=self.cfg.gripper_force,
                maxVelocity=self.cfg.gripper_velocity,
                **self._c,
            )

    def _step_n(self, n: int) -> None:
        for _ in range(max(int(n), 0)):
            p.stepSimulation(**self._c)
        self._steps += max(int(n), 0)
        self._drop_fallen()

    def _drop_fallen(self) -> None:
        """Remove objects that fell off the table (they are no longer in the scene)."""
        if self._scene is None:
            return
        floor = self._scene.table.height - self.cfg.remove_below
        for name, body in list(self._objects.items()):
            z = p.getBasePositionAndOrientation(body, **self._c)[0][2]
            if z < floor:
                log.info("object %s fell below z=%.3f m and leaves the scene", name, floor)
                if self._grasp_constraint is not None:
                    self._release_constraint()
                p.removeBody(body, **self._c)
                del self._objects[name]
                del self._body_names[body]
                self._body_materials.pop(body, None)

    def step(self, duration: float) -> None:
        """Advance the simulation by ``duration`` s (rounded to whole steps) with the current commands."""
        self._check_open()
        self._step_n(int(round(max(duration, 0.0) / self.cfg.time_step)))

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the last ``load_scene`` (or since start-up)."""
        return self._steps * self.cfg.time_step

    def joint_positions(self) -> np.ndarray:
        """Current arm joint values (rad), in ``arm.joint_names`` order, shape (7,)."""
        self._check_open()
        return np.array([s[0] for s in p.getJointStates(self._robot, self._arm_idx, **self._c)])

    def tool_pose(self) -> Pose:
        """Current tool-frame pose (``world`` <- ``tool``): hand link frame composed with ``arm.tool_offset``."""
        self._check_open()
        return self._link_frame(self._hand_idx) @ self._tool_offset

    def execute_trajectory(self, waypoints: np.ndarray, duration: float) -> TrajectoryResult:
        """Follow (K, 7) joint waypoints (rad) from the current configuration over ``duration`` s.

        The path is piecewise linear in joint space through the waypoints, timed by one
        minimum-jerk profile over its whole length (smooth start and stop, no stop at the
        waypoints). When ``duration`` would exceed ``max_joint_velocity`` it is lengthened
        (said in ``message``). After the nominal time the last waypoint is held for at most
        ``settle_timeout`` s until the error is within ``reach_tolerance``. The gripper keeps
        its command; objects react physically. ``final_error`` is max |q - q_goal| (rad) and
        ``duration`` the simulated time used (s).
        """
        self._check_open()
        wp = checked_waypoints(waypoints, self.arm, "pybullet")
        return follow_joint_path(
            self.joint_positions(), wp, duration, self.cfg.time_step, self.cfg.max_joint_velocity,
            self.cfg.reach_tolerance, self.cfg.settle_timeout, self._command_arm, lambda: self._step_n(1),
            self.joint_positions,
        )

    # ------------------------------------------------------------------------------------
    # gripper
    # ------------------------------------------------------------------------------------
    def _finger_q(self, width: float) -> float:
        """Finger joint value (m, each finger) that puts the pads ``width`` (m) apart."""
        return float(max((width - self._width_offset) / 2.0, 0.0))

    def gripper_width(self) -> float:
        """Current distance between the finger pads (m)."""
        self._check_open()
        q = [s[0] for s in p.getJointStates(self._robot, self._finger_idx, **self._c)]
        return float(q[0] + q[1] + self._width_offset)

    def set_gripper(self, width: float) -> float:
        """Move the fingers towards ``width`` (m, clipped to [0, opening_width]); return the width reached.

        Each finger is position-controlled with the force limit ``gripper_force`` and speed
        ``gripper_velocity``; physics steps until the fingers stop or ``gripper_timeout``.
        Closing on an object stops at the object, so the width returned is then larger than
        the one asked. The arm holds its last command meanwhile.
        """
        self._check_open()
        target = float(np.clip(width, 0.0, self.cfg.opening_width))
        opening = target > self.gripper_width() + 1e-4
        if opening and self._grasp_constraint is not None:
            self._release_constraint()
        self._command_fingers(self._finger_q(target))
        max_steps = int(round(self.cfg.gripper_timeout / self.cfg.time_step))
        still, prev = 0, self.gripper_width()
        for k in range(max_steps):
            self._step_n(1)
            w = self.gripper_width()
            # Settled: within 0.1 mm of the target, or not moving (blocked by an object) for 50 ms.
            still = still + 1 if abs(w - prev) < 2e-5 else 0
            prev = w
            if k > 10 and (abs(w - target) < 1e-4 or still * self.cfg.time_step >= 0.05):
                break
        if not opening and self.cfg.grasp_mode == "constraint":
            self._attach_grasped()
        return self.gripper_width()

    def _attach_grasped(self) -> None:
        """grasp_mode="constraint": weld the object both fingers touch to the hand."""
        if self._grasp_constraint is not None:
            return
        c = self._c
        touching = []
        for body in self._objects.values():
            fingers = {
                cp[3]
                for cp in p.getContactPoints(self._robot, body, **c)
                if cp[3] in self._finger_idx
            }
            if len(fingers) == 2:
                touching.append(body)
        if not touching:
            return
        body = touching[0]
        pos, orn = p.getBasePositionAndOrientation(body, **c)
        # The constraint's parent frame is relative to the hand link's centre of mass.
        com = p.getLinkState(self._robot, self._hand_idx, **c)
        world_T_com = Pose.from_quat(com[0], com[1])
        com_T_obj = world_T_com.inverse() @ Pose.from_quat(pos, orn)
        self._grasp_constraint = p.createConstraint(
            self._robot,
            self._hand_idx,
            body,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            list(com_T_obj.translation),
            [0, 0, 0],
            list(com_T_obj.quat_xyzw),
            [0, 0, 0, 1],
            **c,
        )

    def _release_constraint(self) -> None:
        if self._grasp_constraint is not None:
            p.removeConstraint(self._grasp_constraint, **self._c)
            self._grasp_constraint = None

    # ------------------------------------------------------------------------------------
    # state and rendering
    # ------------------------------------------------------------------------------------
    @property
    def client_id(self) -> int:
        """The PyBullet physics client of this backend (for engine-level tools and tests)."""
        self._check_open()
        return int(self._cid)  # type: ignore[arg-type]

    @property
    def robot_body(self) -> int:
        """PyBullet body id of the arm."""
        return self._robot

    def link_index(self, name: str) -> int:
        """PyBullet link index of the arm's URDF link ``name`` (-1 for the base link)."""
        c = self._c
        if p.getBodyInfo(self._robot, **c)[0].decode() == name:
            return -1
        for j in range(p.getNumJoints(self._robot, **c)):
            if p.getJointInfo(self._robot, j, **c)[12].decode() == name:
                return j
        raise RobotError(f"pybullet robot: the arm has no link {name!r}")

    def object_body(self, name: str) -> int:
        """PyBullet body id of the scene object ``name``."""
        try:
            return self._objects[name]
        except KeyError:
            raise RobotError(f"pybullet robot: no object {name!r} in the scene; objects: {sorted(self._objects)}") from None

    @property
    def scene(self) -> SceneSpec | None:
        """The loaded scene spec (materials, sizes, ...), or None before ``load_scene``."""
        return self._scene

    def object_specs(self) -> dict[str, ObjectSpec]:
        """The specs (shape, size, ``material`` tag, ...) of the objects still in the scene, by name."""
        if self._scene is None:
            return {}
        return {o.name: o for o in self._scene.objects if o.name in self._objects}

    def object_poses(self) -> dict[str, Pose]:
        """Ground-truth poses (``world`` <- object, child = object name) of the objects still in the scene."""
        self._check_open()
        out = {}
        for name, body in self._objects.items():
            pos, orn = p.getBasePositionAndOrientation(body, **self._c)
            out[name] = Pose.from_quat(pos, orn, "world", name)
        return out

    def set_object_pose(self, name: str, pose: Pose) -> None:
        """Place object ``name`` at ``pose`` (``world`` <- object) with zero velocity."""
        self._check_open()
        body = self.object_body(name)
        p.resetBasePositionAndOrientation(body, [float(v) for v in pose.translation],
                                          [float(v) for v in pose.quat_xyzw], **self._c)
        p.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], **self._c)

    def render(self, camera: CameraSpec) -> RenderedFrame:
        """Render RGB (H, W, 3) uint8, z-depth (H, W) float32 m (NaN on background) and body-id
        segmentation (H, W) int32 with TinyRenderer for a pinhole OpenCV camera posed in ``world``."""
        self._check_open()
        k = camera.intrinsics
        w, h = int(k.width), int(k.height)
        near, far = float(camera.near), float(camera.far)
        view = opengl_view_matrix(camera.pose)
        proj = opengl_projection_matrix(k.fx, k.fy, k.cx, k.cy, w, h, near, far)
        kwargs: dict[str, Any] = {"shadow": int(self.cfg.render_shadow)}
        if self.cfg.light_direction is not None:
            kwargs["lightDirection"] = list(self.cfg.light_direction)
        try:
            _, _, rgba, zbuf, seg = p.getCameraImage(
                w,
                h,
                viewMatrix=view.T.reshape(-1).tolist(),  # column-major
                projectionMatrix=proj.T.reshape(-1).tolist(),
                renderer=p.ER_TINY_RENDERER,
                **kwargs,
                **self._c,
            )
        except p.error as exc:
            raise RobotError(f"pybullet robot: rendering camera {camera.name!r} failed: {exc}") from exc
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()
        zbuf = np.asarray(zbuf, dtype=np.float64).reshape(h, w)
        seg = np.asarray(seg, dtype=np.int64).reshape(h, w).astype(np.int32)
        depth = linearize_depth(zbuf, near, far)
        depth[(seg < 0) | (zbuf >= 1.0)] = np.nan
        names = {int(b): self._body_names[int(b)] for b in np.unique(seg) if int(b) in self._body_names}
        materials = {b: self._body_materials.get(b, "diffuse") for b in names}
        return RenderedFrame(rgb, depth.astype(np.float32), seg, names, camera, materials)

    # ------------------------------------------------------------------------------------
    # life cycle
    # ------------------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._cid is None:
            raise RobotError("pybullet robot: the backend is closed", "create a new one")

    def close(self) -> None:
        """Disconnect the physics client (idempotent)."""
        cid, self._cid = getattr(self, "_cid", None), None
        if cid is not None:
            try:
                p.disconnect(physicsClientId=cid)
            except Exception:  # already gone (e.g. interpreter shutdown)
                pass

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self) -> PybulletRobot:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# ----------------------------------------------------------------------------------------
# camera conversion (OpenCV pinhole -> OpenGL matrices), row-major numpy 4x4
# ----------------------------------------------------------------------------------------
# OpenGL camera axes are OpenCV's with y and z flipped (x right, y up, looking down -z).
_CV_TO_GL = np.diag([1.0, -1.0, -1.0, 1.0])


def opengl_view_matrix(world_T_camera: Pose) -> np.ndarray:
    """World -> OpenGL eye coordinates for an OpenCV camera posed ``world_T_camera`` (4x4, m)."""
    return _CV_TO_GL @ np.linalg.inv(world_T_camera.matrix)


def opengl_projection_matrix(
    fx: float, fy: float, cx: float, cy: float, width: int, height: int, near: float, far: float
) -> np.ndarray:
    """OpenGL projection (4x4) that makes TinyRenderer reproduce pinhole intrinsics (pixels) exactly.

    OpenCV puts pixel centres at integer coordinates: pixel (u, v) sees the ray through
    u = fx X/Z + cx, v = fy Y/Z + cy. TinyRenderer samples the returned image's column u at
    x_ndc = 2 u / W - 1 and its row v (row 0 at the top) at y_ndc = 1 - 2 (v + 1) / H
    (measured: a tilted plane's depth matches ray casting to 1e-6 m only with these), so
    the principal point enters as cx and cy + 1. fx != fy and off-centre cx, cy are exact.
    """
    m = np.zeros((4, 4))
    m[0, 0] = 2.0 * fx / width
    m[0, 2] = 1.0 - 2.0 * cx / width
    m[1, 1] = 2.0 * fy / height
    m[1, 2] = 2.0 * (cy + 1.0) / height - 1.0
    m[2, 2] = -(far + near) / (far - near)
    m[2, 3] = -2.0 * far * near / (far - near)
    m[3, 2] = -1.0
    return m


def linearize_depth(zbuf: np.ndarray, near: float, far: float) -> np.ndarray:
    """OpenGL depth-buffer values in [0, 1] -> metric z-depth along the optical axis (m)."""
    return far * near / (far - (far - near) * zbuf)
