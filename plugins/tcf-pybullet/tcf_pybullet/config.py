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
