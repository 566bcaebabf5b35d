"""Parameters of the PyBullet robot backend (the Hydra structured config of ``robot=pybullet``).

The keys every simulated Panda shares (time step, the arm, the gripper, textures) are
:class:`tcf.sim.config.SimRobotConfig`'s; this module adds PyBullet's own. SI units
throughout: metres, radians, seconds, kilograms, newtons (newton-metres for the revolute
joints). Only OmegaConf-friendly types, and no heavy import: this module is imported when
plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional

from tcf.errors import ConfigError
from tcf.sim.config import SimRobotConfig
from tcf.sim.panda import DEFAULT_HOME  # noqa: F401  (importable from here, as before)


@dataclass
class PybulletConfig(SimRobotConfig):
    """PyBullet backend parameters (SI units; see the comments for each field and SimRobotConfig's)."""

    name: str = "pybullet"

    # --- engine -------------------------------------------------------------------------
    solver_iterations: int = 150  # constraint solver iterations per step (more = stiffer grasps)

    # --- the arm ------------------------------------------------------------------------
    position_gain: float = 0.3  # PyBullet position-control gain (kp, dimensionless)
    velocity_gain: float = 1.0  # PyBullet velocity-control gain (kd, dimensionless)

    # --- the gripper --------------------------------------------------------------------
    finger_coupling: bool = True  # couple the two fingers (q1 = q2) like the Franka hand's mechanism
    finger_coupling_force: float = 100.0  # force limit of the coupling constraint (N)
    finger_spinning_friction: float = 0.1  # torsional friction of the pads (m), resists the object spinning
    grasp_mode: str = "friction"  # "friction" (physical grasp) or "constraint" (fixed joint on close)

    # --- objects ------------------------------------------------------------------------
    object_spinning_friction: float = 0.001  # torsional friction of the objects (m), damps endless spinning
    object_rolling_friction: float = 0.0  # rolling friction of the objects (m)

    # --- rendering ----------------------------------------------------------------------
    render_shadow: bool = False  # TinyRenderer shadows (slower, not needed for depth)
    light_direction: Optional[List[float]] = None  # direction towards the light in world; None = PyBullet's
    texture_dir: Optional[str] = None  # where the texture PNGs are cached; None: <tmp>/tcf-textures-<uid>

    def __post_init__(self) -> None:
        if self.grasp_mode not in ("friction", "constraint"):
            raise ValueError(f"grasp_mode must be 'friction' or 'constraint', got {self.grasp_mode!r}")
        super().__post_init__()


@dataclass
class PhysicsPredictorConfig:
    """``predictor=physics`` (SI units)."""

    name: str = "physics"
    density: float = 500.0  # kg/m^3 of every object (a guess: cardboard to wood)
    friction: float = 0.6  # lateral friction of every contact (a guess)
    hull_shrink: float = 0.003  # perceived hulls shrunk horizontally by this (m): noise makes touching ones overlap
    speed: float = 0.05  # the gripper's speed along the push (m/s)
    descent: float = 0.05  # the gripper comes down from this far above the pushing pose (m)
    time_step: float = 1.0 / 240.0  # s
    settle_time: float = 0.5  # simulated seconds after the push before the outcome is read (s)
    move_threshold: float = 0.01  # a neighbour moved when its centre moved more than this (m)
    min_progress: float = 0.3  # the target "did not move" below this share of the planned length
    topple_angle: float = 0.5  # tilt (rad) past which an object toppled

    def __post_init__(self) -> None:
        positive = ("density", "friction", "speed", "time_step", "move_threshold", "topple_angle")
        bad = [k for k in positive if not getattr(self, k) > 0]
        bad += [k for k in ("hull_shrink", "descent", "settle_time", "min_progress") if getattr(self, k) < 0]
        if bad:
            raise ConfigError(f"predictor.{bad[0]} must be {'positive' if bad[0] in positive else '>= 0'}, "
                              f"got {getattr(self, bad[0])}", f"give a valid predictor.{bad[0]} (SI units)")
