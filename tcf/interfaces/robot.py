"""The robot backend: the simulated (or real) world with an arm, a gripper and a camera.

Frames: every pose is in ``world`` (the robot base frame, z up). Joint values are radians,
widths metres, durations seconds of simulated time.

Contract (checked by ``tcf.testing.contracts.RobotContract``, defined in ``tcf/testing/robot_contract.py``):
- ``load_scene`` builds the table, the bin and the objects of a :class:`SceneSpec` and puts
  the arm at ``arm.home``; calling it again replaces the previous scene.
- ``object_poses`` returns the ground-truth pose of every object still in the scene, keyed
  by the scene's object names; an object keeps its name for the whole episode.
- ``execute_trajectory`` follows joint-space waypoints with physics stepping (objects react)
  and reports the joint error at the end; it never teleports objects.
- ``set_gripper`` moves the fingers towards a width and returns the width reached
  (larger than asked when closing on an object between the fingers).
- ``render`` returns RGB, z-depth (m) and a segmentation mask for a camera pose in ``world``.
- The same scene, seed and commands give the same result (deterministic stepping).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from tcf.camera import CameraSpec, RenderedFrame
from tcf.gripper import GripperParams
from tcf.pose import Pose
from tcf.scenes.spec import SceneSpec


@dataclass
class ArmModel:
    """The kinematic model of the arm as the backend loads it (shared with reachability).

    Attributes:
        urdf_path: the URDF file the backend loaded (reachability plugins load the same one).
        joint_names: the controlled arm joints, in order.
        lower, upper: joint limits (rad).
        home: the home configuration (rad), out of the camera's view.
        ee_link: the URDF link the tool frame is attached to.
        tool_offset: pose of the tool frame (origin at the fingers' closing point) in ``ee_link``.
        gripper: the gripper's parameters.
    """

    urdf_path: str
    joint_names: list[str]
    lower: np.ndarray
    upper: np.ndarray
    home: np.ndarray
    ee_link: str
    tool_offset: Pose
    gripper: GripperParams = field(default_factory=GripperParams)


@dataclass
class TrajectoryResult:
    """How a joint trajectory went: reached or not, final joint error (rad), simulated time (s)."""

    reached: bool
    final_error: float
    duration: float
    message: str = ""


@runtime_checkable
class RobotBackend(Protocol):
    """A world with an arm, a gripper, the scene's bodies and a renderer."""

    arm: ArmModel
    scene: SceneSpec | None  # the scene last loaded (table and bin for motion planning), None before

    def load_scene(self, scene: SceneSpec) -> None:
        """Build the scene (replacing any previous one) and move the arm home."""

    def object_poses(self) -> dict[str, Pose]:
        """Ground-truth poses (``world`` <- object) of the objects in the scene, by name."""

    def set_object_pose(self, name: str, pose: Pose) -> None:
        """Place object ``name`` at ``pose`` (``world`` <- object), at rest; for fault injection and tests."""

    def joint_positions(self) -> np.ndarray:
        """Current arm joint values (rad), in ``arm.joint_names`` order."""

    def tool_pose(self) -> Pose:
        """Current tool-frame pose in ``world``."""

    def execute_trajectory(self, waypoints: np.ndarray, duration: float) -> TrajectoryResult:
        """Follow (K, dof) joint waypoints (rad) over ``duration`` seconds, stepping physics."""

    def set_gripper(self, width: float) -> float:
        """Move the fingers towards ``width`` (m, clipped to the gripper's range); return the width reached."""

    def gripper_width(self) -> float:
        """Current distance between the fingers (m)."""

    def step(self, duration: float) -> None:
        """Advance the simulation by ``duration`` seconds with the current commands."""

    def render(self, camera: CameraSpec) -> RenderedFrame:
        """Render RGB, z-depth and segmentation for ``camera`` (pose in ``world``)."""

    @property
    def sim_time(self) -> float:
        """Simulated seconds since ``load_scene``."""

    def close(self) -> None:
        """Release the engine (idempotent)."""
