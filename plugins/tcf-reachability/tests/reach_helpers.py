"""Helpers of the tcf-reachability tests: hand-built actions, box hulls, PyBullet distance checks."""

from __future__ import annotations

import numpy as np
import pybullet as p

from tcf.actions import GraspAction, PushAction
from tcf.pose import Pose

# Top-down tool frame: columns x, y, z in world, z = (0, 0, -1) the approach direction.
DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


def tool(xyz: tuple[float, float, float], rotation: np.ndarray = DOWN) -> Pose:
    """A tool pose in world at ``xyz`` (m)."""
    return Pose(rotation, np.asarray(xyz, float), "world", "tool")


def grasp_action(x: float, y: float, z: float, obj: str = "o0") -> GraspAction:
    """Top-down grasp at (x, y, z) with the thesis's post-grasp (+30 cm) and approach (+10 cm) poses."""
    return GraspAction(
        obj,
        [("post_grasp", tool((x, y, z + 0.30))), ("approach", tool((x, y, z + 0.10))), ("grasp", tool((x, y, z)))],
    )


def push_action(
    start: tuple[float, float], length: float, z: float, predicted_xy: tuple[float, float]
) -> PushAction:
    """Push along +x from ``start`` (x, y) by ``length`` (m) at tool height ``z``; grasp at ``predicted_xy``."""
    x0, y0 = start
    # Wide pushing pose (Eq. 5.1.1): x = -push, y = n x push, z = -n.
    rot = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]).T
    end = x0 + length
    gx, gy = predicted_xy
    return PushAction(
        "o0",
        [
            ("pre_push", tool((x0, y0, z + 0.30), rot)),
            ("pushing", tool((x0, y0, z), rot)),
            ("midway", tool(((x0 + end) / 2, y0, z), rot)),
            ("end", tool((end, y0, z), rot)),
            ("post_push", tool((end, y0, z + 0.30), rot)),
        ],
        direction="dir1",
        length=length,
        predicted_grasp=[("approach", tool((gx, gy, 0.125))), ("grasp", tool((gx, gy, 0.025)))],
    )


def box_hull(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> np.ndarray:
    """(8, 3) corners (m, world) of the axis-aligned box [lo, hi]."""
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])], float)


def set_arm(robot, q: np.ndarray) -> None:  # type: ignore[no-untyped-def]
    """Teleport the PyBullet arm to joints ``q`` (rad) (kinematic checks only: no stepping)."""
    cid, body = robot.client_id, robot.robot_body
    joints = range(p.getNumJoints(body, physicsClientId=cid))
    index = {p.getJointInfo(body, j, physicsClientId=cid)[1].decode(): j for j in joints}
    for name, value in zip(robot.arm.joint_names, q):
        p.resetJointState(body, index[name], float(value), 0.0, physicsClientId=cid)


def min_distance(robot, body: int, q: np.ndarray, horizon: float = 0.05) -> float:  # type: ignore[no-untyped-def]
    """Smallest PyBullet distance (m, negative = penetration) between the arm at ``q`` and ``body``."""
    set_arm(robot, q)
    pts = p.getClosestPoints(robot.robot_body, body, horizon, physicsClientId=robot.client_id)
    return min((c[8] for c in pts), default=horizon)


def densify(path: list[np.ndarray], step: float = 0.01) -> list[np.ndarray]:
    """The piecewise-linear joint path through ``path`` sampled every ``step`` rad (max over joints)."""
    out = [np.asarray(path[0], float)]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.abs(np.asarray(b) - a).max() / step)))
        out += [a + (b - a) * k / n for k in range(1, n + 1)]
    return out
