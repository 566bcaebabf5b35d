"""Manipulation actions with their end-effector waypoints.

Waypoints are tool-frame poses in ``world`` (see :mod:`tcf.gripper` for the tool frame), in
the order the robot visits them. Lengths are metres.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np

from tcf.pose import Pose


@dataclass
class Action(ABC):
    """A ground action of the plan, with the geometry needed to check and execute it."""

    obj: str
    waypoints: list[tuple[str, Pose]] = field(default_factory=list)

    @property
    @abstractmethod
    def kind(self) -> str:
        """``grasp`` or ``push``."""

    @property
    @abstractmethod
    def pddl(self) -> str:
        """The action as it appears in a plan, e.g. ``(grasp o1)``."""


@dataclass
class GraspAction(Action):
    """Grasp ``obj`` from above: post-grasp (30 cm above), approach (10 cm back), grasp."""

    @property
    def kind(self) -> str:
        return "grasp"

    @property
    def pddl(self) -> str:
        return f"(grasp {self.obj})"


@dataclass
class PushAction(Action):
    """Push ``obj`` along ``direction`` by ``length`` (m) at symbolic ``cost``.

    Waypoints: pre-push (30 cm above), pushing pose (closed gripper 5 cm behind the object),
    midway, end, post-push (30 cm above the end).
    """

    direction: str = "dir1"
    length: float = 0.0
    cost: int = 1
    # The grasp's waypoints (post-grasp, approach, grasp) at the object's predicted final place
    # (checked for reach, Sec. 3.5).
    predicted_grasp: list[tuple[str, Pose]] = field(default_factory=list)

    @property
    def kind(self) -> str:
        return "push"

    @property
    def pddl(self) -> str:
        return f"(push {self.obj} {self.direction})"

    def unit_vector(self) -> np.ndarray:
        """The push's direction in ``world`` (unit (3,)): from the pushing pose to the end pose."""
        poses = dict(self.waypoints)
        d = np.asarray(poses["end"].translation, float) - np.asarray(poses["pushing"].translation, float)
        return d / max(float(np.linalg.norm(d)), 1e-9)
