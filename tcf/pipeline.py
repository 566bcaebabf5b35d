"""Building the configured backends and capturing a scene: the first stage of every run.

The backends are built from the composed config through the registry (never imported
here), the scene is resolved and loaded into the robot backend, and the sensor captures
it. :func:`write_capture` writes what a capture holds into a run folder.
"""

from __future__ import annotations

import json
import logging
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tcf.errors import ConfigError
from tcf.interfaces.robot import RobotBackend
from tcf.interfaces.sensor import Capture, DepthSensor
from tcf.registry import BuildContext, Registry, get_registry
from tcf.scenes.resolve import resolve_scene, write_scene
from tcf.scenes.spec import SceneSpec

log = logging.getLogger("tcf")


@dataclass
class World:
    """The scene loaded into a robot backend, with the sensor that watches it."""

    scene: SceneSpec
    robot: RobotBackend
    sensor: DepthSensor
    timings: dict[str, float] = field(default_factory=dict)

    def close(self) -> None:
        """Release the robot backend."""
        self.robot.close()


def build(kind: str, cfg: DictConfig, ctx: BuildContext, registry: Registry | None = None) -> Any:
    """Instantiate the backend that ``cfg[kind]`` selects."""
    node = cfg.get(kind)
    if node is None:
        raise ConfigError(f"no {kind} selected", f"choose one with {kind}=NAME (see `tcf-plugins`)")
    return (registry or get_registry()).create(kind, node, ctx)


def make_world(cfg: DictConfig, run_dir: Path | None = None, registry: Registry | None = None) -> World:
    """Resolve the scene, build the robot backend and the sensor, and load the scene."""
    timings: dict[str, float] = {}
    ctx = BuildContext(seed=int(cfg.seed), run_dir=run_dir)
    t0 = time.perf_counter()
    scene = resolve_scene(cfg.scene)
    timings["scene"] = time.perf_counter() - t0
    log.info("scene %s: %d objects", scene.name, len(scene.objects))

    t0 = time.perf_counter()
    robot = build("robot", cfg, ctx, registry)
    ctx.robot = robot
    try:
        robot.load_scene(scene)
        sensor = build("sensor", cfg, ctx, registry)
    except BaseException:
        robot.close()
        raise
    timings["load"] = time.perf_counter() - t0
    log.info("robot %s loaded the scene in %.2f s", cfg.robot.name, timings["load"])
    return World(scene, robot, sensor, timings)


def depth_png(depth: np.ndarray) -> np.ndarray:
    """uint16 depth in millimetres, 0 where invalid (the usual depth-PNG convention)."""
    mm = np.where(np.isfinite(depth), np.round(depth * 1000.0), 0.0)
    return np.clip(mm, 0, 65535).astype(np.uint16)


def write_capture(capture: Capture, run_dir: Path, images: bool = True, cloud: bool = True) -> dict[str, Any]:
    """Write ``cloud.ply``, ``rgb.png``, ``depth.png`` and ``capture.json``; returns the JSON record."""
    import cv2

    run_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if cloud:
        capture.cloud.write_ply(run_dir / "cloud.ply")
    if images:
        cv2.imwrite(str(run_dir / "rgb.png"), cv2.cvtColor(capture.rgb, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(run_dir / "depth.png"), depth_png(capture.depth))
    record = {
        "frame": capture.cloud.frame,
        "points": len(capture.cloud),
        "valid_points": capture.cloud.num_valid,
        "image_shape": list(capture.depth.shape),
        "intrinsics": capture.intrinsics.to_dict(),
        "extrinsics": {"camera_in_world": capture.pose.to_dict(), "matrix": capture.pose.matrix.tolist()},
        "depth_png": "uint16 millimetres, 0 = no measurement",
        "timings": {**capture.timings, "write": time.perf_counter() - t0},
    }
    (run_dir / "capture.json").write_text(json.dumps(record, indent=2) + "\n")
    return record


def write_resolved(cfg: DictConfig, scene: SceneSpec, run_dir: Path) -> None:
    """Write the resolved scene (``scene.yaml``, loadable with ``scene.file=``) and config."""
    run_dir.mkdir(parents=True, exist_ok=True)
    write_scene(scene, run_dir / "scene.yaml")
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))


@dataclass
class SceneState:
    """What perception and state generation made of one cloud."""

    perception: Any  # tcf.perception.pipeline.PerceptionResult
    state: Any  # tcf.state.generator.StateResult | None (None when the table frame is not world)
    timings: dict[str, float] = field(default_factory=dict)
    excluded: list[dict[str, Any]] = field(default_factory=list)  # segments left out (tcf.perception.regions)


def state_config(cfg: DictConfig, robot_gripper: Any = None) -> Any:
    """The run's :class:`~tcf.state.config.StateConfig` (``cfg.state``), with the robot's tool frame
    when ``robot_gripper`` (the robot backend's measured ``GripperParams``) is given, and the robot's
    opening (m) where ``state.gripper.opening_width`` is null (without a robot at hand: the
    configured ``robot.opening_width``)."""
    from tcf.registry import to_dataclass
    from tcf.state.config import StateConfig

    robot = cfg.get("robot")
    opening = robot.get("opening_width") if robot is not None else None
    return to_dataclass(cfg.state, StateConfig).with_robot_tool(robot_gripper, opening)


def perception_configs(cfg: DictConfig, robot_gripper: Any = None) -> tuple[Any, Any]:
    """``(PerceptionConfig, StateConfig)`` of the run (``cfg.perception``, :func:`state_config`)."""
    from tcf.perception.config import PerceptionConfig
    from tcf.registry import to_dataclass

    return to_dataclass(cfg.perception, PerceptionConfig), state_config(cfg, robot_gripper)


_KINDS: dict[tuple[tuple[str, ...], str], Any] = {}


def action_kinds(cfg: DictConfig) -> Any:
    """The run's :class:`~tcf.actions.kinds.ActionKinds` (``cfg.actions``; the thesis's grasp and push
    when absent), each kind built with its ``cfg.action_params.<name>`` overrides (a run gives them as
    ``+action_params.nudge.length=0.02``), once per process, list of names and overrides."""
    from tcf.actions.kinds import THESIS_KINDS, build_kinds, thesis_kinds

    names = tuple(cfg.get("actions") or THESIS_KINDS)
    raw = cfg.get("action_params") or {}
    params = OmegaConf.to_container(raw, resolve=True) if OmegaConf.is_config(raw) else dict(raw)
    unused = sorted(set(params) - set(names))
    if unused:
        raise ConfigError(f"action_params has keys {unused} for kinds the run does not use (actions={list(names)})",
                          f"add them to actions=[{','.join([*names, *unused])}] or drop +action_params.{unused[0]}")
    if names == THESIS_KINDS and not params:
        return thesis_kinds()
    key = (names, json.dumps(params, sort_keys=True, default=str))
    if key not in _KINDS:
        _KINDS[key] = build_kinds(names, params=params)
    return _KINDS[key]


def perceive_state(cloud: Any, segmenter: Any, checker: Any, cfg: DictConfig, robot_gripper: Any = None,
                   exclude: Any = None, configs: tuple[Any, Any] | None = None) -> SceneState:
    """Perceive ``cloud`` (segment, model) and generate the symbolic state with ``checker``.

    ``robot_gripper``: the robot backend's measured gripper (``robot.arm.gripper``), whose tool
    frame the state's grasp and push poses then use (``state.tool_from_robot``); None without a robot.
    ``exclude``: ``inside(points (N, 3), m) -> (N,) bool``, regions known not to be the table (the
    robot's bin): the objects whose centroid is inside are left out before state generation
    (:func:`tcf.perception.regions.exclude_regions`; they are ``SceneState.excluded``).
    ``configs``: ``(PerceptionConfig, StateConfig)`` of ``cfg`` as :func:`perception_configs` makes
    them, for a caller that perceives many clouds with one config (converting them costs ~10 ms).
    """
    from tcf.perception.pipeline import perceive
    from tcf.perception.regions import exclude_regions
    from tcf.state.generator import generate_state

    pcfg, scfg = configs if configs is not None else perception_configs(cfg, robot_gripper)
    t0 = time.perf_counter()
    perception = perceive(cloud, segmenter, pcfg, seed=int(cfg.seed))
    excluded = exclude_regions(perception, exclude) if exclude is not None else []
    t1 = time.perf_counter()
    log.info(
        "perception: table + %d objects in %.3f s (%s)",
        len(perception.objects),
        t1 - t0,
        ", ".join(f"{k} {v * 1000:.0f} ms" for k, v in perception.timings.items() if k != "total"),
    )
    state = generate_state(perception.objects, perception.plane, checker, scfg, action_kinds(cfg))
    t2 = time.perf_counter()
    log.info(
        "state: %d facts, %d narrow-phase queries in %.1f ms",
        len(state.state.facts),
        state.narrow_phase_queries,
        (t2 - t1) * 1000,
    )
    return SceneState(perception, state, {"perception": t1 - t0, "state": t2 - t1}, excluded)
