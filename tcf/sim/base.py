"""SimulatedRobot: a simulated Panda at a table, everything but the engine calls.

Implements :class:`tcf.interfaces.robot.RobotBackend` for a physics engine that a subclass
wraps: the PyBullet and SAPIEN backends are subclasses, and a third simulator adds only its
engine calls. Frames and units: every pose is in ``world``, the robot base frame (z up);
metres, radians, seconds of simulated time, kilograms.

What is shared (here, in this order, so every engine builds the same world the same way):

- The world: an empty engine world, then the arm (:mod:`tcf.sim.panda`) at the base pose
  with no self-collision, its joints and links checked, its :class:`ArmModel` measured once
  from the freshly loaded hulls, the finger travel limited to ``opening_width``, the arm at
  ``home`` and the gripper open, commanded to stay there.
- The scene (``load_scene``): the table block, the open bin (a floor and four walls), then
  the objects in scene order, each checked (size, mass, shape, mesh file, unique name)
  before the engine builds it; a failed load leaves an empty world, never half a scene;
  the objects settle for ``load_settle_time`` and ``sim_time`` restarts at 0.
- Bodies: every body gets an integer id (the engine's, or its place: robot 0, table 1, bin 2,
  objects 3.. in scene order), a scene name and a material tag, which label the pictures.
- Motion: trajectories (:func:`tcf.trajectory.follow_joint_path`), the gripper's settle loop
  (within 0.1 mm of the target, or blocked for 50 ms, or ``gripper_timeout``), stepping,
  objects that fall ``remove_below`` under the table top leaving the scene, the life cycle.

The engine hooks a subclass writes (each says what it must do; none is called before
``_open_engine``): ``_open_engine``, ``_close_engine``, ``_new_world``, ``_load_arm``,
``_bind_arm``, ``_joint_limits``, ``_gripper_hulls``, ``_configure_arm``, ``_reset_arm``,
``_command_arm``, ``_command_fingers``, ``_drive_fingers`` (optional), ``_fingers_stopped``
(optional), ``_simulate``, ``_arm_positions``, ``_finger_positions``, ``_hand_pose``,
``_prepare_scene`` (optional), ``_make_table``, ``_make_bin``, ``_make_object``, ``_body_id``,
``_object_pose``, ``_object_height``, ``_place_object``, ``_remove_object`` and ``render``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import logging
import os
from typing import Any, Callable

import numpy as np

from tcf.errors import RobotError, SceneError
from tcf.interfaces.robot import ArmModel, TrajectoryResult
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.sim.config import SimRobotConfig
from tcf.sim.panda import ARM_JOINTS, HAND_LINK, URDF_FIX, check_home, measure_gripper, missing_parts, resolve_urdf
from tcf.trajectory import checked_waypoints, follow_joint_path

log = logging.getLogger(__name__)

RESERVED_NAMES = ("table", "bin", "robot")  # no scene object may take these names
# A body's place in the world, the id of a backend that numbers its bodies itself (SAPIEN).
ROBOT_INDEX, TABLE_INDEX, BIN_INDEX, FIRST_OBJECT_INDEX = 0, 1, 2, 3


class SceneLoadError(RobotError, SceneError):
    """A scene object cannot be built (bad shape, missing mesh): both a robot and a scene error."""


def present_ids(segmentation: np.ndarray) -> list[int]:
    """The distinct ids of an integer image, ascending: a histogram when they span a small range
    (body ids do: 0.5 ms for 640x480 against 3 ms for ``np.unique``'s sort), else ``np.unique``."""
    flat = np.asarray(segmentation).reshape(-1)
    if flat.size == 0:
        return []
    lo, hi = int(flat.min()), int(flat.max())
    if hi - lo > 1 << 16:
        return [int(b) for b in np.unique(flat)]
    return [int(b) + lo for b in np.flatnonzero(np.bincount(flat - lo if lo else flat))]


def table_block(scene: SceneSpec) -> tuple[list[float], list[float]]:
    """Half extents and centre (m, world) of the table block of ``scene``: its top at ``height``.

    Raises:
        SceneLoadError: the table's size, centre or thickness is not a valid block.
    """
    t = scene.table
    if len(t.size) != 2 or len(t.center) != 2 or min(t.size) <= 0 or t.thickness <= 0:
        raise SceneLoadError(f"scene {scene.name!r}: table size {t.size}, center {t.center}, "
                             f"thickness {t.thickness} are not a valid block", "use positive sizes in m")
    half = [t.size[0] / 2, t.size[1] / 2, t.thickness / 2]
    return half, [t.center[0], t.center[1], t.height - t.thickness / 2]


def bin_parts(scene: SceneSpec) -> tuple[list[list[float]], list[list[float]]]:
    """Half extents and centres (m, in the bin's frame at ``(center, 0)``) of the bin's five boxes:
    the floor, the -x / +x walls, then the -y / +y walls between them; rim at ``rim_height``.

    Raises:
        SceneLoadError: the size and wall do not make an open box.
    """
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
    return halves, centres


def object_shape(obj: ObjectSpec) -> tuple[list[float], str]:
    """The checked size (3 lengths, m) of a scene object and its mesh file (absolute; "" unless a mesh).

    Raises:
        SceneLoadError: non-positive size or mass, a cylinder with two diameters, a missing
            mesh file or an unknown shape (each names the object and the fix).
    """
    size = [float(s) for s in obj.size]
    if len(size) != 3 or min(size) <= 0:
        raise SceneLoadError(f"object {obj.name!r}: size {obj.size} must be 3 positive lengths (m)")
    if obj.mass <= 0:
        raise SceneLoadError(f"object {obj.name!r}: mass {obj.mass} kg must be positive")
    if obj.shape == "box":
        return size, ""
    if obj.shape == "cylinder":
        if abs(size[0] - size[1]) > 1e-9:
            raise SceneLoadError(
                f"object {obj.name!r}: a cylinder's size is (diameter, diameter, height), got {obj.size}",
                "give the same diameter twice",
            )
        return size, ""
    if obj.shape == "mesh":
        path = os.path.abspath(obj.mesh) if obj.mesh else ""
        if not obj.mesh or not os.path.isfile(path):
            raise SceneLoadError(
                f"object {obj.name!r}: mesh file {obj.mesh!r} does not exist"
                + (f" (resolved to {path})" if obj.mesh else ""),
                "set the object's `mesh` to an existing .obj/.stl file",
            )
        return size, path
    raise SceneLoadError(f"object {obj.name!r}: unknown shape {obj.shape!r}", "use box, cylinder or mesh")


class SimulatedRobot(ABC):
    """A Franka Panda, a table, a bin and the scene's objects in a simulated world (module docstring).

    Implements :class:`tcf.interfaces.robot.RobotBackend`. Poses are in ``world`` (the robot
    base frame), joint values in rad, widths in m, times in simulated seconds. A subclass sets
    ``engine`` (the name its messages start with) and writes the engine hooks.
    """

    engine: str = "simulated"
    arm: ArmModel

    def __init__(self, cfg: SimRobotConfig, ctx: BuildContext | None = None) -> None:
        self.cfg = cfg
        self.ctx = ctx or BuildContext()
        self._closed = True  # nothing to release until the engine is open
        self._urdf = resolve_urdf(cfg.urdf, self.engine)
        self._scene_spec: SceneSpec | None = None
        self._objects: dict[str, Any] = {}  # scene name -> engine handle, objects still in the scene
        self._object_ids: dict[str, int] = {}  # scene name -> body id
        self._body_names: dict[int, str] = {}  # body id -> scene name (robot, table, bin, objects)
        self._body_materials: dict[int, str] = {}  # body id -> material tag
        self._steps = 0
        self._arm_model: ArmModel | None = None
        self._open_engine()
        self._closed = False
        self._reset_world()

    # ------------------------------------------------------------------------------------
    # world construction
    # ------------------------------------------------------------------------------------
    def _reset_world(self) -> None:
        """Empty the world and load the arm at home (gripper open); sim_time restarts at 0."""
        self._new_world()
        self._objects, self._object_ids = {}, {}
        self._body_names, self._body_materials = {}, {}
        self._steps = 0
        robot, joints, links = self._load_arm()
        missing = missing_parts(joints, links)
        if missing:
            raise RobotError(f"{self.engine} robot: {self._urdf!r} has no joint/link {', '.join(missing)}", URDF_FIX)
        self._bind_arm(joints, links)
        self._register(robot, ROBOT_INDEX, "robot", "diffuse")
        if self._arm_model is None:  # geometry is measured once, from the freshly loaded URDF
            self._arm_model = self._measure_arm()
            self.arm = self._arm_model
        # Limit the finger travel to the configured opening: the simulated gripper is then
        # exactly what GripperParams(opening_width) describes.
        finger_upper = self._finger_q(self.cfg.opening_width)
        self._configure_arm(finger_upper)
        home = np.asarray(self.cfg.home, float)
        self._reset_arm(home, finger_upper)
        self._command_arm(home, np.zeros(7))
        self._command_fingers(finger_upper)

    def _measure_arm(self) -> ArmModel:
        """The ArmModel: joint limits from the engine, tool frame and gripper from the finger/hand hulls."""
        lower, upper = self._joint_limits()
        home = np.asarray(self.cfg.home, float)
        check_home(home, lower, upper, self.engine)
        left, right, palm, q_left, q_right = self._gripper_hulls()
        geometry = measure_gripper(left, right, palm, q_left, q_right, self.cfg.opening_width, self.cfg.closing_width)
        self._width_offset = geometry.width_offset
        self._tool_offset = geometry.tool_offset
        self._pad_span = geometry.pad_span
        return ArmModel(
            urdf_path=self._urdf,
            joint_names=list(ARM_JOINTS),
            lower=lower,
            upper=upper,
            home=home.copy(),
            ee_link=HAND_LINK,
            tool_offset=self._tool_offset,
            gripper=geometry.gripper,
        )

    @property
    def pad_span(self) -> tuple[float, float]:
        """z range (m, ``panda_hand``) where both finger pads are: a centred grasp's contacts lie in it."""
        return self._pad_span

    def load_scene(self, scene: SceneSpec) -> None:
        """Build the table, the bin and the objects of ``scene`` (world frame), replacing any
        previous scene, with the arm at home and the gripper open; the objects then settle for
        ``load_settle_time`` s of simulated time and ``sim_time`` restarts at 0.

        On an error (:class:`RobotError`, naming the object and the fix) the world is left
        empty (arm at home, no scene), never half built.
        """
        self._check_open()
        self._scene_spec = None
        try:
            self._reset_world()
            self._build_scene(scene)
        except BaseException:
            self._scene_spec = None
            self._reset_world()
            raise
        self._scene_spec = scene
        self._step_n(int(round(self.cfg.load_settle_time / self.cfg.time_step)))
        self._steps = 0

    def _build_scene(self, scene: SceneSpec) -> None:
        """Create the table, bin and object bodies of ``scene`` in the (empty) world."""
        half, centre = table_block(scene)
        self._prepare_scene(scene)
        table = self._make_table(scene.table, half, centre)
        self._register(table, TABLE_INDEX, "table", scene.table.material)
        halves, centres = bin_parts(scene)
        self._register(self._make_bin(scene.bin, halves, centres), BIN_INDEX, "bin", "diffuse")
        for k, obj in enumerate(scene.objects):
            if obj.name in self._objects or obj.name in RESERVED_NAMES:
                raise SceneLoadError(f"scene {scene.name!r}: object name {obj.name!r} is used twice or reserved",
                                     "give every object a unique name")
            size, mesh = object_shape(obj)
            handle = self._make_object(obj, size, mesh)
            self._objects[obj.name] = handle
            self._object_ids[obj.name] = self._register(handle, FIRST_OBJECT_INDEX + k, obj.name, obj.material)

    def _register(self, handle: Any, index: int, name: str, material: str) -> int:
        """Record a body's id (:meth:`_body_id`), scene name and material tag; return the id."""
        body_id = self._body_id(handle, index, name)
        self._body_names[body_id] = name
        self._body_materials[body_id] = material
        return body_id

    def _labels(self, segmentation: np.ndarray) -> tuple[dict[int, str], dict[int, str]]:
        """``body_names`` and ``body_materials`` of a picture: the registered bodies in ``segmentation``."""
        names = {b: self._body_names[b] for b in present_ids(segmentation) if b in self._body_names}
        return names, {b: self._body_materials.get(b, "diffuse") for b in names}

    # ------------------------------------------------------------------------------------
    # control and stepping
    # ------------------------------------------------------------------------------------
    def _step_n(self, n: int) -> None:
        """``n`` physics steps with the current commands, then drop the objects that fell off."""
        n = max(int(n), 0)
        self._simulate(n)
        self._steps += n
        self._drop_fallen()

    def _drop_fallen(self) -> None:
        """Remove objects that fell off the table (they are no longer in the scene)."""
        if self._scene_spec is None:
            return
        floor = self._scene_spec.table.height - self.cfg.remove_below
        for name, handle in list(self._objects.items()):
            if self._object_height(handle) < floor:
                log.info("%s robot: object %s fell below z=%.3f m and leaves the scene", self.engine, name, floor)
                self._remove_object(handle)
                del self._objects[name]
                body_id = self._object_ids.pop(name)
                self._body_names.pop(body_id, None)
                self._body_materials.pop(body_id, None)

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
        return self._arm_positions()

    def tool_pose(self) -> Pose:
        """Current tool-frame pose (``world`` <- ``tool``): hand link frame composed with ``arm.tool_offset``."""
        self._check_open()
        return self._hand_pose() @ self._tool_offset

    def execute_trajectory(self, waypoints: np.ndarray, duration: float) -> TrajectoryResult:
        """Follow (K, 7) joint waypoints (rad) from the current configuration over ``duration`` s.

        The path is piecewise linear in joint space through the waypoints, timed by one
        minimum-jerk profile over its whole length (smooth start and stop, no stop at the
        waypoints), with velocity feed-forward. When ``duration`` would exceed
        ``max_joint_velocity`` it is lengthened (said in ``message``). After the nominal time
        the last waypoint is held for at most ``settle_timeout`` s until the error is within
        ``reach_tolerance``. The gripper keeps its command; objects react physically.
        ``final_error`` is max |q - q_goal| (rad) and ``duration`` the simulated time used (s).
        """
        self._check_open()
        wp = checked_waypoints(waypoints, self.arm, self.engine)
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
        q = self._finger_positions()
        return float(q[0] + q[1] + self._width_offset)

    def set_gripper(self, width: float) -> float:
        """Move the fingers towards ``width`` (m, clipped to [0, opening_width]); return the width reached.

        The fingers are driven with the force limit ``gripper_force`` at ``gripper_velocity``
        (:meth:`_drive_fingers`); physics steps until the fingers stop (within 0.1 mm of the
        target, or blocked by an object for 50 ms) or ``gripper_timeout``. Closing on an object
        stops at the object, so the width returned is then larger than the one asked. The arm
        holds its last command meanwhile.
        """
        self._check_open()
        target = float(np.clip(width, 0.0, self.cfg.opening_width))
        opening = target > self.gripper_width() + 1e-4
        drive = self._drive_fingers(target, opening)
        dt = self.cfg.time_step
        max_steps = int(round(self.cfg.gripper_timeout / dt))
        still, prev = 0, self.gripper_width()
        for k in range(max_steps):
            commanded = drive()
            self._step_n(1)
            w = self.gripper_width()
            # Settled: within 0.1 mm of the target, or not moving (blocked by an object) for 50 ms.
            still = still + 1 if abs(w - prev) < 2e-5 else 0
            prev = w
            if k > 10 and commanded and (abs(w - target) < 1e-4 or still * dt >= 0.05):
                break
        self._fingers_stopped(opening)
        return self.gripper_width()

    def _drive_fingers(self, target: float, opening: bool) -> Callable[[], bool]:
        """Start moving the fingers to ``target`` width (m); return what to call before each physics
        step: it updates the finger command and says whether the command has reached the target.

        Default: one command to the target's joint value, reached at once (an engine whose
        position control limits the finger speed itself)."""
        self._command_fingers(self._finger_q(target))
        return lambda: True

    def _fingers_stopped(self, opening: bool) -> None:
        """Called when ``set_gripper`` has settled (``opening``: the fingers moved apart). Default: nothing."""

    # ------------------------------------------------------------------------------------
    # state
    # ------------------------------------------------------------------------------------
    @property
    def scene(self) -> SceneSpec | None:
        """The loaded scene spec (materials, sizes, ...), or None before ``load_scene``."""
        return self._scene_spec

    def object_handle(self, name: str) -> Any:
        """The engine's handle (body id, entity, ...) of the scene object ``name``."""
        try:
            return self._objects[name]
        except KeyError:
            raise RobotError(
                f"{self.engine} robot: no object {name!r} in the scene; objects: {sorted(self._objects)}"
            ) from None

    def object_specs(self) -> dict[str, ObjectSpec]:
        """The specs (shape, size, ``material`` tag, ...) of the objects still in the scene, by name."""
        if self._scene_spec is None:
            return {}
        return {o.name: o for o in self._scene_spec.objects if o.name in self._objects}

    def object_poses(self) -> dict[str, Pose]:
        """Ground-truth poses (``world`` <- object, child = object name) of the objects still in the scene."""
        self._check_open()
        return {name: self._object_pose(handle, name) for name, handle in self._objects.items()}

    def set_object_pose(self, name: str, pose: Pose) -> None:
        """Place object ``name`` at ``pose`` (``world`` <- object) with zero velocity."""
        self._check_open()
        self._place_object(self.object_handle(name), pose)

    # ------------------------------------------------------------------------------------
    # life cycle
    # ------------------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise RobotError(f"{self.engine} robot: the backend is closed", "create a new one")

    def close(self) -> None:
        """Release the engine's world (idempotent)."""
        if getattr(self, "_closed", True):
            return
        self._closed = True
        self._objects = {}
        self._close_engine()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: the engine may be gone already
            pass

    def __enter__(self) -> SimulatedRobot:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------------------------
    # engine hooks: a subclass implements these (the module docstring lists them)
    # ------------------------------------------------------------------------------------
    @abstractmethod
    def _open_engine(self) -> None:
        """Start the engine (connect, create the render system); called once, before ``_new_world``."""

    @abstractmethod
    def _close_engine(self) -> None:
        """Release the engine's world and resources; called once, by ``close``."""

    @abstractmethod
    def _new_world(self) -> None:
        """Replace the world by an empty one with the physics parameters (time step, gravity, solver)."""

    @abstractmethod
    def _load_arm(self) -> tuple[Any, dict[str, Any], dict[str, Any]]:
        """Load ``self._urdf`` at ``cfg.base_position`` / ``cfg.base_rpy`` with a fixed base and no
        self-collision; return the arm's handle and its joints and links by URDF name."""

    @abstractmethod
    def _bind_arm(self, joints: dict[str, Any], links: dict[str, Any]) -> None:
        """Keep the handles of the Panda's joints and links (:mod:`tcf.sim.panda`) from ``_load_arm``'s maps."""

    @abstractmethod
    def _joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) limits (rad, float64) of the 7 arm joints, in ``ARM_JOINTS`` order."""

    @abstractmethod
    def _gripper_hulls(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
        """The collision hull vertices (m, ``panda_hand``) of the left finger, the right finger and
        the hand, and the two finger joint values (m) they were read at."""

    @abstractmethod
    def _configure_arm(self, finger_upper: float) -> None:
        """Set up the arm's drives, friction and finger travel (0..``finger_upper`` m per finger)."""

    @abstractmethod
    def _reset_arm(self, home: np.ndarray, finger_q: float) -> None:
        """Put the arm at ``home`` (rad) and both fingers at ``finger_q`` (m), at rest."""

    @abstractmethod
    def _command_arm(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Drive the 7 arm joints towards ``q`` (rad) with feed-forward velocity ``qd`` (rad/s)."""

    @abstractmethod
    def _command_fingers(self, q_finger: float) -> None:
        """Drive both finger joints to ``q_finger`` (m each) with the gripper force limit."""

    @abstractmethod
    def _simulate(self, n: int) -> None:
        """``n`` >= 0 physics steps of ``cfg.time_step`` with the current commands."""

    @abstractmethod
    def _arm_positions(self) -> np.ndarray:
        """The 7 arm joint values (rad), in ``ARM_JOINTS`` order."""

    @abstractmethod
    def _finger_positions(self) -> np.ndarray:
        """The two finger joint values (m), in ``FINGER_JOINTS`` order."""

    @abstractmethod
    def _hand_pose(self) -> Pose:
        """Pose (``world`` <- ``panda_hand``) of the hand link's URDF frame."""

    def _prepare_scene(self, scene: SceneSpec) -> None:
        """Called before the scene's first body is built (e.g. to set scene-wide materials). Default: nothing."""

    @abstractmethod
    def _make_table(self, table: TableSpec, half: list[float], centre: list[float]) -> Any:
        """A static box of half extents ``half`` at ``centre`` (m, world) with the table's colour and friction."""

    @abstractmethod
    def _make_bin(self, spec: BinSpec, halves: list[list[float]], centres: list[list[float]]) -> Any:
        """One static body of the boxes ``halves`` at ``centres`` (m, relative to ``(spec.center, 0)``)."""

    @abstractmethod
    def _make_object(self, obj: ObjectSpec, size: list[float], mesh: str) -> Any:
        """One dynamic body of the checked ``obj`` (box, cylinder along z, or convex ``mesh`` file scaled by
        ``size``) at its pose, with its mass and friction; its frame is the centre of its bounding box."""

    @abstractmethod
    def _body_id(self, handle: Any, index: int, name: str) -> int:
        """The id of body ``handle`` in the segmentation of ``render`` (``index``: its place, robot 0, table 1,
        bin 2, objects 3..); an engine that numbers its bodies itself may return its own id."""

    @abstractmethod
    def _object_pose(self, handle: Any, name: str) -> Pose:
        """Pose (``world`` <- ``name``) of an object body."""

    @abstractmethod
    def _object_height(self, handle: Any) -> float:
        """z (m, world) of an object body's frame (read after every step: keep it cheap)."""

    @abstractmethod
    def _place_object(self, handle: Any, pose: Pose) -> None:
        """Put an object body at ``pose`` (world) with zero linear and angular velocity."""

    @abstractmethod
    def _remove_object(self, handle: Any) -> None:
        """Remove an object body from the world (it fell off the table)."""
