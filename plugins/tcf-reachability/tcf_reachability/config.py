"""Parameters of the reachability checkers ``ik`` and ``ompl`` (Hydra structured configs).

SI units: metres, radians, seconds. Only OmegaConf-friendly types and no heavy import:
this module is imported when plugins are listed and configs are composed.

``OmplConfig`` extends ``IkConfig``: the ``ompl`` checker solves the same IK goals with the
same solver and parameters, then plans the joint-space path to the first one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

from tcf.errors import ConfigError


@dataclass
class IkConfig:
    """Damped least-squares IK on the robot backend's URDF (pinocchio)."""

    name: str = "ik"
    max_iterations: int = 200  # DLS iterations per attempt (seeded start or one restart)
    tolerance_position: float = 1e-3  # a waypoint is reached within this tool-origin distance (m)
    tolerance_rotation: float = 1e-2  # ... and this rotation angle between tool frames (rad)
    damping: float = 1e-4  # lambda^2 added to J J^T (m^2 / rad^2): bounded steps near singularities
    restarts: int = 5  # random restarts (uniform within the limits, seeded) after the seeded attempt
    max_step: float = 0.3  # largest joint change of one iteration (rad, max over joints)
    joint_limit_margin: float = 0.01  # solutions keep this far inside every joint limit (rad)
    stall_iterations: int = 20  # an attempt stops when its error fell < 1 % over this many iterations
    # Wall-clock budget of one check() (s), IK of all waypoints: a safety net, not what decides.
    # The iteration budget (max_iterations x (1 + restarts) per waypoint, about 0.1 s of work
    # at most) ends every check long before it, so the answer does not depend on the machine's
    # speed; past it the decision stops with reachability_timeout (never "unreachable").
    time_limit: float = 10.0
    check_predicted_grasp: bool = True  # pushes: also solve the grasp at the predicted final place (Sec. 3.5)

    def __post_init__(self) -> None:
        positive = {
            "max_iterations": self.max_iterations,
            "tolerance_position": self.tolerance_position,
            "tolerance_rotation": self.tolerance_rotation,
            "max_step": self.max_step,
            "stall_iterations": self.stall_iterations,
            "time_limit": self.time_limit,
        }
        for key, value in positive.items():
            if not value > 0:
                raise ConfigError(f"reachability.{key} must be positive, got {value}")
        if self.damping < 0 or self.restarts < 0 or self.joint_limit_margin < 0:
            raise ConfigError(
                f"reachability.damping ({self.damping}), restarts ({self.restarts}) and "
                f"joint_limit_margin ({self.joint_limit_margin}) must be >= 0"
            )


@dataclass
class OmplConfig(IkConfig):
    """IK goals (the ``IkConfig`` fields) plus an OMPL joint-space path from ``q_start`` to the first one.

    The path is collision-checked (pinocchio + coal) between the arm's links and the table,
    the bin, the obstacles given to ``set_obstacles`` and, optionally, the arm itself.
    """

    name: str = "ompl"
    planner: str = "RRTConnect"  # any geometric planner of ompl.geometric: RRT, RRTstar, PRM, KPIECE1, ...
    planning_time: float = 1.0  # OMPL solve() time limit (s); no path within it = infeasible
    try_direct: bool = True  # first check the straight joint motion; plan only when it collides
    simplify: bool = True  # shortcut the path until it stops improving (deterministic, no time bound)
    interpolate: bool = False  # return the path densified to validity_resolution (else its vertices)
    validity_resolution: float = 0.02  # largest joint-space step between checked states on a motion (rad)
    padding: float = 0.01  # arm-environment clearance counted as collision (m)
    self_collision: bool = True  # check non-adjacent link pairs (pairs touching at home are skipped)
    finger_width: Optional[float] = None  # finger opening of the collision model (m); None = gripper open
    # The table: taken from the robot backend's loaded scene (ctx.robot.scene.table) when there
    # is one, else from these values (the defaults of tcf.scenes.spec.TableSpec).
    use_scene: bool = True  # also takes the bin from the scene
    table_center: List[float] = field(default_factory=lambda: [0.65, 0.0])  # x, y of the top's centre (m)
    table_size: List[float] = field(default_factory=lambda: [0.8, 1.0])  # x, y extent of the top (m)
    table_height: float = 0.0  # z of the top face in world (m)
    table_thickness: float = 0.05  # (m)
    seed_offset: int = 0  # added to ctx.seed for OMPL's RNG (sweeps over planner randomness)
    log_level: str = "warn"  # OMPL's console output: debug | info | warn | error | none

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.planning_time > 0 or not self.validity_resolution > 0:
            raise ConfigError(
                f"reachability.planning_time ({self.planning_time}) and validity_resolution "
                f"({self.validity_resolution}) must be positive"
            )
        if self.padding < 0:
            raise ConfigError(f"reachability.padding must be >= 0, got {self.padding}")
        if self.log_level not in ("debug", "info", "warn", "error", "none"):
            raise ConfigError(
                f"reachability.log_level {self.log_level!r} is not one of debug, info, warn, error, none"
            )
        if len(self.table_center) != 2 or len(self.table_size) != 2 or min(self.table_size) <= 0:
            raise ConfigError(
                f"reachability.table_center {self.table_center} / table_size {self.table_size} "
                "must be two values each (x, y in m), sizes positive"
            )
