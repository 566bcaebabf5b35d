"""What an episode runs with: the configured backends, wrapped as the loop uses them.

:func:`build_episode_parts` builds, for :func:`tcf.loop.run_episode`, the segmenter, collision
checker, planner, reachability checker and strategy through the registry (in that order),
wraps the sensor, segmenter, planner and the decisions' reachability checker in the injected
faults (``faults.*``, :mod:`tcf.faults`), puts the physical pre-checks (``loop.checks``,
:class:`tcf.decision.checks.PhysicalChecks`) before the reachability checker of the
decisions, builds the last resorts (``loop.last_resorts``) and the executor. Units SI.
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from tcf.config import LoopConfig
from tcf.decision.checks import PhysicalChecks
from tcf.decision.last_resorts import LastResort, build_last_resorts
from tcf.errors import ConfigError
from tcf.execution import ExecutionParams, Executor
from tcf.faults import FaultInjector, FaultsConfig, FaultyPlanner, FaultyReachability, FaultySegmenter, FaultySensor
from tcf.interfaces.strategy import DecisionStrategy
from tcf.pipeline import World, action_kinds, build, perception_configs
from tcf.registry import BuildContext, to_dataclass
from tcf.sanity import Workspace

log = logging.getLogger("tcf")


@dataclass
class EpisodeParts:
    """One episode's config, world and built parts.

    Attributes:
        sensor, segmenter, planner: the backends (fault-injecting wrappers with ``faults.*``).
        checker: the collision checker of state generation.
        strategy: the decision strategy.
        checks: the reachability checker of the decisions: the physical pre-checks before the
            reachability plugin (which the faults wrap; the executor's own checks never fail by injection).
        last_resorts: ``loop.last_resorts``, in order.
        executor: runs the chosen action on ``world.robot``.
        faults: the fault injector, or None without faults.
        perception_configs: ``(PerceptionConfig, StateConfig)`` of ``cfg`` with the robot's tool
            frame (:func:`tcf.pipeline.perception_configs`), converted once for every iteration.
    """

    cfg: DictConfig
    lcfg: LoopConfig
    world: World
    run_dir: Path
    sensor: Any
    segmenter: Any
    checker: Any
    planner: Any
    strategy: DecisionStrategy
    checks: PhysicalChecks
    last_resorts: list[LastResort]
    executor: Executor
    faults: FaultInjector | None = None
    perception_configs: tuple[Any, Any] | None = None


def build_episode_parts(cfg: DictConfig, lcfg: LoopConfig, world: World, run_dir: Path, registry: Any = None,
                        meta: dict[str, Any] | None = None) -> EpisodeParts:
    """Build the parts of an episode in ``world``; ``meta`` (the trace's) gets ``faults`` and ``state_gripper``."""
    meta = {} if meta is None else meta
    robot = world.robot
    ctx = BuildContext(seed=int(cfg.seed), run_dir=run_dir, robot=robot)
    segmenter, checker, planner, reach, strategy = (
        build(kind, cfg, ctx, registry) for kind in ("segmenter", "collision", "planner", "reachability", "strategy"))
    fcfg = to_dataclass(cfg.faults, FaultsConfig) if cfg.get("faults") is not None else FaultsConfig()
    faults = FaultInjector(fcfg, int(cfg.seed)) if fcfg.any else None
    sensor, decision_reach = world.sensor, reach  # the executor's own IK (the bin's drop pose) never gets injected failures
    if faults is not None:
        meta["faults"] = dict(fcfg.__dict__)
        sensor, segmenter = FaultySensor(sensor, faults), FaultySegmenter(segmenter, faults)
        planner, decision_reach = FaultyPlanner(planner, faults), FaultyReachability(reach, faults)
    kinds = action_kinds(cfg)
    # The look-ahead gets no robot: it predicts from perception only, never from the simulator's truth.
    predictor = (build("predictor", cfg, BuildContext(seed=int(cfg.seed), run_dir=run_dir), registry)
                 if cfg.get("predictor") is not None else None)
    configs = perception_configs(cfg, robot.arm.gripper)
    tool = configs[1].gripper
    robot_opening = float(robot.arm.gripper.opening_width)
    if tool.opening_width > robot_opening + 1e-6:
        raise ConfigError(f"state.gripper.opening_width ({tool.opening_width} m) is wider than robot {cfg.robot.name} "
                          f"opens ({robot_opening} m)",
                          f"give state.gripper.opening_width <= {robot_opening} or null (the robot's opening)")
    # The checks and the executor open the gripper as wide as the state's model of it, no wider.
    checks = PhysicalChecks.from_config(decision_reach, dataclasses.replace(robot.arm.gripper, opening_width=tool.opening_width),
                                        lcfg, kinds, predictor)
    meta["state_gripper"] = dict(tool.__dict__)
    log.info("state: the tool frame's closing point is %.2f cm above the fingertips (%s; state.tool_from_robot); "
             "the gripper opens %.1f cm", 100 * tool.closing_point_to_tip,
             f"robot {cfg.robot.name}" if cfg.state.tool_from_robot else "state.gripper", 100 * tool.opening_width)
    params = ExecutionParams(**{f.name: getattr(lcfg, f.name) for f in dataclasses.fields(ExecutionParams)})
    executor = Executor(robot, reach, params, faults, Workspace.around(world.scene), kinds, tool.opening_width)
    return EpisodeParts(cfg, lcfg, world, run_dir, sensor, segmenter, checker, planner, strategy, checks,
                        build_last_resorts(lcfg.last_resorts), executor, faults, configs)
