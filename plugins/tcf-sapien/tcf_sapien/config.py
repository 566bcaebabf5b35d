"""Parameters of the SAPIEN robot backend (the Hydra structured config of ``robot=sapien``).

The keys every simulated Panda shares (time step, the arm, the gripper, textures) are
:class:`tcf.sim.config.SimRobotConfig`'s, with the PyBullet backend's defaults and meaning
(the same home, checked by tests/test_sapien_arm.py); this module adds SAPIEN's own. SI units
throughout: metres, radians, seconds, kilograms, newtons (newton-metres for the revolute
joints). Only OmegaConf-friendly types, and no heavy import: this module is imported when
plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from tcf.sim.config import SimRobotConfig
from tcf.sim.panda import DEFAULT_HOME  # noqa: F401  (importable from here, as before)


@dataclass
class SapienConfig(SimRobotConfig):
    """SAPIEN backend parameters (SI units; see the comments for each field and SimRobotConfig's)."""

    name: str = "sapien"

    # --- engine (PhysX 5 on the CPU) ------------------------------------------------------
    solver_position_iterations: int = 25  # PhysX position iterations per step (stiffer contacts and grasps)
    solver_velocity_iterations: int = 4  # PhysX velocity iterations per step (less sliding at rest)
    contact_offset: float = 0.002  # PhysX contact generation distance (m); small keeps contacts precise
    enhanced_determinism: bool = True  # PhysX enhanced determinism: replays are bit-identical
    cpu_workers: int = 0  # PhysX worker threads (0 = simulate on the calling thread: deterministic, no oversubscription)

    # --- contact materials (the same effective coefficients as the PyBullet backend) ---------
    # How the coefficients of two touching surfaces combine. "multiply": the product, as
    # Bullet (the PyBullet backend) combines them: a 0.8 box on the 0.6 table slides with
    # 0.48. PhysX combines by the mean (0.7 there; measured: a box given 0.5 m/s slid 17 mm
    # in PhysX, 26 mm in PyBullet), and SAPIEN 3.0 does not expose PhysX's combine mode, so
    # "multiply" gives each shape the PhysX coefficient whose pairwise mean is the product
    # (tcf_sapien.backend.physx_friction; exact for every pair that involves a surface of the
    # scene's object friction). "average": the spec's coefficients as PhysX means them.
    friction_combine: str = "multiply"
    robot_friction: float = 0.5  # arm and hand links other than the finger pads; PyBullet: Bullet's default 0.5
    bin_friction: float = 0.5  # the bin (BinSpec has no friction); PyBullet: Bullet's default 0.5
    restitution: float = 0.0  # every surface, robot included (SAPIEN's default material has 0.1); PyBullet: 0

    # --- the arm ------------------------------------------------------------------------
    joint_stiffness: float = 2000.0  # arm joint drive stiffness (N m/rad); the arm is gravity-compensated
    joint_damping: float = 200.0  # arm joint drive damping (N m s/rad)

    # --- the gripper --------------------------------------------------------------------
    # gripper_velocity: the finger drive targets ramp at most this fast (m/s per finger).
    gripper_stiffness: float = 2000.0  # finger drive stiffness (N/m); saturates at gripper_force when squeezing
    gripper_damping: float = 100.0  # finger drive damping (N s/m)

    # --- rendering ----------------------------------------------------------------------
    render: bool = True  # start SAPIEN's Vulkan renderer (False: physics only, render() raises)
    ambient_light: List[float] = field(default_factory=lambda: [0.4, 0.4, 0.4])  # RGB ambient light
    light_direction: List[float] = field(default_factory=lambda: [0.3, 0.2, -1.0])  # direction the sun shines in (world)
    light_color: List[float] = field(default_factory=lambda: [0.8, 0.8, 0.8])  # RGB of the directional light
    # Textures (SimRobotConfig's keys): boxes and cylinders get texture coordinates with the texel
    # edge 4 * extent / image side on every face; mesh objects keep their flat colour.

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.friction_combine not in ("multiply", "average"):
            raise ValueError(f"friction_combine must be 'multiply' or 'average', got {self.friction_combine!r}")
        if min(self.robot_friction, self.bin_friction, self.finger_friction, self.restitution) < 0.0:
            raise ValueError("robot_friction, bin_friction, finger_friction and restitution must not be negative")
        if self.solver_position_iterations < 1 or self.solver_velocity_iterations < 0:
            raise ValueError("solver_position_iterations must be >= 1 and solver_velocity_iterations >= 0")
