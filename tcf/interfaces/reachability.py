"""The reachability checker: can the arm perform an action's waypoints?

Contract: ``check(action, q_start)`` solves every waypoint of ``action`` (tool poses in
``world``) from the current joint configuration ``q_start`` (rad) and returns a
:class:`ReachabilityResult` whose joint solutions the robot backend can execute, or says
which waypoint failed and why. Seeded: the same inputs give the same answer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from tcf.actions import Action


@dataclass
class ReachabilityResult:
    """Feasibility of an action: joint solutions per waypoint (rad), or the failing waypoint."""

    feasible: bool
    joint_path: list[np.ndarray] = field(default_factory=list)
    failed_waypoint: str | None = None
    reason: str = ""
    time: float = 0.0


@runtime_checkable
class ReachabilityChecker(Protocol):
    """Inverse kinematics and/or motion planning for an action."""

    def check(self, action: Action, q_start: np.ndarray) -> ReachabilityResult:
        """Solve the waypoints of ``action`` starting from ``q_start`` (rad)."""
