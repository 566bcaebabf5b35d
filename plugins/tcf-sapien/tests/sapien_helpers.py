"""Helpers of the tcf-sapien tests: the SAPIEN hooks of the shared Panda suites (tcf.testing.panda_contract)."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import sapien

from tcf.pose import Pose
from tcf_sapien.backend import SapienRobot, create
from tcf_sapien.config import SapienConfig


def ik_for_tool(robot: SapienRobot, tool: Pose) -> np.ndarray:
    """Arm joints (rad) that put the tool frame at ``tool`` (world), by SAPIEN's pinocchio IK.

    Seeded with the current configuration; only the 7 arm joints move (the fingers keep
    their values). The arm's base is at the world origin (default config).
    """
    art = robot.articulation
    model = art.create_pinocchio_model()
    hand = tool @ robot.arm.tool_offset.inverse()
    x, y, z, w = hand.quat_xyzw
    link = [lk.name for lk in art.get_links()].index(robot.arm.ee_link)
    active = [j.name for j in art.get_active_joints()]
    mask = np.array([name in robot.arm.joint_names for name in active], dtype=np.int32)
    with warnings.catch_warnings():  # SAPIEN's wrapper uses a pinocchio attribute pinocchio deprecates
        warnings.simplefilter("ignore", DeprecationWarning)
        q, ok, _ = model.compute_inverse_kinematics(
            link, sapien.Pose(hand.translation, [w, x, y, z]), initial_qpos=art.get_qpos(), active_qmask=mask,
            max_iterations=1000,
        )
    assert ok, f"IK failed for {tool.translation}"
    idx = [active.index(n) for n in robot.arm.joint_names]
    return np.clip(np.asarray(q, float)[idx], robot.arm.lower, robot.arm.upper)


class SapienPanda:
    """The engine hooks of tcf.testing.panda_contract's suites, on SAPIEN: the default config without
    the renderer (these tests take no pictures), plus overrides."""

    def make_robot(self, **overrides: Any) -> SapienRobot:
        return create(SapienConfig(**{"render": False, **overrides}))

    def ik_for_tool(self, robot: SapienRobot, tool: Pose) -> np.ndarray:
        return ik_for_tool(robot, tool)

    def finger_contacts(self, robot: SapienRobot, name: str) -> tuple[set[str], np.ndarray]:
        box = robot.object_entity(name).name
        arm = {lk.name for lk in robot.articulation.get_links()}
        points, links = [], set()
        for contact in robot.sapien_scene.physx_system.get_contacts():
            names = {b.entity.name for b in contact.bodies}
            if box in names and names & arm:
                links |= names & arm
                points += [np.asarray(p.position, float) for p in contact.points]
        return links, np.array(points)

    def object_mass(self, robot: SapienRobot, name: str) -> float:
        return robot.object_entity(name).find_component_by_type(sapien.physx.PhysxRigidDynamicComponent).mass
