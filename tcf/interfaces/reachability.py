"""The reachability checker: can the arm perform an action's waypoints?

Contract: ``check(action, q_start)`` solves every waypoint of ``action`` (tool poses in
``world``) from the current joint configuration ``q_start`` (rad) and returns a
:class:`ReachabilityResult` whose joint solutions the robot backend can execute, or says
which waypoint failed and why. Seeded: the same inputs give the same answer.

A checker that plans collision-free paths may also offer ``set_obstacles(hulls)``
(:class:`ObstacleAware`): (K, 3) world vertex arrays of the object models, replacing the
previous set. The loop gives them every iteration to its checker (the physical pre-checks,
:class:`tcf.decision.checks.PhysicalChecks`), which passes them on to a plugin that offers
it. The table and bin come from the robot backend's ``scene``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from tcf.actions import Action


@dataclass
class ReachabilityResult:
    """Feasibility of an action: the joint path to execute (rad), or the failing waypoint.

    Attributes:
        feasible: every waypoint (and the path to the first one, if planned) is reachable.
        joint_path: what the robot backend executes, in order: planned path states from
            ``q_start`` first (``path_states`` of them), then one solution per waypoint; when
            infeasible, the part solved before the failure.
        labels: one per ``joint_path`` entry: ``"path"`` or the waypoint's name.
        path_states: how many leading ``joint_path`` entries are planned path states.
        failed_waypoint: the waypoint that failed, or None.
        reason: why it failed, for people and the trace.
        time: wall-clock seconds of the check.
        timed_out: the check's wall-clock budget ran out before an answer (``feasible`` is
            False but nothing was proved unreachable; ``reason`` names the key to raise).
    """

    feasible: bool
    joint_path: list[np.ndarray] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    path_states: int = 0
    failed_waypoint: str | None = None
    reason: str = ""
    time: float = 0.0
    timed_out: bool = False


@runtime_checkable
class ReachabilityChecker(Protocol):
    """Inverse kinematics and/or motion planning for an action."""

    def check(self, action: Action, q_start: np.ndarray) -> ReachabilityResult:
        """Solve the waypoints of ``action`` starting from ``q_start`` (rad)."""


@runtime_checkable
class ObstacleAware(Protocol):
    """The optional part of a reachability checker: obstacles its paths must avoid."""

    def set_obstacles(self, hulls: list[np.ndarray]) -> None:
        """Replace the obstacles by ``hulls``: (K, 3) convex-hull vertices (m) in ``world`` each."""
