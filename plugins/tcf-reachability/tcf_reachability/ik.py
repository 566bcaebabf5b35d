"""The ``ik`` reachability checker: damped least-squares IK for every waypoint of an action.

Frames and units: waypoints are tool poses in ``world`` (the robot base frame); joint
values are radians in ``ArmModel.joint_names`` order; times are wall-clock seconds.

What is checked (thesis Sec. 3.5 and Ch. 5): every waypoint of the action, in order: a
grasp's ``post_grasp``, ``approach``, ``grasp``; a push's ``pre_push``, ``pushing``,
``midway``, ``end``, ``post_push``, then (``check_predicted_grasp``) the waypoints of the
object's grasp at its predicted final place (``Action.predicted``, a push's ``predicted_grasp``: post-grasp,
approach, grasp), reported as ``predicted_post_grasp``, ``predicted_approach``, ``predicted_grasp``. An action is feasible when every one of them has a solution.

Continuity: each waypoint is seeded with the previous waypoint's solution (the first one
with ``q_start``), so consecutive solutions belong to one arm posture and the executed
joint path is short; random restarts (uniform within the limits) follow only when the seeded
attempt fails. The predicted grasp is a later action, started from home after the push
(Sec. 5.1): it is seeded with ``q_start``.

Determinism: the restarts of waypoint ``k`` draw from ``numpy.random.default_rng([seed, k])``,
so the same action, ``q_start`` and seed give the same answer whatever was checked before
(``time_limit`` is a wall-clock safety net: a check it cuts short is ``timed_out``, no answer).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from tcf.actions import Action
from tcf.errors import PluginError
from tcf.interfaces.reachability import ReachabilityResult
from tcf.interfaces.robot import ArmModel
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf_reachability.config import IkConfig
from tcf_reachability.kinematics import ArmKinematics, IkSolution, IkTimeout

PREDICTED_PREFIX = "predicted_"


@dataclass
class WaypointReport:
    """How one waypoint was solved.

    Attributes:
        name: the waypoint's name (``predicted_<name>`` for the predicted grasp of a push).
        solved: both tolerances met.
        q: the solution (rad), or the best configuration found when not solved; None when
            the time limit stopped the solver on this waypoint.
        position_error: tool-origin distance to the target at ``q`` (m).
        rotation_error: rotation angle to the target at ``q`` (rad).
        iterations: DLS iterations spent on it.
        attempts: 1 = solved from the seed; more = random restarts used (or all, when failed).
    """

    name: str
    solved: bool
    q: np.ndarray | None
    position_error: float = float("nan")
    rotation_error: float = float("nan")
    iterations: int = 0
    attempts: int = 0


@dataclass
class ReachResult(ReachabilityResult):
    """A :class:`ReachabilityResult` with a per-waypoint report.

    ``joint_path`` holds what the robot backend executes, in order: first (``ompl`` only) the
    planned path's intermediate states from ``q_start`` to the first waypoint, then one
    solution per waypoint of ``action.waypoints``. When infeasible it holds the part solved
    before the failure. ``labels`` names each entry (``"path"`` or the waypoint's name).

    Attributes:
        waypoints: every waypoint tried, in order (including ``predicted_*``).
        predicted_path: the predicted grasp's solutions (not part of this action's motion).
    """

    waypoints: list[WaypointReport] = field(default_factory=list)
    predicted_path: list[np.ndarray] = field(default_factory=list)


def arm_of(ctx: BuildContext | None, who: str) -> ArmModel:
    """The ArmModel of ``ctx.robot``, or a PluginError saying the robot backend is needed."""
    robot = getattr(ctx, "robot", None) if ctx is not None else None
    if robot is None:
        raise PluginError(
            f"the {who} reachability checker needs the robot backend's arm model (BuildContext.robot is None)",
            "build the robot backend first and pass it: BuildContext(seed=..., robot=robot)",
        )
    arm = getattr(robot, "arm", None)
    if arm is None:
        raise PluginError(
            f"the {who} reachability checker needs the robot backend's arm model, and "
            f"{type(robot).__name__} has no `arm` attribute",
            "use a robot backend that implements tcf.interfaces.robot.RobotBackend",
        )
    return cast(ArmModel, arm)


def _check_pose(name: str, pose: Pose) -> None:
    if pose.frame not in ("world", ""):
        raise ValueError(f"waypoint {name!r} is a pose in frame {pose.frame!r}; reachability needs 'world' poses")


#: Waypoint poses are rounded to this grid (m for translations, unitless rotation entries)
#: before the IK: the perception before them ran on BLAS kernels that the CPU selects (a
#: cloud transform, a PCA), which leave last-bit differences between machines (about 1e-15);
#: on the grid the IK sees the same numbers, solves them in a fixed order (kinematics._step)
#: and the robot executes the same joints. 1e-9 is far below every tolerance (1 mm, 0.01 rad).
POSE_GRID = 1e-9


def _on_grid(pose: Pose) -> Pose:
    """``pose`` with its rotation and translation rounded to :data:`POSE_GRID` (see there)."""
    return Pose(np.round(np.asarray(pose.rotation, float) / POSE_GRID) * POSE_GRID,
                np.round(np.asarray(pose.translation, float) / POSE_GRID) * POSE_GRID, pose.frame, pose.child)


class WaypointSolver:
    """Solves the waypoints of an action in order, with continuity and one time budget."""

    def __init__(self, kin: ArmKinematics, cfg: IkConfig, seed: int) -> None:
        self.kin = kin
        self.cfg = cfg
        self.seed = int(seed)

    def targets(self, action: Action) -> tuple[list[tuple[str, Pose]], list[tuple[str, Pose]]]:
        """The action's own waypoints and the predicted grasp waypoints (renamed ``predicted_*``)."""
        own = list(action.waypoints)
        predicted: list[tuple[str, Pose]] = []
        if self.cfg.check_predicted_grasp:  # the action it prepares (a push's grasp at the new place)
            predicted = [(PREDICTED_PREFIX + n, p) for n, p in action.predicted]
        for name, pose in own + predicted:
            _check_pose(name, pose)
        return [(n, _on_grid(p)) for n, p in own], [(n, _on_grid(p)) for n, p in predicted]

    def check_start(self, q_start: np.ndarray) -> np.ndarray:
        """``q_start`` as a finite (dof,) float array, or a ValueError."""
        q = np.asarray(q_start, dtype=float).reshape(-1)
        dof = len(self.kin.arm.joint_names)
        if q.shape != (dof,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q_start must be {dof} finite joint values (rad), got {np.asarray(q_start).tolist()}")
        return q

    def solve(self, action: Action, q_start: np.ndarray, t0: float) -> ReachResult:
        """IK of every waypoint of ``action`` from ``q_start``; ``t0`` is the check's start time."""
        q_start = self.check_start(q_start)
        own, predicted = self.targets(action)
        result = ReachResult(feasible=False)
        if not own:
            result.reason = f"action {action.pddl} has no waypoints"
            result.time = time.perf_counter() - t0
            return result
        deadline = t0 + self.cfg.time_limit
        index = 0
        for group, seed_q in ((own, q_start), (predicted, q_start)):
            q_prev = seed_q
            for name, pose in group:
                rng = np.random.default_rng([self.seed, index])
                index += 1
                try:
                    sol: IkSolution = self.kin.solve(pose, q_prev, self.cfg, rng, deadline)
                except IkTimeout:
                    result.waypoints.append(WaypointReport(name, False, None))
                    result.failed_waypoint = name
                    # No answer: the decision stops with reachability_timeout (tcf.decision.backtracking),
                    # it does not count the action unreachable (that depended on the machine's speed).
                    result.timed_out = True
                    result.reason = (f"time limit {self.cfg.time_limit:g} s (reachability.time_limit) reached "
                                     f"while solving the IK of {name!r}")
                    result.time = time.perf_counter() - t0
                    return result
                result.waypoints.append(
                    WaypointReport(
                        name, sol.success, sol.q, sol.position_error, sol.rotation_error, sol.iterations, sol.attempts
                    )
                )
                if not sol.success:
                    result.failed_waypoint = name
                    result.reason = _failure_reason(name, sol, self.cfg.restarts)
                    result.time = time.perf_counter() - t0
                    return result
                if group is own:
                    result.joint_path.append(sol.q)
                    result.labels.append(name)
                else:
                    result.predicted_path.append(sol.q)
                q_prev = sol.q
        result.feasible = True
        result.time = time.perf_counter() - t0
        return result


def _failure_reason(name: str, sol: IkSolution, restarts: int) -> str:
    plural = "" if restarts == 1 else "s"
    text = (
        f"no IK solution for {name!r} within {restarts} restart{plural}: "
        f"position error {sol.position_error:.3g} m, rotation error {sol.rotation_error:.3g} rad"
    )
    if sol.at_limits:
        text += f"; best attempt at the joint limit of {', '.join(sol.at_limits)}"
    return text


class IkChecker:
    """:class:`tcf.interfaces.reachability.ReachabilityChecker` by damped least-squares IK (pinocchio).

    ``check(action, q_start)`` solves the action's waypoints (tool poses in ``world``) from
    ``q_start`` (rad) and returns a :class:`ReachResult`; see the module docstring for which
    waypoints and how they are seeded. No collision checking.
    """

    def __init__(self, cfg: IkConfig, ctx: BuildContext | None = None) -> None:
        self.cfg = cfg
        self.arm = arm_of(ctx, "ik")
        self.kinematics = ArmKinematics(self.arm)
        self._solver = WaypointSolver(self.kinematics, cfg, ctx.seed if ctx is not None else 0)

    def check(self, action: Action, q_start: np.ndarray) -> ReachResult:
        """Solve every waypoint of ``action`` from ``q_start`` (rad); feasible when all are solved."""
        return self._solver.solve(action, q_start, time.perf_counter())

    def forward_kinematics(self, q: np.ndarray) -> Pose:
        """Tool pose (``world`` <- tool) at arm joints ``q`` (rad)."""
        return self.kinematics.fk(q)


def create(cfg: IkConfig, ctx: BuildContext | None = None) -> IkChecker:
    """Registry factory of ``reachability/ik``."""
    return IkChecker(cfg, ctx)
