"""The SAPIEN robot backend: a Franka Panda (7-DoF arm + parallel gripper) at a table.

Frames and units: every pose is in ``world``, the robot base frame (z up); metres,
radians, seconds, kilograms. Physics is PhysX 5 on the CPU (``sapien.physx.PhysxCpuSystem``),
fixed-step; every ``load_scene`` builds a fresh PhysX scene, so the same scene and
commands replay bit-identically (enhanced determinism, no worker threads). PhysX has no
random element: the run's seed (``BuildContext.seed``) changes nothing in the physics.

Everything that is not a SAPIEN call (the order in which the world and the scene are built,
the scene's checks, the arm's measurement, the gripper's settle loop, trajectories) is
:class:`tcf.sim.base.SimulatedRobot`'s, and the arm is :mod:`tcf.sim.panda`'s: the one the
PyBullet backend loads, ``franka_panda/panda.urdf`` of pybullet_data, so reachability plugins
compute the same kinematics, with its :class:`ArmModel` measured the same way from the
collision hulls of the hand and fingers (here SAPIEN's PhysX hulls, at the zero configuration).

Control: the arm links are gravity-compensated (as the real Panda's controller does) and
every joint is a PhysX joint drive (stiffness, damping, ``joint_forces`` torque limits)
following a minimum-jerk joint-space trajectory with velocity feed-forward. The fingers
are coupled (q1 = q2) by the fixed tendon SAPIEN builds from the URDF's mimic joint; each
is driven with the force limit ``gripper_force`` and its travel is limited so that the
pads open to ``opening_width`` (8 cm) at most. Grasps are held by friction only.

Rendering uses SAPIEN's Vulkan rasterizer (on the CPU through Mesa's lavapipe where there
is no GPU). Cameras are OpenCV pinholes (x right, y down, z forward); depth is the
z coordinate in the camera frame (m), NaN on the background; the segmentation holds the
backend's body ids (robot 0, table 1, bin 2, objects 3.. in scene order), -1 background.
With ``textures`` (default) the scene bodies carry the procedural images of :mod:`tcf.textures`
(the PyBullet backend's), which stereo matching needs; they change colours only.
"""

from __future__ import annotations

import functools
import glob
import logging
import math
import os
from typing import Any, Callable, Sequence

import numpy as np
import sapien

from tcf.camera import CameraSpec, RenderedFrame
from tcf.errors import RobotError
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.sim.base import (
    BIN_INDEX,
    FIRST_OBJECT_INDEX,
    RESERVED_NAMES,
    ROBOT_INDEX,
    TABLE_INDEX,
    SceneLoadError,
    SimulatedRobot,
)
from tcf.sim.panda import ARM_JOINTS, FINGER_JOINTS, FINGER_LINKS, HAND_LINK, PAD_TOLERANCE  # noqa: F401
from tcf.textures import TEXTURE_SPAN, BodyTexture, body_texture
from tcf_sapien.config import SapienConfig

log = logging.getLogger(__name__)

# body ids of RenderedFrame.segmentation: a body's place in the world (tcf.sim.base)
ROBOT_ID, TABLE_ID, BIN_ID, FIRST_OBJECT_ID = ROBOT_INDEX, TABLE_INDEX, BIN_INDEX, FIRST_OBJECT_INDEX
RESERVED = RESERVED_NAMES
SELF_COLLISION_BIT = 1 << 29  # collision-group word 2 bit shared by all arm shapes (no self-collision)

# Rotation (OpenCV camera <- SAPIEN camera): SAPIEN's camera entity looks along its x axis,
# y left, z up; OpenCV's looks along z, x right, y down.
_CV_R_SAPIEN = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
_CV_T_SAPIEN = Pose(_CV_R_SAPIEN, np.zeros(3), "", "")
_VULKAN_FIX = (
    "install a Vulkan driver with VK_KHR_external_semaphore_fd: Mesa lavapipe >= 24.3 "
    "(Debian 12: `apt-get install -t bookworm-backports mesa-vulkan-drivers`; or run `make system`), "
    "or set robot.render=false to simulate without a camera"
)


def create(cfg: SapienConfig, ctx: BuildContext | None = None) -> SapienRobot:
    """Registry factory: a SAPIEN world with the Panda at home and no scene yet."""
    return SapienRobot(cfg, ctx)
def vulkan_icd_files() -> list[str]:
    """The Vulkan ICD manifests (driver description files) the Vulkan loader can find here."""
    dirs = ["/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d"]
    found = [f for d in dirs for f in sorted(glob.glob(os.path.join(d, "*.json")))]
    extra = [f"${k}={os.environ[k]} (overrides the search)" for k in ("VK_ICD_FILENAMES", "VK_DRIVER_FILES")
             if os.environ.get(k)]
    return found + extra


def _mesa_version() -> str:
    """The installed Debian mesa-vulkan-drivers version, or "" where dpkg cannot tell."""
    import subprocess

    try:
        out = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "mesa-vulkan-drivers"],
                             capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return ""
    return out.stdout.strip() if out.returncode == 0 else ""


# Render systems of closed backends, reused by the next backend: a new RenderSystem's first
# picture costs about 12 s on lavapipe (pipeline and shader set-up), a reused one's 0.1 s.
_RENDER_POOL: list[Any] = []


def _render_system() -> Any:
    """A SAPIEN RenderSystem (a pooled one if free), or a RobotError naming the Vulkan drivers found and the fix."""
    if _RENDER_POOL:
        return _RENDER_POOL.pop()
    # SAPIEN names its shaders "default", which it looks up in the working directory first: a
    # folder called default/ there (a sweep's output, say) breaks every picture. Pin the path.
    sapien.render.set_camera_shader_dir(os.path.join(os.path.dirname(sapien.__file__), "vulkan_shader", "default"))
    try:
        return sapien.render.RenderSystem()
    except RuntimeError as exc:
        icds = vulkan_icd_files()
        mesa = _mesa_version()
        raise RobotError(
            f"sapien robot: the renderer cannot start ({exc}); Vulkan ICD files found: "
            + (", ".join(icds) if icds else "none")
            + f"; mesa-vulkan-drivers: {mesa or 'not installed (or not a Debian system)'}",
            _VULKAN_FIX,
        ) from exc


def _urdf_joint_limits(path: str) -> dict[str, tuple[float, float]]:
    """(lower, upper) of every joint with a ``<limit>`` element in the URDF file (rad or m)."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise RobotError(f"sapien robot: cannot read URDF {path!r}: {exc}", "use a valid URDF file") from exc
    out = {}
    for joint in root.iter("joint"):
        lim = joint.find("limit")
        if lim is not None and "lower" in lim.attrib and "upper" in lim.attrib:
            out[joint.attrib.get("name", "")] = (float(lim.attrib["lower"]), float(lim.attrib["upper"]))
    return out


def _to_pose(sp: sapien.Pose, frame: str = "world", child: str = "") -> Pose:
    """tcf Pose of a SAPIEN pose (SAPIEN quaternions are w, x, y, z)."""
    w, x, y, z = (float(v) for v in sp.q)
    return Pose.from_quat(np.asarray(sp.p, float), [x, y, z, w], frame, child)


def _to_sapien(pose: Pose) -> sapien.Pose:
    """SAPIEN pose of a tcf Pose (same frames, m)."""
    x, y, z, w = (float(v) for v in pose.quat_xyzw)
    return sapien.Pose([float(v) for v in pose.translation], [w, x, y, z])


def _shape_vertices(shape: Any) -> np.ndarray:
    """(N, 3) vertices (m) of a convex PhysX collision shape in its link's frame."""
    verts = np.asarray(shape.get_vertices(), float) * np.asarray(shape.get_scale(), float)
    return _to_pose(shape.get_local_pose()).apply(verts)


def physx_friction(friction: float, reference: float, combine: str = "multiply") -> float:
    """The PhysX coefficient of a surface of (Bullet-style) ``friction`` (dimensionless).

    PhysX combines two touching surfaces by the mean of their coefficients, Bullet by the
    product. With ``combine="multiply"`` every surface gets ``2 f r - r^2`` (``r`` =
    ``reference``, the scene's object friction): the mean of two such values is
    ``r (f1 + f2) - r^2 = f1 f2 - (f1 - r)(f2 - r)``, the product exactly when either surface
    has friction ``r`` (every object contact of a scene whose objects share one friction),
    to first order otherwise. A surface below ``r / 2`` would need a negative coefficient: it
    gets 0 (its pairs then grip more than Bullet's). ``combine="average"``: ``friction`` as is.
    """
    f, r = float(friction), float(reference)
    if combine == "average":
        return f
    if combine != "multiply":
        raise ValueError(f"combine must be 'multiply' or 'average', got {combine!r}")
    return max(2.0 * f * r - r * r, 0.0)


# --- texture coordinates ----------------------------------------------------------------
# SAPIEN's box primitive maps a cube-map cross onto its faces (a quarter of the image's width
# and a third of its height per face, whatever the face's size) and its cylinder has no texture
# coordinates at all (every vertex at (0, 0): one flat texel). So textured boxes and cylinders
# are drawn as triangle meshes with the primitive's own unit vertices, normals, triangles and
# scale (the depth and segmentation stay bit-identical, tests/test_sapien_textures.py) and texture
# coordinates of ours: TEXTURE_SPAN * extent metres span the image on every face and in both
# directions, the texel edge tcf.textures.body_texture sized the image for (PyBullet's rule).
# Every face gets its own 1/4 x 1/4 tile of the image (a face is at most extent long), so no
# two faces of a body repeat the same pattern.


def box_uvs(vertices: np.ndarray, normals: np.ndarray, half: Sequence[float], extent: float,
            shift: float = 0.0) -> np.ndarray:
    """(N, 2) float32 texture coordinates of a box primitive's vertices (``vertices`` on the unit
    cube, scaled by ``half``, m): each face's vertices are projected on the face's plane, metres
    divided by ``TEXTURE_SPAN * extent`` (``extent`` >= every edge, m), into one tile per face;
    ``shift`` (in image widths) moves all tiles, so the parts of one body differ."""
    p = np.asarray(vertices, float) * np.asarray(half, float)
    n = np.asarray(normals, float)
    span = TEXTURE_SPAN * float(extent)
    axis = np.argmax(np.abs(n), axis=1)
    face = 2 * axis + (n[np.arange(len(n)), axis] > 0)  # 0..5: -x, +x, -y, +y, -z, +z
    b, c = (axis + 1) % 3, (axis + 2) % 3  # the two in-plane axes
    rows = np.arange(len(p))
    uv = np.stack([p[rows, b], p[rows, c]], axis=1) + extent / 2.0  # in [0, extent] (m)
    tile = np.stack([face % 4, face // 4], axis=1) / 4.0
    return (uv / span + tile + shift).astype(np.float32)


def cylinder_uvs(vertices: np.ndarray, normals: np.ndarray, radius: float, half_length: float, extent: float,
                 shift: float = 0.0) -> np.ndarray:
    """(N, 2) float32 texture coordinates of a cylinder primitive's vertices (unit cylinder along x,
    scaled by (half_length, radius, radius), m): the caps projected on their plane, the side
    unrolled by arc length, metres divided by ``TEXTURE_SPAN * extent``. The side uses |angle|, a
    mirrored unrolling, because the primitive has no seam vertices: a wrapping coordinate would
    smear the whole image across the triangles at the seam."""
    p = np.asarray(vertices, float) * np.array([half_length, radius, radius], float)
    n = np.asarray(normals, float)
    span = TEXTURE_SPAN * float(extent)
    cap = np.abs(n[:, 0]) > 0.5
    side_u = radius * np.abs(np.arctan2(p[:, 2], p[:, 1]))  # arc length from angle 0 (m), <= pi r
    uv = np.where(cap[:, None],
                  np.stack([p[:, 1], p[:, 2]], axis=1) + extent / 2.0 + np.where(n[:, :1] > 0, 2.0, 3.0) * span / 4.0,
                  np.stack([side_u, p[:, 0] + extent / 2.0], axis=1))
    return (uv / span + shift).astype(np.float32)


@functools.lru_cache(maxsize=32)
def _texture_rgba(texture: BodyTexture, alpha: float) -> np.ndarray:
    """The (size, size, 4) uint8 RGBA image of ``texture`` with ``alpha`` (in [0, 1]); cached, since
    every load_scene builds the bodies again (a 2048 px table image takes a few tenths of a second)."""
    rgb = texture.image()
    a = np.full(rgb.shape[:2] + (1,), int(round(255.0 * float(alpha))), np.uint8)
    out = np.ascontiguousarray(np.concatenate([rgb, a], axis=2))
    out.setflags(write=False)
    return out


class SapienRobot(SimulatedRobot):
    """A Franka Panda, a table, a bin and the scene's objects in a SAPIEN (PhysX CPU) world.

    A :class:`SimulatedRobot` (the RobotBackend, frames and units are its); this class holds
    the SAPIEN calls: a fresh PhysX scene per load, joint drives, PhysX materials combined as
    Bullet's, textured render shapes and the pooled Vulkan renderer.
    """

    engine = "sapien"
    cfg: SapienConfig

    def __init__(self, cfg: SapienConfig, ctx: BuildContext | None = None) -> None:
        self._world: Any = None
        self._render: Any = None
        self._cameras: dict[tuple[int, int], Any] = {}
        self._entity_body: dict[int, int] = {}  # SAPIEN per-scene entity id -> body id
        self._robot_entity_ids: list[int] = []
        super().__init__(cfg, ctx)

    # ------------------------------------------------------------------------------------
    # engine and world
    # ------------------------------------------------------------------------------------
    def _open_engine(self) -> None:
        # One render system for the backend's life: every scene (load_scene) reuses it, so
        # only the first picture pays the renderer's set-up. Fails now, with the fix.
        self._render = _render_system() if self.cfg.render else None

    def _close_engine(self) -> None:
        """Release the SAPIEN scene and give the render system back to the pool."""
        self._robot = None
        self._drop_world()
        render, self._render = self._render, None
        if render is not None:
            _RENDER_POOL.append(render)

    def _new_scene(self) -> Any:
        """A fresh SAPIEN scene: PhysX CPU physics (+ the renderer when cfg.render)."""
        c = self.cfg
        sapien.physx.set_scene_config(
            gravity=np.asarray(c.gravity, np.float32),
            enable_enhanced_determinism=c.enhanced_determinism,
            cpu_workers=int(c.cpu_workers),
        )
        sapien.physx.set_body_config(
            solver_position_iterations=int(c.solver_position_iterations),
            solver_velocity_iterations=int(c.solver_velocity_iterations),
        )
        sapien.physx.set_shape_config(contact_offset=float(c.contact_offset), rest_offset=0.0)
        systems: list[Any] = [sapien.physx.PhysxCpuSystem()]
        if self._render is not None:
            systems.append(self._render)
        scene = sapien.Scene(systems)
        scene.timestep = float(c.time_step)
        if c.render:
            scene.render_system.ambient_light = np.asarray(c.ambient_light, np.float32)
            light = sapien.Entity()
            sun = sapien.render.RenderDirectionalLightComponent()
            sun.color = np.asarray(c.light_color, np.float32)
            light.add_component(sun)
            d = np.asarray(c.light_direction, float)
            light.pose = _to_sapien(Pose.look_at(np.zeros(3) - d, np.zeros(3)) @ _CV_T_SAPIEN)
            scene.add_entity(light)
        return scene

    def _drop_world(self) -> None:
        """Remove every entity of the current scene (from the shared render system too)."""
        world, self._world = self._world, None
        self._cameras = {}
        if world is not None:
            world.clear()

    def _new_world(self) -> None:
        """A new, empty PhysX scene (the previous one's entities removed)."""
        self._drop_world()
        self._entity_body = {}
        self._world = self._new_scene()

    def _load_arm(self) -> tuple[Any, dict[str, Any], dict[str, Any]]:
        loader = self._world.create_urdf_loader()
        loader.fix_root_link = True
        try:
            builders, actors, _ = loader.parse(self._urdf)
        except Exception as exc:  # the loader raises plain exceptions on bad files
            raise RobotError(f"sapien robot: loading {self._urdf!r} failed: {exc}") from exc
        if len(builders) != 1 or actors:
            raise RobotError(f"sapien robot: {self._urdf!r} must hold exactly one articulation (the arm)",
                             "use a Franka Panda URDF (pybullet_data franka_panda/panda.urdf)")
        if not self.cfg.render:  # physics only: no render system to hold the visual meshes
            for link_builder in builders[0].link_builders:
                link_builder.visual_records = []
        robot = builders[0].build()  # with the fixed tendon of the fingers' mimic joint
        robot.set_root_pose(_to_sapien(Pose.from_rpy(self.cfg.base_position, self.cfg.base_rpy)))
        self._robot = robot
        joints = {j.name: j for j in robot.get_active_joints()}
        links = {lk.name: lk for lk in robot.get_links()}
        return robot, joints, links

    def _bind_arm(self, joints: dict[str, Any], links: dict[str, Any]) -> None:
        robot = self._robot
        active = [j.name for j in robot.get_active_joints()]
        self._arm_q = [active.index(n) for n in ARM_JOINTS]
        self._finger_q_idx = [active.index(n) for n in FINGER_JOINTS]
        self._arm_joints = [joints[n] for n in ARM_JOINTS]
        self._finger_joints = [joints[n] for n in FINGER_JOINTS]
        self._hand = links[HAND_LINK]
        self._finger_links = [links[n] for n in FINGER_LINKS]
        for lk in robot.get_links():
            lk.disable_gravity = True  # gravity compensation, like the Panda's own controller
            # No self-collision (as in the PyBullet backend): at home the folded fingers touch
            # links 1-2 and the hand overlaps link 7, and planning keeps the arm clear. Shapes
            # sharing a bit in collision group word 2 ignore each other in SAPIEN.
            for shape in lk.collision_shapes:
                groups = list(shape.get_collision_groups())
                groups[2] |= SELF_COLLISION_BIT
                shape.set_collision_groups(groups)
        self._robot_entity_ids = [lk.entity.per_scene_id for lk in robot.get_links()]

    def _joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Limits as the URDF writes them (float64, as PyBullet and pinocchio read them); PhysX
        keeps float32 copies (within 1e-7 rad), used only for joints the file gives no limits."""
        urdf_limits = _urdf_joint_limits(self._urdf)
        limits = np.array([urdf_limits.get(n, j.get_limits()[0]) for n, j in zip(ARM_JOINTS, self._arm_joints)], float)
        return limits[:, 0].copy(), limits[:, 1].copy()

    def _gripper_hulls(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
        """SAPIEN's (PhysX) convex hulls of the finger and hand meshes in ``panda_hand``, at the zero configuration."""
        self._robot.set_qpos(np.zeros(len(self._robot.get_active_joints())))
        hand_T_world = _to_pose(self._hand.entity_pose).inverse()

        def hull(link: Any) -> np.ndarray:
            world = _to_pose(link.entity_pose)
            pts = [world.apply(_shape_vertices(s)) for s in link.collision_shapes]
            return hand_T_world.apply(np.vstack(pts))

        left, right = (hull(lk) for lk in self._finger_links)
        return left, right, hull(self._hand), 0.0, 0.0

    def _configure_arm(self, finger_upper: float) -> None:
        self._friction_ref = ObjectSpec.friction  # no scene yet: the spec's default object friction
        self._set_robot_materials()
        for j in self._finger_joints:
            j.set_limits([[0.0, finger_upper]])
            j.set_drive_properties(self.cfg.gripper_stiffness, self.cfg.gripper_damping,
                                   self.cfg.gripper_force, "force")
        for j, effort in zip(self._arm_joints, self.cfg.joint_forces):
            j.set_drive_properties(self.cfg.joint_stiffness, self.cfg.joint_damping, float(effort), "force")
            j.set_friction(0.0)

    def _reset_arm(self, home: np.ndarray, finger_q: float) -> None:
        n = len(self._robot.get_active_joints())
        qpos = np.zeros(n)
        qpos[self._arm_q] = home
        qpos[self._finger_q_idx] = finger_q
        self._robot.set_qpos(qpos)
        self._robot.set_qvel(np.zeros(n))

    def _set_robot_materials(self) -> None:
        """Finger pads ``finger_friction``, the other arm links ``robot_friction`` (PyBullet's
        values), combined for the current scene's reference friction (:func:`physx_friction`)."""
        pad, link = self._material(self.cfg.finger_friction), self._material(self.cfg.robot_friction)
        fingers = {lk.name for lk in self._finger_links}
        for lk in self._robot.get_links():
            for shape in lk.collision_shapes:
                shape.set_physical_material(pad if lk.name in fingers else link)

    def _material(self, friction: float) -> Any:
        """The PhysX material of a surface of ``friction`` (static = dynamic, Bullet's sense:
        see :func:`physx_friction`) with ``cfg.restitution``."""
        value = physx_friction(friction, self._friction_ref, self.cfg.friction_combine)
        if value == 0.0 < friction:
            log.warning("friction %.3f is below half the scene's object friction %.3f: PhysX cannot combine it "
                        "as a product; its contacts grip more than in PyBullet", friction, self._friction_ref)
        return sapien.physx.PhysxMaterial(value, value, float(self.cfg.restitution))

    def _render_material(self, rgba: list[float], texture: BodyTexture | None = None) -> Any:
        """A SAPIEN render material of base colour ``rgba`` (each in [0, 1]), with ``texture`` as its
        base-colour texture when given (the shader then takes the colour from the texture)."""
        material = sapien.render.RenderMaterial(base_color=[float(v) for v in rgba])
        if texture is not None:
            # srgb=False: the texel values are linear colours, as base_color is, so a textured body
            # keeps its mean colour. Linear filtering (no mipmaps): the table's texels are larger
            # than the camera's pixels, the objects' about as large.
            image = _texture_rgba(texture, float(rgba[3]) if len(rgba) > 3 else 1.0)
            material.set_base_color_texture(sapien.render.RenderTexture2D(image, "R8G8B8A8Unorm", srgb=False))
        return material

    def _texture(self, name: str, rgba: list[float], extent: float) -> BodyTexture | None:
        """The procedural texture of body ``name`` (:func:`tcf.textures.body_texture`, the PyBullet
        backend's), its largest face ``extent`` (m) long; None when textures are off or there is no renderer."""
        c = self.cfg
        if not (c.render and c.textures and c.texture_contrast > 0):
            return None
        return body_texture(name, rgba, extent, seed=c.texture_seed, contrast=c.texture_contrast,
                            feature=c.texture_feature, texel=c.texture_texel, max_size=c.texture_max_size)

    @staticmethod
    def _box_shape(half: list[float], material: Any, texture: BodyTexture | None, extent: float,
                   pose: sapien.Pose | None = None, shift: float = 0.0) -> Any:
        """The render shape of a box of half extents ``half`` (m): SAPIEN's primitive, or with a
        texture the same unit cube and scale as a mesh with our texture coordinates (:func:`box_uvs`)."""
        size = np.asarray(half, np.float32)
        shape = sapien.render.RenderShapeBox(size, material)
        if texture is not None:
            verts, normals = np.asarray(shape.get_vertices()), np.asarray(shape.get_vertex_normal())
            shape = sapien.render.RenderShapeTriangleMesh(
                verts, np.asarray(shape.get_triangles(), np.uint32), normals,
                box_uvs(verts, normals, half, extent, shift), material)
            shape.scale = size
        shape.local_pose = pose or sapien.Pose()
        return shape

    @staticmethod
    def _cylinder_shape(radius: float, half_length: float, material: Any, texture: BodyTexture | None,
                        extent: float, pose: sapien.Pose) -> Any:
        """The render shape of a cylinder along its x axis (m): SAPIEN's primitive, or with a texture
        the same unit cylinder and scale as a mesh with our texture coordinates (:func:`cylinder_uvs`)."""
        shape = sapien.render.RenderShapeCylinder(float(radius), float(half_length), material)
        if texture is not None:
            verts, normals = np.asarray(shape.get_vertices()), np.asarray(shape.get_vertex_normal())
            shape = sapien.render.RenderShapeTriangleMesh(
                verts, np.asarray(shape.get_triangles(), np.uint32), normals,
                cylinder_uvs(verts, normals, radius, half_length, extent), material)
            shape.scale = np.array([half_length, radius, radius], np.float32)
        shape.local_pose = pose
        return shape

    def _build(self, builder: Any, name: str, shapes: list[Any]) -> Any:
        """Build ``builder``'s entity (collision shapes, body type, initial pose) with the render
        shapes ``shapes`` and add it to the world: ActorBuilder.build, with shapes it cannot make."""
        builder.set_name(name)
        entity = builder.build_entity()
        if shapes:
            visual = sapien.render.RenderBodyComponent()
            for shape in shapes:
                visual.attach(shape)
            visual.name = name
            entity.add_component(visual)
        entity.name = name
        entity.pose = builder.initial_pose  # before adding to the scene, as ActorBuilder.build
        self._world.add_entity(entity)
        return entity

    # ------------------------------------------------------------------------------------
    # scene bodies
    # ------------------------------------------------------------------------------------
    def _prepare_scene(self, scene: SceneSpec) -> None:
        # The reference of the friction combination (physx_friction): the objects' mean friction,
        # exact when they share one (every generated and thesis scene); the table's without objects.
        frictions = [float(o.friction) for o in scene.objects]
        self._friction_ref = float(np.mean(frictions)) if frictions else float(scene.table.friction)
        self._set_robot_materials()

    def _make_table(self, table: TableSpec, half: list[float], centre: list[float]) -> Any:
        b = self._world.create_actor_builder()
        b.add_box_collision(half_size=half, material=self._material(table.friction))
        shapes = []
        if self.cfg.render:
            tex = self._texture("table", list(table.color), max(table.size))
            shapes.append(self._box_shape(half, self._render_material(list(table.color), tex), tex, max(table.size)))
        b.set_physx_body_type("static")
        b.set_initial_pose(sapien.Pose(centre))
        return self._build(b, "table", shapes)

    def _make_bin(self, spec: BinSpec, halves: list[list[float]], centres: list[list[float]]) -> Any:
        """A static open box: a floor and four walls (one body of five boxes)."""
        b = self._world.create_actor_builder()
        mat = self._material(self.cfg.bin_friction)  # BinSpec has no friction: PyBullet's (Bullet's default)
        tex = self._texture("bin", list(spec.color), max(spec.size))
        vis = self._render_material(list(spec.color), tex) if self.cfg.render else None
        shapes = []
        for k, (half, centre) in enumerate(zip(halves, centres)):
            pose = sapien.Pose([float(v) for v in centre])
            b.add_box_collision(pose=pose, half_size=half, material=mat)
            if vis is not None:  # each part its own place in the image (shift), so the walls differ
                shapes.append(self._box_shape(half, vis, tex, max(spec.size), pose, shift=0.37 * k))
        b.set_physx_body_type("static")
        b.set_initial_pose(sapien.Pose([spec.center[0], spec.center[1], 0.0]))
        return self._build(b, "bin", shapes)

    def _make_object(self, obj: ObjectSpec, size: list[float], mesh: str) -> Any:
        b = self._world.create_actor_builder()
        mat = self._material(obj.friction)
        # Meshes keep their flat colour: their files' texture coordinates (if any) are not ours.
        tex = self._texture(obj.name, list(obj.color), max(size)) if obj.shape != "mesh" else None
        vis = self._render_material(list(obj.color), tex) if self.cfg.render else None
        shapes = []
        try:
            if obj.shape == "box":
                half = [s / 2 for s in size]
                b.add_box_collision(half_size=half, material=mat)
                if vis is not None:
                    shapes.append(self._box_shape(half, vis, tex, max(size)))
            elif obj.shape == "cylinder":
                # SAPIEN's cylinders lie along their x axis: turn x onto z.
                axis = sapien.Pose(q=[math.sqrt(0.5), 0.0, -math.sqrt(0.5), 0.0])
                b.add_cylinder_collision(pose=axis, radius=size[0] / 2, half_length=size[2] / 2, material=mat)
                if vis is not None:
                    shapes.append(self._cylinder_shape(size[0] / 2, size[2] / 2, vis, tex, max(size), axis))
            else:  # mesh
                # Centre the body frame on the scaled hull's bounding box (the spec's `position`).
                probe = sapien.physx.PhysxCollisionShapeConvexMesh(mesh, size, mat)
                verts = np.asarray(probe.get_vertices(), float) * np.asarray(size)
                offset = sapien.Pose([float(-(a + c) / 2) for a, c in zip(verts.min(0), verts.max(0))])
                b.add_convex_collision_from_file(mesh, pose=offset, scale=size, material=mat)
                if vis is not None:
                    b.add_visual_from_file(mesh, pose=offset, scale=size, material=vis)
            b.set_physx_body_type("dynamic")
            b.set_initial_pose(_to_sapien(Pose.from_rpy(obj.position, obj.rpy)))
            entity = self._build(b, obj.name, shapes)
        except Exception as exc:  # SAPIEN raises RuntimeError for unreadable meshes
            raise SceneLoadError(f"object {obj.name!r}: SAPIEN could not build its {obj.shape} shape: {exc}",
                                 "check the object's shape, size and mesh file") from exc
        body = self._rigid(entity)
        # The spec gives the mass: scale PhysX's density-based mass and inertia to it.
        ratio = obj.mass / body.mass
        body.set_mass(float(obj.mass))
        body.set_inertia(np.asarray(body.inertia, float) * ratio)
        return entity

    def _body_id(self, handle: Any, index: int, name: str) -> int:
        """The body's place (robot 0, table 1, bin 2, objects 3..); the entity is named and mapped to it."""
        if index != ROBOT_ID:  # the arm's links are mapped by render (_robot_entity_ids)
            handle.name = name
            self._entity_body[handle.per_scene_id] = index
        return index

    @staticmethod
    def _rigid(entity: Any) -> Any:
        return entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)

    # ------------------------------------------------------------------------------------
    # control and stepping
    # ------------------------------------------------------------------------------------
    def _command_arm(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Drive the 7 arm joints towards ``q`` (rad) with feed-forward velocity ``qd`` (rad/s)."""
        for j, qi, vi in zip(self._arm_joints, q, qd):
            j.set_drive_target(float(qi))
            j.set_drive_velocity_target(float(vi))

    def _command_fingers(self, q_finger: float) -> None:
        """Drive both finger joints to ``q_finger`` (m each) with the gripper force limit."""
        for j in self._finger_joints:
            j.set_drive_target(float(q_finger))

    def _simulate(self, n: int) -> None:
        for _ in range(n):
            self._world.step()

    def _qpos(self) -> np.ndarray:
        return np.asarray(self._robot.get_qpos(), float)

    def _arm_positions(self) -> np.ndarray:
        return self._qpos()[self._arm_q]

    def _finger_positions(self) -> np.ndarray:
        return self._qpos()[self._finger_q_idx]

    def _hand_pose(self) -> Pose:
        return _to_pose(self._hand.entity_pose, "world", HAND_LINK)

    def _drive_fingers(self, target: float, opening: bool) -> Callable[[], bool]:
        """Each finger's drive target ramps towards the goal at ``gripper_velocity`` (one step of the
        ramp before each physics step); the drive pushes with at most ``gripper_force``."""
        goal_q = self._finger_q(target)
        ramp = self.cfg.gripper_velocity * self.cfg.time_step
        q_cmd = float(np.mean(self._qpos()[self._finger_q_idx]))

        def advance() -> bool:
            nonlocal q_cmd
            q_cmd = q_cmd + float(np.clip(goal_q - q_cmd, -ramp, ramp))
            self._command_fingers(q_cmd)
            return q_cmd == goal_q

        return advance

    # ------------------------------------------------------------------------------------
    # objects
    # ------------------------------------------------------------------------------------
    def _object_pose(self, handle: Any, name: str) -> Pose:
        return _to_pose(handle.pose, "world", name)

    def _object_height(self, handle: Any) -> float:
        return float(handle.pose.p[2])

    def _place_object(self, handle: Any, pose: Pose) -> None:
        handle.set_pose(_to_sapien(pose))
        body = self._rigid(handle)
        body.set_linear_velocity([0.0, 0.0, 0.0])
        body.set_angular_velocity([0.0, 0.0, 0.0])

    def _remove_object(self, handle: Any) -> None:
        self._world.remove_entity(handle)

    # ------------------------------------------------------------------------------------
    # engine-level access and rendering
    # ------------------------------------------------------------------------------------
    @property
    def sapien_scene(self) -> Any:
        """The current ``sapien.Scene`` (for engine-level tools and tests; replaced by load_scene)."""
        self._check_open()
        return self._world

    @property
    def articulation(self) -> Any:
        """The arm's ``sapien.physx.PhysxArticulation`` in the current scene."""
        self._check_open()
        return self._robot

    def object_entity(self, name: str) -> Any:
        """The ``sapien.Entity`` of the scene object ``name``."""
        return self.object_handle(name)

    def _camera(self, width: int, height: int) -> Any:
        """The scene's camera component of that image size (created once per scene and size)."""
        key = (width, height)
        if key not in self._cameras:
            mount = sapien.Entity()
            cam = sapien.render.RenderCameraComponent(width, height)
            mount.add_component(cam)
            mount.name = f"camera_{width}x{height}"
            self._world.add_entity(mount)
            self._cameras[key] = (mount, cam)
        return self._cameras[key]

    def render(self, camera: CameraSpec) -> RenderedFrame:
        """Render RGB (H, W, 3) uint8, z-depth (H, W) float32 m (NaN on background) and body-id
        segmentation (H, W) int32 for a pinhole OpenCV camera posed in ``world``."""
        self._check_open()
        if not self.cfg.render:
            raise RobotError("sapien robot: rendering is off (robot.render=false)", "set robot.render=true")
        k = camera.intrinsics
        w, h = int(k.width), int(k.height)
        near, far = float(camera.near), float(camera.far)
        mount, cam = self._camera(w, h)
        # SAPIEN puts pixel centres at half-integer image coordinates, OpenCV at integers:
        # the principal point moves by half a pixel (measured: a tilted table plane's depth
        # then matches ray casting exactly, tests/test_sapien_render.py).
        cam.set_perspective_parameters(near, far, float(k.fx), float(k.fy), float(k.cx) + 0.5, float(k.cy) + 0.5, 0.0)
        mount.pose = _to_sapien(camera.pose @ _CV_T_SAPIEN)
        try:
            self._world.update_render()
            cam.take_picture()
            color = cam.get_picture("Color")  # (H, W, 4) float32 in [0, 1]
            position = cam.get_picture("Position")  # (H, W, 4) float32: OpenGL camera xyz, depth-buffer w
            seg = cam.get_picture("Segmentation")  # (H, W, 4) uint32: mesh id, entity id
        except RuntimeError as exc:
            raise RobotError(f"sapien robot: rendering camera {camera.name!r} failed: {exc}", _VULKAN_FIX) from exc
        rgb = np.clip(np.asarray(color[..., :3]) * 255.0 + 0.5, 0, 255).astype(np.uint8)
        lut = self._segmentation_lut()
        entity = np.asarray(seg[..., 1], np.int64)
        labels = np.where(entity < len(lut), lut[np.minimum(entity, len(lut) - 1)], -1).astype(np.int32)
        depth = (-np.asarray(position[..., 2], np.float64)).astype(np.float32)
        miss = (labels < 0) | (np.asarray(position[..., 3]) >= 1.0) | (depth < near) | (depth > far)
        depth[miss] = np.nan
        labels[miss] = -1
        names, materials = self._labels(labels)
        return RenderedFrame(rgb, depth, labels, names, camera, materials)

    def _segmentation_lut(self) -> np.ndarray:
        """Entity id (SAPIEN per-scene id) -> body id of this backend, -1 for none."""
        ids = dict(self._entity_body)
        live = {e.per_scene_id for e in self._objects.values()} | {
            eid for eid, b in ids.items() if b < FIRST_OBJECT_ID
        }
        ids = {eid: b for eid, b in ids.items() if eid in live}
        for eid in self._robot_entity_ids:
            ids[eid] = ROBOT_ID
        lut = np.full(max(ids, default=0) + 1, -1, np.int64)
        for eid, b in ids.items():
            lut[eid] = b
        return lut
