"""The Hydra configuration of tcf: the top-level schema and the ConfigStore entries.

``conf/config.yaml`` composes one option per config group. The groups named after the
backend kinds (``sensor``, ``robot``, ...) hold one structured config per registered
backend, stored here from the registry: ``tcf robot=NAME`` works for any installed plugin
without a YAML file, and a misspelt key or a wrong type is rejected against the plugin's
dataclass. YAML files in ``conf/<group>/`` are presets on top of those schemas.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional

from hydra.core.config_store import ConfigNode, ConfigStore

from tcf.errors import ConfigError
from tcf.faults import FaultsConfig
from tcf.perception.config import PerceptionConfig
from tcf.registry import KIND_NAMES, Registry
from tcf.scenes.spec import SceneConfig
from tcf.state.config import StateConfig

CONF_DIR = Path(__file__).resolve().parent / "conf"


@dataclass
class OutputConfig:
    """What a run writes besides its JSON results."""

    images: bool = True  # rgb.png, depth.png
    cloud: bool = True  # cloud.ply
    report: bool = True  # report.html: the episode's page (tcf.report), written also when it fails
    animation: bool = True  # episode.gif: overview-camera frames after every trajectory (tcf.report.animation)
    animation_width: int = 256  # pixels (4:3)
    animation_interval: float = 4.0  # simulated s between two frames, at least
    progress: bool = True  # tcf-bench sweeps, the soak: k/N, failures, ETA on stderr when it is a terminal


@dataclass
class LoopConfig:
    """The decision loop (``tcf``): stop rules, backtracking and execution speeds (SI units).

    An episode stops when the table is clear, after ``max_steps_factor`` x the initial object
    count iterations, after ``max_failed_iterations`` consecutive iterations without a
    feasible action, or after ``episode_time_limit`` s of wall clock.
    """

    max_steps_factor: int = 3  # iteration limit = this x the scene's initial object count
    max_iterations: Optional[int] = None  # hard cap on iterations (e.g. 1: capture, decide, act once)
    max_backtracks: int = 20  # infeasible first actions per iteration before giving up on it
    # Rule (docs/rules.md): with no plan and nobody out of reach, keep in the goal only the objects a plan
    # removes on their own, so a deadlocked cluster does not stop the rest. false: Sec. 3.5's sub-goals only.
    relational_subgoals: bool = True
    max_failed_iterations: int = 2  # consecutive iterations without a feasible action end the episode
    capture_retries: int = 2  # a capture that fails (SensorError) is tried again this often before the episode stops
    episode_time_limit: float = 900.0  # wall-clock seconds
    joint_speed: float = 0.8  # free moves: peak joint speed (rad/s)
    contact_joint_speed: float = 0.25  # approach -> grasp, lift and pushing moves (rad/s)
    carry_joint_speed: float = 0.4  # carrying a grasped object to the bin (rad/s)
    move_duration: float = 0.5  # shortest duration of one motion segment (s)
    drop_height: float = 0.25  # tool origin above the bin rim when releasing a grasped object (m)
    release_time: float = 0.7  # simulated time for a released object to fall into the bin (s)
    shake: float = 0.6  # wrist tilt (rad) to free an object that stays wedged between the open fingers; 0: off
    release_retries: int = 1  # after releasing, close to check the hand is empty; re-squeeze/open/tilt this often
    # Rule: release low over the lowest spot of the pile seen in the capture; blocks dropped at the bin's
    # centre stacked to a tower the next drop knocked over (packed, 9 blocks: 20 of 54 lost).
    # false: the thesis's drop, drop_height above the bin's centre.
    release_over_pile: bool = True
    release_clearance: float = 0.02  # the released object's bottom this far above the pile (m)
    # The physical pre-checks (tcf.decision.checks) reject an action like an unreachable one (Sec. 3.5),
    # in this order, each on the actions whose kind names it (ActionKind.checks()); their parameters follow.
    checks: list[str] = field(default_factory=lambda: ["grasp_width", "grip_depth", "tipping", "table_edge"])
    # Rule: grasps of objects wider than the open gripper minus this (m) are rejected; boxes of 6.6-7 cm
    # jammed in the 7 cm gripper and stayed in the hand. 0: off (the thesis tries every grasp).
    grasp_width_margin: float = 0.004
    # Rule: pushes that would tip their object (mu h >= e / 2, mu this object-table friction; PyBullet's
    # scenes: 0.48) are rejected; tall thin boxes pushed high toppled. 0: off (also no tipping fallback).
    push_tipping_friction: float = 0.5
    # Rule: grasps whose fingers would hold under this (m) of the object are rejected; grasps raised
    # over a wrong `on` support closed on air, again and again. 0: off.
    min_grip_depth: float = 0.01
    # Rule: pushes leaving their object under this (m) inside the seen table outline are rejected;
    # objects pushed to the near edge fell off. 0: off.
    table_edge_margin: float = 0.04
    # Rule (tcf.decision.last_resorts): with no feasible action, decide again, in this order, with shoves
    # allowed (a deadlock blocked only by the approach test) and with tipping pushes allowed. []: none.
    last_resorts: list[str] = field(default_factory=lambda: ["shove", "tipping"])
    images: bool = True  # write iter_NN.png (camera RGB with labels, directions, chosen action)

    def __post_init__(self) -> None:
        if self.capture_retries < 0:
            raise ConfigError(f"loop.capture_retries must be >= 0, got {self.capture_retries}",
                              "give loop.capture_retries=N (0: a failed capture ends the episode)")
        if self.max_steps_factor < 1 or self.max_backtracks < 1 or self.max_failed_iterations < 1:
            raise ConfigError(
                f"loop.max_steps_factor ({self.max_steps_factor}), max_backtracks ({self.max_backtracks}) and "
                f"max_failed_iterations ({self.max_failed_iterations}) must be >= 1",
                "give whole numbers >= 1, e.g. loop.max_steps_factor=3",
            )
        if self.max_iterations is not None and self.max_iterations < 1:
            raise ConfigError(f"loop.max_iterations must be >= 1 or null, got {self.max_iterations}",
                              "give loop.max_iterations=N (N >= 1) or loop.max_iterations=null")
        if self.push_tipping_friction < 0 or self.grasp_width_margin < 0 or self.min_grip_depth < 0 \
                or self.table_edge_margin < 0:
            raise ConfigError(f"loop.push_tipping_friction ({self.push_tipping_friction}), loop.grasp_width_margin "
                              f"({self.grasp_width_margin} m), loop.min_grip_depth ({self.min_grip_depth} m) and "
                              f"loop.table_edge_margin ({self.table_edge_margin} m) must not be negative",
                              "give e.g. loop.push_tipping_friction=0.5, loop.grasp_width_margin=0.004, loop.min_grip_depth=0.01 (0: off)")
        if not self.release_clearance >= 0:
            raise ConfigError(f"loop.release_clearance must be >= 0 (m), got {self.release_clearance}",
                              "give e.g. loop.release_clearance=0.02")
        from tcf.decision.checks import check_classes
        from tcf.decision.last_resorts import build_last_resorts

        check_classes(self.checks)  # a ConfigError names the known ones
        build_last_resorts(self.last_resorts)
        if not (min(self.joint_speed, self.contact_joint_speed, self.carry_joint_speed) > 0 and self.episode_time_limit > 0):
            raise ConfigError("loop.joint_speed, contact_joint_speed, carry_joint_speed and episode_time_limit must be positive",
                              "give positive values (rad/s, s)")


@dataclass
class TcfConfig:
    """The top-level config: the seed every random choice derives from, and one node per group."""

    seed: int = 0
    sensor: Any = None
    segmenter: Any = None
    collision: Any = None
    planner: Any = None
    reachability: Any = None
    robot: Any = None
    strategy: Any = None  # the decision strategy (symbolic, grasp_only, reactive, or a plugin's)
    predictor: Any = None  # the look-ahead of the first action (geometric: none; physics: tcf-pybullet)
    actions: list[str] = field(default_factory=lambda: ["grasp", "push"])  # the action kinds planned (tcf.actions)
    action_params: dict[str, Any] = field(default_factory=dict)  # kind -> its config overrides: +action_params.nudge.length=0.02
    scene: SceneConfig = field(default_factory=SceneConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    state: StateConfig = field(default_factory=StateConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    loop: LoopConfig = field(default_factory=LoopConfig)
    faults: FaultsConfig = field(default_factory=FaultsConfig)  # fault injection (tcf.faults), off by default
    bench: Any = None  # tcf-bench: the benchmark's parameters (its config group)


@dataclass
class InputConfig:
    """A point cloud file to perceive instead of a simulated capture (``tcf-perceive input=FILE``).

    ``frame`` is the frame of the file's points: ``world`` (robot base, z up) or ``camera``
    (sensor at the origin, OpenCV axes). ``extrinsics`` is the camera pose in ``world``, as 16
    numbers (row-major 4x4), 7 (x, y, z, qx, qy, qz, qw) or 6 (x, y, z, roll, pitch, yaw), in
    metres and radians, or the path of a .npy/.txt 4x4 matrix; with it a ``camera`` cloud is
    moved into ``world`` before perception.
    """

    file: Optional[str] = None
    frame: str = "world"
    extrinsics: Any = None
    # An RGB-D pair instead of a file (tcf.rgbd): depth image (.png/.npy/.exr), optional registered
    # colour image, intrinsics file; depth_scale is metres per depth unit (null: 0.001 for integer
    # images, 1 for float ones). The pair's points are in the camera frame.
    color: Optional[str] = None
    depth: Optional[str] = None
    intrinsics: Optional[str] = None
    depth_scale: Optional[float] = None
    # Applied in the input frame, in this order (tcf.perception.inputs): scale (metres per file unit,
    # 0.001 for millimetres), max_depth (m along the optical axis, camera frame), crop (m, the box
    # [xmin, ymin, zmin, xmax, ymax, zmax]); dropped points become NaN, organized clouds stay organized.
    scale: float = 1.0
    max_depth: Optional[float] = None
    crop: Optional[List[float]] = None


@dataclass
class PerceiveConfig(TcfConfig):
    """``tcf-perceive``: the main config plus the input cloud and an output folder."""

    input: InputConfig = field(default_factory=InputConfig)
    output_dir: Optional[str] = None  # write here instead of the Hydra run directory


_STORED: set[int] = set()


class _LazyConfigNode(ConfigNode):
    """A ConfigStore entry whose structured config is built from its dataclass when Hydra first loads it.

    ``ConfigStore.store`` builds ``OmegaConf.structured`` of every entry at once: 10 ms each, a
    third of a second for the ~35 backends of a full install, of which a run loads five or so.
    Hydra reads an entry only through :meth:`ConfigStore.load` (a copy, then ``node``).
    """

    def __init__(self, name: str, schema: type, group: str, package: str | None, provider: str | None) -> None:
        self.name, self.group, self.package, self.provider = name, group, package, provider
        self._schema = schema
        self._built: dict[str, Any] = {}  # shared by the shallow copies ConfigStore.load makes
        self._own: Any = None  # a copy's node, once Hydra has set it

    @property  # type: ignore[override]
    def node(self) -> Any:
        """The structured config of the schema (built once; Hydra deep-copies it on every load)."""
        if self._own is not None:
            return self._own
        if "node" not in self._built:
            from omegaconf import OmegaConf

            self._built["node"] = OmegaConf.structured(self._schema)
        return self._built["node"]

    @node.setter
    def node(self, value: Any) -> None:
        self._own = value


def _store(group: str, name: str, schema: type, package: str | None = None, provider: str | None = None) -> None:
    """``ConfigStore.instance().store(group=..., name=..., node=schema, ...)``, with the node built on first load."""
    folder = ConfigStore.instance().repo
    for part in group.split("/"):
        folder = folder.setdefault(part, {})
    folder[f"{name}.yaml"] = _LazyConfigNode(f"{name}.yaml", schema, group, package, provider)


def register_configs(registry: Registry) -> None:
    """Put the top-level schema, the scene schema and every backend's config into Hydra's ConfigStore."""
    if id(registry) in _STORED:
        return
    # The top-level schema is a group of its own so an app's primary config can swap it for
    # an extended one (`override schema: perceive`) while reusing conf/config.yaml.
    _store("schema", "tcf", TcfConfig, package="_global_")
    _store("schema", "perceive", PerceiveConfig, package="_global_")
    _store("scene", "base", SceneConfig)
    _store("faults", "base", FaultsConfig)
    for spec in registry.specs():
        _store(spec.kind, spec.name, spec.config, provider=spec.distribution or spec.plugin)
    _STORED.add(id(registry))


def kind_of_group(group: str) -> str | None:
    """The backend kind a config group selects, or None for other groups."""
    return group if group in KIND_NAMES else None
