"""The ``ompl`` reachability checker: IK goals plus a collision-free joint-space path (OMPL).

Frames and units: waypoints are tool poses in ``world`` (the robot base frame); joint values
are radians in ``ArmModel.joint_names`` order; lengths metres; times wall-clock seconds.

``check(action, q_start)``:

1. solves the action's waypoints exactly as the ``ik`` checker does (same solver, seeding,
   restarts and predicted grasp; :mod:`tcf_reachability.ik`);
2. finds a collision-free joint path from ``q_start`` to the IK solution of the first
   waypoint (the post-grasp / pre-push pose 30 cm above the table, which the thesis
   reaches from home): the straight joint motion when it is free (``try_direct``), else an
   OMPL plan (``RealVectorStateSpace`` bounded by the arm's limits, ``SimpleSetup``,
   ``cfg.planner``, RRTConnect by default) within ``planning_time``. States and motions (at
   ``validity_resolution`` rad) are collision-checked by :class:`ArmCollisionModel`: the
   arm's links against the table, the bin, the obstacle hulls of :meth:`set_obstacles` and
   the arm itself. The start and the goal are checked first, so a blocked goal is reported
   as such rather than as a planner failure. The moves between the waypoints are not
   planned: they are the short Cartesian moves the thesis executes directly, and they
   touch the object by design.

The result's ``joint_path`` is the path's intermediate states (labels ``"path"``, count
``path_states``; the simplified OMPL vertices, or with ``interpolate`` the path densified to
the validity resolution), then one solution per waypoint. The robot backend moves linearly
in joint space between consecutive entries, which is the motion that was checked.

Determinism: OMPL's RNG is re-seeded (``ompl.util.RNG.setSeed``) from ``ctx.seed`` before a
fresh ``SimpleSetup`` is built for every check, and simplification runs to convergence with
no time bound, so the same inputs and seed give the same path, unless a time limit cuts a
check short (then the answer depends on the machine's speed).
"""

from __future__ import annotations

import time
from typing import Any, Sequence

import numpy as np

from tcf.actions import Action
from tcf.errors import ConfigError
from tcf.registry import BuildContext
from tcf_reachability.collision import ArmCollisionModel, EnvBox
from tcf_reachability.config import OmplConfig
from tcf_reachability.ik import ReachResult, WaypointSolver, arm_of
from tcf_reachability.kinematics import ArmKinematics

_LOG_LEVELS = {"debug": "LOG_DEBUG", "info": "LOG_INFO", "warn": "LOG_WARN", "error": "LOG_ERROR", "none": "LOG_NONE"}


def geometric_planners() -> list[str]:
    """Names of the geometric planners the installed OMPL bindings expose."""
    from ompl import base as ob
    from ompl import geometric as og

    return sorted(
        n for n in dir(og) if isinstance(getattr(og, n), type) and issubclass(getattr(og, n), ob.Planner)
    )


def scene_boxes(scene: Any) -> list[EnvBox]:
    """The table block and the bin's five boxes of a :class:`tcf.scenes.spec.SceneSpec` (world, m).

    The geometry is the PyBullet backend's (``tcf_pybullet.backend``): the table top at
    ``table.height``, the bin a floor and four walls with the rim at ``bin.rim_height``.
    """
    t = scene.table
    boxes = [table_box(t.center, t.size, t.height, t.thickness)]
    b = getattr(scene, "bin", None)
    if b is not None:
        sx, sy, depth = b.size
        w = b.wall
        h = depth - w
        zc = b.rim_height - h / 2
        cx, cy = b.center
        parts = [
            ("bin floor", (sx, sy, w), (0.0, 0.0, b.rim_height - depth + w / 2)),
            ("bin wall -x", (w, sy, h), (-(sx - w) / 2, 0.0, zc)),
            ("bin wall +x", (w, sy, h), ((sx - w) / 2, 0.0, zc)),
            ("bin wall -y", (sx - 2 * w, w, h), (0.0, -(sy - w) / 2, zc)),
            ("bin wall +y", (sx - 2 * w, w, h), (0.0, (sy - w) / 2, zc)),
        ]
        boxes += [EnvBox(n, s, (cx + c[0], cy + c[1], c[2])) for n, s, c in parts]
    return boxes


def table_box(center: Sequence[float], size: Sequence[float], height: float, thickness: float) -> EnvBox:
    """The table as a block: top face at ``height`` (m), ``size`` x, y extents, ``center`` x, y (world)."""
    return EnvBox(
        "table",
        (float(size[0]), float(size[1]), float(thickness)),
        (float(center[0]), float(center[1]), float(height) - float(thickness) / 2),
    )


class OmplChecker:
    """:class:`tcf.interfaces.reachability.ReachabilityChecker` by IK plus OMPL motion planning.

    Beyond the Protocol it has :meth:`set_obstacles` (:class:`tcf.interfaces.reachability.ObstacleAware`):
    the decision loop passes it the object models' convex hulls every iteration, before ``check``.
    """

    def __init__(self, cfg: OmplConfig, ctx: BuildContext | None = None) -> None:
        from ompl import util as ou

        self.cfg = cfg
        self.arm = arm_of(ctx, "ompl")
        self.robot = ctx.robot if ctx is not None else None
        self.seed = int(ctx.seed if ctx is not None else 0) + int(cfg.seed_offset)
        ou.setLogLevel(getattr(ou, _LOG_LEVELS[cfg.log_level]))
        planners = geometric_planners()
        if cfg.planner not in planners:
            raise ConfigError(
                f"reachability.planner {cfg.planner!r} is not an OMPL geometric planner here",
                f"use one of {', '.join(planners)}",
            )
        self.kinematics = ArmKinematics(self.arm, with_geometry=True, finger_width=cfg.finger_width)
        self.collision = ArmCollisionModel(self.kinematics, cfg.padding, cfg.self_collision)
        self._solver = WaypointSolver(self.kinematics, cfg, self.seed)
        self._hulls: list[np.ndarray] = []
        self._boxes: list[EnvBox] | None = None
        self._update_environment()

    # environment -------------------------------------------------------------------
    def set_obstacles(self, hulls: list[np.ndarray]) -> None:
        """Set the obstacles the path must avoid: (K, 3) convex-hull vertices (m) in ``world`` each.

        Replaces the previous obstacles (an empty list removes them). The decision loop
        passes the object models of the current iteration (all of them: the path goes to
        the pose above the object, never down to it).
        """
        hulls = [np.asarray(h, dtype=float) for h in hulls]
        for k, h in enumerate(hulls):
            if h.ndim != 2 or h.shape[1] != 3 or len(h) == 0 or not np.all(np.isfinite(h)):
                raise ValueError(
                    f"set_obstacles: hull {k} must be a non-empty (K, 3) array of finite world points (m), "
                    f"got shape {h.shape}"
                )
        self._hulls = hulls
        self.collision.set_environment(self._boxes or [], hulls)

    def _environment_boxes(self) -> list[EnvBox]:
        scene = getattr(self.robot, "scene", None) if self.cfg.use_scene else None
        if scene is not None and getattr(scene, "table", None) is not None:
            return scene_boxes(scene)
        c = self.cfg
        return [table_box(c.table_center, c.table_size, c.table_height, c.table_thickness)]

    def _update_environment(self) -> None:
        """Follow the robot backend's scene (loaded after this checker was built, or replaced)."""
        boxes = self._environment_boxes()
        if boxes != self._boxes:
            self._boxes = boxes
            self.collision.set_environment(boxes, self._hulls)

    # checking ----------------------------------------------------------------------
    def check(self, action: Action, q_start: np.ndarray) -> ReachResult:
        """IK of every waypoint of ``action``, then a collision-free path from ``q_start`` (rad) to the first."""
        t0 = time.perf_counter()
        result = self._solver.solve(action, q_start, t0)
        if not result.feasible:
            return result
        self._update_environment()
        first = result.labels[0]
        # The IK seeds are clipped the same way; OMPL's state space is bounded by the limits.
        q0 = np.clip(np.asarray(q_start, float), self.arm.lower, self.arm.upper)
        goal = result.joint_path[0]
        problem = None
        if self.collision.in_collision(q0):
            problem = f"the start configuration is in collision ({_pairs(self.collision.colliding_pairs(q0))})"
        elif self.collision.in_collision(goal):
            problem = f"the IK solution of {first!r} is in collision ({_pairs(self.collision.colliding_pairs(goal))})"
        if problem is None:
            path, problem = self.plan(q0, goal, first)
            if path is not None:
                inner = path[1:-1]
                result.joint_path = inner + result.joint_path
                result.labels = ["path"] * len(inner) + result.labels
                result.path_states = len(inner)
        if problem is not None:
            result.feasible = False
            result.failed_waypoint = first
            result.reason = problem
        result.time = time.perf_counter() - t0
        return result

    def plan(
        self, q_start: np.ndarray, q_goal: np.ndarray, goal_name: str = "goal"
    ) -> tuple[list[np.ndarray] | None, str | None]:
        """A collision-free joint path (list of (dof,) rad, from ``q_start`` to ``q_goal``), or None and why."""
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        cfg = self.cfg
        dof = len(self.arm.joint_names)
        if cfg.try_direct and self.motion_is_free(q_start, q_goal):
            # The straight joint-space motion is free (the common case from home to a pose
            # above the table): no search, no randomness.
            return [np.asarray(q_start, float).copy(), np.asarray(q_goal, float).copy()], None
        # Re-seed before anything that owns an RNG is built. OMPL logs an error when the seed
        # changes after sampling started; it re-seeds anyway, so that message is muted.
        level = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_NONE)
        ou.RNG.setSeed(self.seed % (2**31 - 1) + 1)  # OMPL ignores seed 0
        ou.setLogLevel(level)

        space = ob.RealVectorStateSpace(dof)
        bounds = ob.RealVectorBounds(dof)
        for i in range(dof):
            bounds.setLow(i, float(self.arm.lower[i]))
            bounds.setHigh(i, float(self.arm.upper[i]))
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        collision = self.collision

        def valid(state: Any) -> bool:
            return not collision.in_collision(np.fromiter((state[i] for i in range(dof)), float, dof))

        setup.setStateValidityChecker(valid)
        si = setup.getSpaceInformation()
        si.setStateValidityCheckingResolution(cfg.validity_resolution / space.getMaximumExtent())
        start, goal = space.allocState(), space.allocState()
        for i in range(dof):
            start[i] = float(q_start[i])
            goal[i] = float(q_goal[i])
        setup.setStartAndGoalStates(start, goal)
        setup.setPlanner(getattr(og, cfg.planner)(si))
        setup.solve(cfg.planning_time)
        if not setup.haveExactSolutionPath():
            return None, (
                f"no collision-free path from q_start to {goal_name!r} found within "
                f"{cfg.planning_time:g} s ({cfg.planner}, reachability.planning_time)"
            )
        if cfg.simplify:
            setup.simplifySolution()  # no duration: simplifyMax, until no shortcut improves it
        path = setup.getSolutionPath()
        if cfg.interpolate:
            path.interpolate()
        states = [
            np.array([path.getState(k)[i] for i in range(dof)]) for k in range(path.getStateCount())
        ]
        states[0], states[-1] = np.asarray(q_start, float).copy(), np.asarray(q_goal, float).copy()
        return states, None

    def motion_is_free(self, q_a: np.ndarray, q_b: np.ndarray) -> bool:
        """True when the straight joint motion q_a -> q_b is collision-free at ``validity_resolution``.

        The same states OMPL's discrete motion validator checks: the segment cut into
        ``ceil(|q_b - q_a| / validity_resolution)`` equal steps (Euclidean norm in rad).
        """
        q_a, q_b = np.asarray(q_a, float), np.asarray(q_b, float)
        n = max(1, int(np.ceil(np.linalg.norm(q_b - q_a) / self.cfg.validity_resolution)))
        return not any(self.collision.in_collision(q_a + (q_b - q_a) * (k / n)) for k in range(n + 1))


def _pairs(hits: list[tuple[str, str]]) -> str:
    text = ", ".join(f"{a} - {b}" for a, b in hits[:3])
    return text + (f" and {len(hits) - 3} more" if len(hits) > 3 else "")


def create(cfg: OmplConfig, ctx: BuildContext | None = None) -> OmplChecker:
    """Registry factory of ``reachability/ompl``."""
    return OmplChecker(cfg, ctx)


__all__ = ["OmplChecker", "create", "geometric_planners", "scene_boxes", "table_box"]
