"""The Franka Panda of the simulated backends: names, home pose, URDF, and its measured gripper.

Every simulator loads the same arm, ``franka_panda/panda.urdf`` of pybullet_data (7-DoF +
parallel gripper), so reachability plugins compute the same kinematics whichever engine
executes the motions. Frames and units: ``world`` is the robot base frame (z up); metres,
radians, newton-metres.

Tool frame and gripper model (measured at start-up from the Panda's collision hulls, in
``panda_hand``; values for the stock URDF):

- The tool frame has the orientation of ``panda_hand``: z is the approach direction (out
  of the palm) and y the closing direction (the finger joints slide along +-y). Its origin
  is the closing point: midway between the two inner finger faces, at mid-height of the
  pads. A pad is the flat inner face of a finger hull (the vertices within
  :data:`PAD_TOLERANCE` of the face closest to the other finger); it spans
  z = 0.0946..0.1121 m in ``panda_hand``, so ``tool_offset`` = translation
  (0, 0, 0.1034) m, identity rotation. The fingertips are 8.8 mm beyond the tool origin.
- Opening: each finger joint value is (nearly) the distance of its inner face from the
  closing point, so the width between the pads is ``q1 + q2 + width_offset``, with the
  offset measured from the hulls (-0.27 mm: the hulls reach 0.13 mm past the joint frames).
- :class:`~tcf.gripper.GripperParams` from the geometry: ``finger_width`` = finger extent
  along x (across the closing direction) = 0.021 m; ``finger_thickness`` = finger extent
  along y at its root = 0.027 m; ``finger_height`` = length of the finger protruding from
  the hand's body along z = 0.046 m (close to the thesis's 4.5 cm); ``palm_width`` /
  ``palm_depth`` / ``palm_height`` = the hand body's extents along y / x / z =
  0.204 / 0.063 / 0.092 m.

This module imports no engine and nothing heavy at import time (the backends' config
modules read its constants when plugins are listed).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable

import numpy as np

from tcf.errors import RobotError
from tcf.gripper import GripperParams

if TYPE_CHECKING:
    from tcf.pose import Pose

ARM_JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
FINGER_JOINTS = ["panda_finger_joint1", "panda_finger_joint2"]  # +y (left) and -y (right) in panda_hand
FINGER_LINKS = ["panda_leftfinger", "panda_rightfinger"]  # the links of FINGER_JOINTS, same order
HAND_LINK = "panda_hand"  # the end-effector link; the tool frame is expressed in it
PAD_TOLERANCE = 1e-3  # hull vertices this close to a finger's inner face belong to its pad (m)

DEFAULT_URDF = "franka_panda/panda.urdf"  # relative to pybullet_data.getDataPath()
URDF_FIX = "use a Franka Panda URDF (pybullet_data franka_panda/panda.urdf)"

# Arm up and back: shoulder tilted back (-1.7 rad), elbow folded, hand pointing down with
# the tool at about (0.07, 0, 0.41) m, behind the table's near edge (x = 0.25 m). Checked by
# rendering (tcf.testing.render_contract, on every backend): from cameras above the table and
# the thesis's Kinect pose, all looking at (0.55, 0, 0), no robot pixel covers the table top.
# Joint order: panda_joint1..7 (rad).
DEFAULT_HOME = [0.0, -1.7, 0.0, -2.8, 0.0, 1.1, 0.785398]
# Per-joint torque limits (N m), the Panda's datasheet efforts, panda_joint1..7.
DEFAULT_JOINT_FORCES = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]


def resolve_urdf(urdf: str, engine: str) -> str:
    """Absolute path of the arm's URDF: ``urdf`` as given when absolute, else inside pybullet_data.

    Raises:
        RobotError: the file does not exist (names ``robot.urdf`` and the fix).
    """
    if os.path.isabs(urdf):
        path = urdf
    else:
        try:
            import pybullet_data  # data only (it does not import pybullet); every backend's plugin requires it
        except ModuleNotFoundError as exc:
            raise RobotError(
                f"{engine} robot: URDF {urdf!r} is relative to pybullet_data, which is not installed",
                "pip install pybullet (it ships pybullet_data), or set robot.urdf to an absolute path",
            ) from exc
        path = os.path.join(pybullet_data.getDataPath(), urdf)
    path = os.path.abspath(path)
    if not os.path.isfile(path):
        raise RobotError(
            f"{engine} robot: URDF {path!r} does not exist",
            "set robot.urdf to a file inside pybullet_data (e.g. franka_panda/panda.urdf) or an absolute path",
        )
    return path


def missing_parts(joints: Iterable[str], links: Iterable[str]) -> list[str]:
    """The Panda joints and links (names) that a loaded URDF lacks, joints first; [] when complete."""
    joints, links = set(joints), set(links)
    return [n for n in ARM_JOINTS + FINGER_JOINTS if n not in joints] + [
        n for n in [HAND_LINK, *FINGER_LINKS] if n not in links
    ]


def check_home(home: np.ndarray, lower: np.ndarray, upper: np.ndarray, engine: str) -> None:
    """Raise a RobotError (naming ``robot.home``) when the home pose (rad) leaves the joint limits."""
    if np.any(home < lower) or np.any(home > upper):
        raise RobotError(
            f"{engine} robot: home {home.tolist()} is outside the joint limits "
            f"[{lower.round(4).tolist()}, {upper.round(4).tolist()}]",
            "fix robot.home",
        )


@dataclass
class GripperGeometry:
    """What :func:`measure_gripper` finds on the finger and hand hulls (m, ``panda_hand``)."""

    tool_offset: Pose  # panda_hand <- tool: the closing point, panda_hand's orientation
    width_offset: float  # width between the pads = q_left + q_right + width_offset (m)
    pad_span: tuple[float, float]  # z range of both pads in panda_hand (m)
    gripper: GripperParams


def measure_gripper(
    left: np.ndarray,
    right: np.ndarray,
    palm: np.ndarray,
    q_left: float,
    q_right: float,
    opening_width: float,
    closing_width: float,
) -> GripperGeometry:
    """The tool frame and gripper of the Panda from its hulls (module docstring).

    ``left``, ``right`` and ``palm`` are (N, 3) hull vertices (m) of the left finger (+y),
    the right finger (-y) and the hand, in ``panda_hand``, with the finger joints at
    ``q_left`` and ``q_right`` (m). ``opening_width`` and ``closing_width`` (m) are the
    configured gripper's (they go into the returned GripperParams as they are).
    """
    from tcf.pose import Pose  # scipy: not at import time (the config modules import this one)

    # The inner faces: the left finger (+y) faces -y, the right finger faces +y.
    y_in_left, y_in_right = left[:, 1].min(), right[:, 1].max()
    pad_l = left[left[:, 1] < y_in_left + PAD_TOLERANCE]
    pad_r = right[right[:, 1] > y_in_right - PAD_TOLERANCE]
    z_lo = max(pad_l[:, 2].min(), pad_r[:, 2].min())
    z_hi = min(pad_l[:, 2].max(), pad_r[:, 2].max())
    closing_point = np.array(
        [
            0.5 * (0.5 * (pad_l[:, 0].min() + pad_l[:, 0].max()) + 0.5 * (pad_r[:, 0].min() + pad_r[:, 0].max())),
            0.5 * (y_in_left + y_in_right),
            0.5 * (z_lo + z_hi),
        ]
    )
    # Width between the pads = q_left + q_right + this (-0.27 mm for the stock Panda).
    width_offset = float((y_in_left - y_in_right) - (q_left + q_right))
    tip = np.vstack([left, right])[:, 2].max()
    gripper = GripperParams(
        opening_width=opening_width,
        closing_width=closing_width,
        finger_width=float(np.ptp(left[:, 0])),
        finger_thickness=float(np.ptp(left[:, 1])),
        finger_height=float(tip - palm[:, 2].max()),
        closing_point_to_tip=float(tip - closing_point[2]),
        palm_width=float(np.ptp(palm[:, 1])),
        palm_height=float(np.ptp(palm[:, 2])),
        palm_depth=float(np.ptp(palm[:, 0])),
    )
    return GripperGeometry(
        tool_offset=Pose(np.eye(3), closing_point, HAND_LINK, "tool"),
        width_offset=width_offset,
        pad_span=(float(z_lo), float(z_hi)),
        gripper=gripper,
    )
