"""Physics sanity of a simulated world: is every pose finite and inside the workspace?

A simulation step that explodes (interpenetrating bodies pushed apart at huge speed, a
solver divergence) throws bodies far away or makes their poses NaN; an episode that went on
would plan on nonsense or hang in a trajectory that can never converge. The executor checks
after every motion segment and the loop ends the episode with ``stop_reason`` ``physics_error``
and the details, instead. Objects that merely fell off the table are not errors: the robot
backend removes them and the loop reports them as lost.

The workspace (``world`` frame, m) is the table's top grown by ``margin`` on every side, from
``margin`` below the floor-level removal height up to ``height`` above the table top.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tcf.errors import PhysicsError


@dataclass
class Workspace:
    """The box (``world``, m) outside which a simulated body means the physics exploded."""

    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def around(cls, scene: object, margin: float = 1.0, height: float = 2.0) -> Workspace:
        """The table of ``scene`` (a SceneSpec) grown by ``margin`` (m) sideways and down, ``height`` (m) up."""
        t = scene.table  # type: ignore[attr-defined]
        half = np.asarray(t.size, float) / 2
        centre = np.asarray(t.center, float)
        lo = np.array([*(centre - half - margin), t.height - margin - 1.0])
        hi = np.array([*(centre + half + margin), t.height + height])
        return cls(lo, hi)

    def contains(self, point: np.ndarray) -> bool:
        """Whether ``point`` (3,) m, world, is finite and inside the box."""
        p = np.asarray(point, float)
        return bool(np.isfinite(p).all() and (p >= self.lo).all() and (p <= self.hi).all())


def check_world(robot: object, workspace: Workspace, when: str) -> None:
    """Raise :class:`PhysicsError` if a joint value or object pose of ``robot`` is non-finite or out of ``workspace``.

    ``when`` names the moment for the message (e.g. ``after segment push of (push o1 dir2)``).
    """
    q = np.asarray(robot.joint_positions(), float)  # type: ignore[attr-defined]
    if not np.isfinite(q).all():
        raise PhysicsError(f"the simulation exploded {when}: non-finite arm joint values {q.round(3).tolist()}",
                           "lower the robot backend's time step (robot.time_step) or check the scene for interpenetrating objects")
    for name, pose in robot.object_poses().items():  # type: ignore[attr-defined]
        t, r = np.asarray(pose.translation, float), np.asarray(pose.rotation, float)
        if not (np.isfinite(t).all() and np.isfinite(r).all()):
            raise PhysicsError(f"the simulation exploded {when}: object {name} has a non-finite pose",
                               "lower the robot backend's time step (robot.time_step) or check the scene for interpenetrating objects")
        if not workspace.contains(t):
            raise PhysicsError(
                f"the simulation exploded {when}: object {name} was thrown out of the workspace to "
                f"{t.round(3).tolist()} m (workspace {workspace.lo.round(2).tolist()}..{workspace.hi.round(2).tolist()} m)",
                "lower the robot backend's time step (robot.time_step) or check the scene for interpenetrating objects")
