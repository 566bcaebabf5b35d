"""Parameters of the SAPIEN robot backend (the Hydra structured config of ``robot=sapien``).

SI units throughout: metres, radians, seconds, kilograms, newtons (newton-metres for the
revolute joints). Only OmegaConf-friendly types, and no heavy import: this module is
imported when plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from tcf.textures import texture_problem

# The same home as the PyBullet backend (tcf_pybullet.config.DEFAULT_HOME, checked by
# tests/test_sapien_arm.py): arm up and back, hand pointing down, the tool at about
# (0.07, 0, 0.41) m, behind the table's near edge, out of the cameras' view of the table.
# Joint order: panda_joint1..7 (rad).
DEFAULT_HOME = [0.0, -1.7, 0.0, -2.8, 0.0, 1.1, 0.785398]


@dataclass
class SapienConfig:
    """SAPIEN backend parameters (SI units; see the comments for each field)."""

    name: str = "sapien"

    # --- engine (PhysX 5 on the CPU) ------------------------------------------------------
    time_step: float = 1.0 / 240.0  # physics step (s), the same as the PyBullet backend's
    solver_position_iterations: int = 25  # PhysX position iterations per step (stiffer contacts and grasps)
    solver_velocity_iterations: int = 4  # PhysX velocity iterations per step (less sliding at rest)
    gravity: List[float] = field(default_factory=lambda: [0.0, 0.0, -9.81])  # in world (m/s^2)
    contact_offset: float = 0.002  # PhysX contact generation distance (m); small keeps contacts precise
    enhanced_determinism: bool = True  # PhysX enhanced determinism: replays are bit-identical
    cpu_workers: int = 0  # PhysX worker threads (0 = simulate on the calling thread: deterministic, no oversubscription)
    load_settle_time: float = 0.5  # simulated time (s) objects settle after load_scene (stacks come to rest)
    remove_below: float = 0.5  # objects falling this far below the table top (m) leave the scene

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
    urdf: str = "franka_panda/panda.urdf"  # relative to pybullet_data.getDataPath(), or an absolute path
    base_position: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # in world (m): world = base frame
    base_rpy: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # roll, pitch, yaw (rad)
    home: List[float] = field(default_factory=lambda: list(DEFAULT_HOME))  # arm joints (rad), out of the camera's view
    joint_forces: List[float] = field(
        default_factory=lambda: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
    )  # per-joint drive torque limits (N m), the Panda's datasheet efforts
    joint_stiffness: float = 2000.0  # arm joint drive stiffness (N m/rad); the arm is gravity-compensated
    joint_damping: float = 200.0  # arm joint drive damping (N m s/rad)
    max_joint_velocity: float = 1.0  # trajectories are slowed so no joint exceeds this (rad/s)
    reach_tolerance: float = 0.01  # a trajectory is reached when max |q - q_goal| is below this (rad)
    settle_timeout: float = 1.0  # extra time after a trajectory for the joints to converge (s)

    # --- the gripper --------------------------------------------------------------------
    opening_width: float = 0.07  # the finger opening is limited to this (m), the thesis gripper
    closing_width: float = 0.03  # the thesis gripper's closed width (m), used by the planner's model
    gripper_force: float = 40.0  # force limit of each finger's drive (N)
    gripper_stiffness: float = 2000.0  # finger drive stiffness (N/m); saturates at gripper_force when squeezing
    gripper_damping: float = 100.0  # finger drive damping (N s/m)
    gripper_velocity: float = 0.1  # the finger target moves at most this fast (m/s per finger)
    gripper_timeout: float = 1.5  # set_gripper steps at most this long (s)
    finger_friction: float = 1.0  # static and dynamic (Coulomb) friction coefficient of the finger pads

    # --- rendering ----------------------------------------------------------------------
    render: bool = True  # start SAPIEN's Vulkan renderer (False: physics only, render() raises)
    ambient_light: List[float] = field(default_factory=lambda: [0.4, 0.4, 0.4])  # RGB ambient light
    light_direction: List[float] = field(default_factory=lambda: [0.3, 0.2, -1.0])  # direction the sun shines in (world)
    light_color: List[float] = field(default_factory=lambda: [0.8, 0.8, 0.8])  # RGB of the directional light
    # Procedural textures (what a stereo matcher needs: flat, evenly lit colours have no texture),
    # the PyBullet backend's keys and defaults: each body's colour (table, bin, objects; not the
    # arm) is modulated by seeded value noise, colour * (1 + c n) + 0.25 c n, n in [-1, 1]
    # (wavelengths 1, 2 and 4 x texture_feature), clipped to [0, 1] (tcf.textures). A body gets the
    # very image PyBullet gives it (same seed, name, colour and size); the pattern never depends
    # on the run's seed. Boxes and cylinders get texture coordinates with the texel edge
    # 4 * extent / image side on every face; mesh objects keep their flat colour.
    textures: bool = True
    texture_contrast: float = 0.3  # c above; 0 gives flat colours
    texture_feature: float = 0.006  # shortest noise wavelength on the body (m)
    texture_texel: float = 0.002  # target texel edge on a body's largest face (m); sets the image size
    texture_max_size: int = 2048  # largest texture image (px per side)
    texture_seed: int = 0

    def __post_init__(self) -> None:
        if len(self.home) != 7 or len(self.joint_forces) != 7:
            raise ValueError("home and joint_forces need 7 values (panda_joint1..7)")
        if not 0.0 <= self.closing_width < self.opening_width <= 0.08:
            raise ValueError(
                f"need 0 <= closing_width ({self.closing_width}) < opening_width ({self.opening_width}) <= 0.08 m "
                "(the Panda hand opens 8 cm at most)"
            )
        if self.time_step <= 0.0:
            raise ValueError(f"time_step must be positive, got {self.time_step}")
        if self.friction_combine not in ("multiply", "average"):
            raise ValueError(f"friction_combine must be 'multiply' or 'average', got {self.friction_combine!r}")
        if min(self.robot_friction, self.bin_friction, self.finger_friction, self.restitution) < 0.0:
            raise ValueError("robot_friction, bin_friction, finger_friction and restitution must not be negative")
        problem = texture_problem(self.texture_contrast, self.texture_texel, self.texture_feature, self.texture_max_size)
        if problem:
            raise ValueError(problem)
        if self.solver_position_iterations < 1 or self.solver_velocity_iterations < 0:
            raise ValueError("solver_position_iterations must be >= 1 and solver_velocity_iterations >= 0")
