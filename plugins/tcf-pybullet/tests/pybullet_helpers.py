"""Helpers of the tcf-pybullet tests: the PyBullet hooks of the shared Panda suites (tcf.testing.panda_contract)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pybullet

from tcf.pose import Pose
from tcf_pybullet.backend import PybulletRobot, create
from tcf_pybullet.config import PybulletConfig


def ik_for_tool(robot: PybulletRobot, tool: Pose) -> np.ndarray:
    """Arm joints (rad) that put the tool frame at ``tool`` (world), by PyBullet's own IK.

    The IK is seeded with the robot's current state (calculateInverseKinematics does not
    change it). ``currentPositions`` is deliberately not passed: with it, PyBullet 3.2.7's
    solution misses the target by 5 cm.
    """
    hand = tool @ robot.arm.tool_offset.inverse()
    q = pybullet.calculateInverseKinematics(
        robot.robot_body,
        robot.link_index(robot.arm.ee_link),
        list(hand.translation),
        list(hand.quat_xyzw),
        maxNumIterations=500,
        residualThreshold=1e-7,
        physicsClientId=robot.client_id,
    )
    return np.clip(np.array(q[:7]), robot.arm.lower, robot.arm.upper)


def _link_name(robot: PybulletRobot, link: int) -> str:
    """URDF name of the arm's link ``link`` (PyBullet's index, -1 for the base)."""
    c = {"physicsClientId": robot.client_id}
    if link == -1:
        return pybullet.getBodyInfo(robot.robot_body, **c)[0].decode()
    return pybullet.getJointInfo(robot.robot_body, link, **c)[12].decode()


class PybulletPanda:
    """The engine hooks of tcf.testing.panda_contract's suites, on PyBullet (default config + overrides)."""

    def make_robot(self, **overrides: Any) -> PybulletRobot:
        return create(PybulletConfig(**overrides))

    def ik_for_tool(self, robot: PybulletRobot, tool: Pose) -> np.ndarray:
        return ik_for_tool(robot, tool)

    def finger_contacts(self, robot: PybulletRobot, name: str) -> tuple[set[str], np.ndarray]:
        c = {"physicsClientId": robot.client_id}
        contacts = pybullet.getContactPoints(robot.robot_body, robot.object_body(name), **c)
        links = {_link_name(robot, cp[3]) for cp in contacts}
        return links, np.array([cp[5] for cp in contacts])  # positionOnA: the points on the robot

    def object_mass(self, robot: PybulletRobot, name: str) -> float:
        return pybullet.getDynamicsInfo(robot.object_body(name), -1, physicsClientId=robot.client_id)[0]
