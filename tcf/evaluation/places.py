"""Where an object is, by ground truth: on the table, in the bin, or lost (``world`` frame, m).

The places use the robot backend's scene (``robot.scene.table``, ``robot.scene.bin``) and its
true object poses (``robot.object_poses()``): the executor judges outcomes with them, the loop
reports the final counts with them (:class:`tcf.evaluation.episode.EpisodeSummary`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tcf.interfaces.robot import RobotBackend


def in_bin(robot: RobotBackend, position: np.ndarray) -> bool:
    """Whether an object centre (m, world) lies over the bin's outline, below its rim + 20 cm.

    Above the rim too: the objects pile up in the bin (a 15 cm deep box), and one resting on
    the pile is in the bin, not on the table.
    """
    b = robot.scene.bin  # type: ignore[union-attr]
    sx, sy, depth = b.size
    x, y, z = position
    return bool(
        abs(x - b.center[0]) < sx / 2 and abs(y - b.center[1]) < sy / 2 and b.rim_height - depth - 0.02 < z < b.rim_height + 0.20
    )


def on_table(robot: RobotBackend, position: np.ndarray) -> bool:
    """Whether an object centre (m, world) is above the table top, within its outline."""
    t = robot.scene.table  # type: ignore[union-attr]
    x, y, z = position
    return bool(abs(x - t.center[0]) <= t.size[0] / 2 and abs(y - t.center[1]) <= t.size[1] / 2 and z > t.height)


def classify(robot: RobotBackend) -> dict[str, str]:
    """Every scene object's place by ground truth: ``table``, ``bin`` or ``lost`` (fell, gone)."""
    poses = robot.object_poses()
    out: dict[str, str] = {}
    for spec in robot.scene.objects:  # type: ignore[union-attr]
        pose = poses.get(spec.name)
        if pose is None:
            out[spec.name] = "lost"  # removed by the backend (fell below the table)
        elif in_bin(robot, pose.translation):
            out[spec.name] = "bin"
        elif on_table(robot, pose.translation):
            out[spec.name] = "table"
        else:
            out[spec.name] = "lost"
    return out


def in_bin_footprint(robot: Any, point: np.ndarray, margin: float = 0.02) -> Any:
    """Whether ``point`` (m, world; (3,) or (N, 3)) lies over the bin's outline (grown by ``margin``, m).

    Why: the default bin's rim is level with the table top, so its rim points join the table
    plane and objects piled in the bin show up as segments "on the table". A bool for one
    point, a (N,) bool array for N. Only x and y count (the outline seen from above).
    """
    b = robot.scene.bin
    p = np.asarray(point, float)
    inside = (np.abs(p[..., 0] - b.center[0]) < b.size[0] / 2 + margin) & (np.abs(p[..., 1] - b.center[1]) < b.size[1] / 2 + margin)
    return bool(inside) if inside.ndim == 0 else inside


def truth_record(robot: RobotBackend) -> dict[str, Any]:
    """The trace's ground truth of one iteration: ``positions`` (object -> centre, m, world, 4
    decimals) and ``places`` (:func:`classify`)."""
    positions = {n: [round(float(v), 4) for v in p.translation] for n, p in robot.object_poses().items()}
    return {"positions": positions, "places": classify(robot)}
