"""The PyBullet robot backend: a Franka Panda (7-DoF arm + parallel gripper) at a table.

Frames and units: every pose is in ``world``, the robot base frame (z up); metres,
radians, seconds, kilograms. The engine runs in DIRECT mode with its own physics client,
so several instances coexist in one process; stepping is fixed-step and deterministic.

Everything that is not a PyBullet call (the order in which the world and the scene are
built, the scene's checks, the arm's measurement, the gripper's settle loop, trajectories)
is :class:`tcf.sim.base.SimulatedRobot`'s; the Panda (names, home pose, the tool frame and
gripper measured from its hulls, for the stock ``franka_panda/panda.urdf`` of pybullet_data)
is :mod:`tcf.sim.panda`'s. What this module adds:

- The fingers are position-controlled with ``gripper_force`` per finger at
  ``gripper_velocity``; PyBullet ignores the URDF's mimic joint, so with
  ``finger_coupling`` a gear constraint keeps q1 = q2 as the Franka hand's mechanism does.
  The finger travel is limited so the pads open to ``opening_width`` at most (8 cm by
  default, the Panda hand's; the executor opens them as wide as the state's gripper model); ``closing_width`` (3 cm) is the thesis model's closed width,
  used by the planner's gripper model; the Panda fingers themselves close fully (to 0).
- Grasping is by friction by default (``grasp_mode="friction"``): the fingers squeeze the
  object with ``gripper_force`` per finger and friction holds it. ``grasp_mode="constraint"``
  adds a fixed joint between the hand and the object the fingers close on (explicit option).
- Pictures come from TinyRenderer (:func:`opengl_projection_matrix` makes it an exact
  OpenCV pinhole); body ids of the segmentation are PyBullet's.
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

from tcf.camera import CameraSpec, RenderedFrame
from tcf.errors import RobotError
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.scenes.spec import BinSpec, ObjectSpec, TableSpec
from tcf.sim.base import SceneLoadError, SimulatedRobot  # noqa: F401  (SceneLoadError importable from here)
from tcf.sim.panda import ARM_JOINTS, FINGER_JOINTS, FINGER_LINKS, HAND_LINK, PAD_TOLERANCE  # noqa: F401

# The texture generator is tcf's (shared with the other backends, so a body gets the same image in
# every engine); procedural_texture and texture_size stay importable from here.
from tcf.textures import body_texture, procedural_texture, texture_size  # noqa: F401
from tcf_pybullet.config import PybulletConfig
from tcf_pybullet.layers import LayeredRenderer

log = logging.getLogger(__name__)

def create(cfg: PybulletConfig, ctx: BuildContext | None = None) -> PybulletRobot:
    """Registry factory: a connected PyBullet world with the Panda at home and no scene yet."""
    return PybulletRobot(cfg, ctx)


class PybulletRobot(SimulatedRobot):
    """A Franka Panda, a table, a bin and the scene's objects in a PyBullet DIRECT world (own client).

    A :class:`SimulatedRobot` (the RobotBackend, frames and units are its); this class holds
    the PyBullet calls, the constraint grasp and the TinyRenderer camera.
    """

    engine = "pybullet"
    cfg: PybulletConfig

    def __init__(self, cfg: PybulletConfig, ctx: BuildContext | None = None) -> None:
        self._cid: int | None = None
        self._grasp_constraint: int | None = None
        self._renderer: LayeredRenderer | None = None
        super().__init__(cfg, ctx)

    # ------------------------------------------------------------------------------------
    # engine and world
    # ------------------------------------------------------------------------------------
    def _open_engine(self) -> None:
        cid = p.connect(p.DIRECT)
        if cid < 0:
            raise RobotError("pybullet robot: p.connect(p.DIRECT) failed", "check the pybullet installation")
        self._cid = cid
        self._c = {"physicsClientId": cid}

    def _close_engine(self) -> None:
        """Disconnect the physics client."""
        cid, self._cid = self._cid, None
        if cid is not None:
            try:
                p.disconnect(physicsClientId=cid)
            except Exception:  # already gone (e.g. interpreter shutdown)
                pass

    def _new_world(self) -> None:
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
        self._grasp_constraint = None
        self._renderer = None  # its static layers and link boxes belong to the old world

    def _load_arm(self) -> tuple[int, dict[str, int], dict[str, int]]:
        c = self._c
        quat = Pose.from_rpy(np.zeros(3), self.cfg.base_rpy).quat_xyzw
        try:
            # No self-collision: the Panda's adjacent hulls overlap, and planning keeps the arm clear.
            self._robot = p.loadURDF(self._urdf, self.cfg.base_position, quat, useFixedBase=True, **c)
        except p.error as exc:
            raise RobotError(f"pybullet robot: loading {self._urdf!r} failed: {exc}") from exc
        joints: dict[str, int] = {}
        links: dict[str, int] = {}
        for j in range(p.getNumJoints(self._robot, **c)):
            info = p.getJointInfo(self._robot, j, **c)
            joints[info[1].decode()] = j
            links[info[12].decode()] = j
        return self._robot, joints, links

    def _bind_arm(self, joints: dict[str, int], links: dict[str, int]) -> None:
        self._arm_idx = [joints[n] for n in ARM_JOINTS]
        self._finger_idx = [joints[n] for n in FINGER_JOINTS]
        self._hand_idx = links[HAND_LINK]

    def _joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        c = self._c
        lower = np.array([p.getJointInfo(self._robot, j, **c)[8] for j in self._arm_idx])
        upper = np.array([p.getJointInfo(self._robot, j, **c)[9] for j in self._arm_idx])
        return lower, upper

    def _gripper_hulls(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
        """The finger and hand hulls in ``panda_hand`` at the URDF's initial configuration."""
        hand_T_world = self._link_frame(self._hand_idx).inverse()
        left = hand_T_world.apply(self._hull_world(self._finger_idx[0]))
        right = hand_T_world.apply(self._hull_world(self._finger_idx[1]))
        palm = hand_T_world.apply(self._hull_world(self._hand_idx))
        q_left, q_right = (p.getJointState(self._robot, j, **self._c)[0] for j in self._finger_idx)
        return left, right, palm, q_left, q_right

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

    def _configure_arm(self, finger_upper: float) -> None:
        c = self._c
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

    def _reset_arm(self, home: np.ndarray, finger_q: float) -> None:
        for j, q in zip(self._arm_idx, home):
            p.resetJointState(self._robot, j, float(q), 0.0, **self._c)
        for j in self._finger_idx:
            p.resetJointState(self._robot, j, finger_q, 0.0, **self._c)

    # ------------------------------------------------------------------------------------
    # scene bodies
    # ------------------------------------------------------------------------------------
    def _make_table(self, table: TableSpec, half: list[float], centre: list[float]) -> int:
        c = self._c
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, **c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(table.color), **c)
        body = p.createMultiBody(0.0, col, vis, centre, **c)
        p.changeDynamics(body, -1, lateralFriction=table.friction, **c)
        self._texture(body, "table", list(table.color), max(table.size))
        return body

    def _make_bin(self, spec: BinSpec, halves: list[list[float]], centres: list[list[float]]) -> int:
        """A static open box: a floor and four walls (one body of five boxes)."""
        c = self._c
        col = p.createCollisionShapeArray(
            [p.GEOM_BOX] * 5, halfExtents=halves, collisionFramePositions=centres, **c
        )
        vis = p.createVisualShapeArray([p.GEOM_BOX] * 5, halfExtents=halves, visualFramePositions=centres, **c)
        body = p.createMultiBody(0.0, col, vis, [spec.center[0], spec.center[1], 0.0], **c)
        p.changeVisualShape(body, -1, rgbaColor=list(spec.color), **c)
        self._texture(body, "bin", list(spec.color), max(spec.size))
        return body

    def _make_object(self, obj: ObjectSpec, size: list[float], mesh: str) -> int:
        c = self._c
        rgba = list(obj.color)
        try:
            if obj.shape == "box":
                half = [s / 2 for s in size]
                col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, **c)
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, **c)
            elif obj.shape == "cylinder":
                col = p.createCollisionShape(p.GEOM_CYLINDER, radius=size[0] / 2, height=size[2], **c)
                vis = p.createVisualShape(p.GEOM_CYLINDER, radius=size[0] / 2, length=size[2], rgbaColor=rgba, **c)
            else:  # mesh
                # Centre the body frame on the scaled mesh's bounding box (the spec's `position`).
                probe = p.createCollisionShape(p.GEOM_MESH, fileName=mesh, meshScale=size, **c)
                tmp = p.createMultiBody(0.0, probe, -1, [0, 0, 0], **c)
                lo, hi = p.getAABB(tmp, -1, **c)
                p.removeBody(tmp, **c)
                offset = [-(a + b) / 2 for a, b in zip(lo, hi)]
                col = p.createCollisionShape(
                    p.GEOM_MESH, fileName=mesh, meshScale=size, collisionFramePosition=offset, **c
                )
                vis = p.createVisualShape(
                    p.GEOM_MESH, fileName=mesh, meshScale=size, visualFramePosition=offset, rgbaColor=rgba, **c
                )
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
        self._texture(body, obj.name, rgba, max(obj.size) if obj.shape != "mesh" else 0.1)
        return body

    def _body_id(self, handle: int, index: int, name: str) -> int:
        return int(handle)  # the segmentation holds PyBullet's body ids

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

    def _simulate(self, n: int) -> None:
        for _ in range(n):
            p.stepSimulation(**self._c)

    def _arm_positions(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self._robot, self._arm_idx, **self._c)])

    def _finger_positions(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self._robot, self._finger_idx, **self._c)])

    def _hand_pose(self) -> Pose:
        return self._link_frame(self._hand_idx)

    # ------------------------------------------------------------------------------------
    # gripper
    # ------------------------------------------------------------------------------------
    def _drive_fingers(self, target: float, opening: bool) -> Any:
        """One position command (PyBullet limits the finger speed); opening releases a constraint grasp."""
        if opening and self._grasp_constraint is not None:
            self._release_constraint()
        return super()._drive_fingers(target, opening)

    def _fingers_stopped(self, opening: bool) -> None:
        if not opening and self.cfg.grasp_mode == "constraint":
            self._attach_grasped()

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
    # objects
    # ------------------------------------------------------------------------------------
    def _object_pose(self, handle: int, name: str) -> Pose:
        pos, orn = p.getBasePositionAndOrientation(handle, **self._c)
        return Pose.from_quat(pos, orn, "world", name)

    def _object_height(self, handle: int) -> float:
        return p.getBasePositionAndOrientation(handle, **self._c)[0][2]

    def _place_object(self, handle: int, pose: Pose) -> None:
        p.resetBasePositionAndOrientation(handle, [float(v) for v in pose.translation],
                                          [float(v) for v in pose.quat_xyzw], **self._c)
        p.resetBaseVelocity(handle, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], **self._c)

    def _remove_object(self, handle: int) -> None:
        if self._grasp_constraint is not None:
            self._release_constraint()
        p.removeBody(handle, **self._c)

    # ------------------------------------------------------------------------------------
    # engine-level access and rendering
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
        return self.object_handle(name)

    def render(self, camera: CameraSpec) -> RenderedFrame:
        """Render RGB (H, W, 3) uint8, z-depth (H, W) float32 m (NaN on background) and body-id
        segmentation (H, W) int32 with TinyRenderer for a pinhole OpenCV camera posed in ``world``.

        Drawn in layers (:mod:`tcf_pybullet.layers`: the table, the bin and the arm's base once per
        camera, the rest per picture), which gives the same picture as one full render."""
        self._check_open()
        k = camera.intrinsics
        w, h = int(k.width), int(k.height)
        near, far = float(camera.near), float(camera.far)
        view = opengl_view_matrix(camera.pose)
        proj = opengl_projection_matrix(k.fx, k.fy, k.cx, k.cy, w, h, near, far)
        if self._renderer is None:
            self._renderer = LayeredRenderer(int(self._cid), self._robot, self._static_bodies)  # type: ignore[arg-type]
        try:
            picture = self._renderer.render(w, h, view, proj, self.cfg.render_shadow, self.cfg.light_direction)
        except p.error as exc:
            raise RobotError(f"pybullet robot: rendering camera {camera.name!r} failed: {exc}") from exc
        rgb = picture.rgb
        zbuf = picture.zbuf.astype(np.float64)
        seg = picture.seg
        depth = linearize_depth(zbuf, near, far)
        depth[(seg < 0) | (zbuf >= 1.0)] = np.nan
        names, materials = self._labels(seg)
        return RenderedFrame(rgb, depth.astype(np.float32), seg, names, camera, materials)

    def _static_bodies(self) -> list[tuple[int, int]]:
        """(body id, link index) of the bodies that never move while a scene is loaded: the arm's
        fixed base, the table and the bin (static bodies, mass 0)."""
        fixed = [(int(self._robot), -1)]
        return fixed + [(int(b), -1) for b, name in self._body_names.items() if name in ("table", "bin")]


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
