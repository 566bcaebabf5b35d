"""The parameters every simulated Panda backend shares (the base of ``robot=pybullet``, ``robot=sapien``, ...).

A backend's structured config extends :class:`SimRobotConfig` with its engine's keys (solver,
drives, renderer) and sets ``name``; the keys below mean the same in every engine, with the
same defaults, so one Hydra override (``robot.gripper_force=30``) does the same thing on any
simulator. SI units throughout: metres, radians, seconds, kilograms, newtons (newton-metres
for the revolute joints). Only OmegaConf-friendly types, and no heavy import: this module is
imported when plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from tcf.sim.panda import DEFAULT_HOME, DEFAULT_JOINT_FORCES, DEFAULT_URDF
from tcf.textures import texture_problem


@dataclass
class SimRobotConfig:
    """Simulated Panda parameters common to every engine (SI units; see the comments for each field)."""

    name: str = "sim"

    # --- engine -------------------------------------------------------------------------
    time_step: float = 1.0 / 240.0  # physics step (s); PyBullet's tuned default, every engine's
    gravity: List[float] = field(default_factory=lambda: [0.0, 0.0, -9.81])  # in world (m/s^2)
    load_settle_time: float = 0.5  # simulated time (s) objects settle after load_scene (stacks come to rest)
    remove_below: float = 0.5  # objects falling this far below the table top (m) leave the scene

    # --- the arm ------------------------------------------------------------------------
    urdf: str = DEFAULT_URDF  # relative to pybullet_data.getDataPath(), or an absolute path
    base_position: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # in world (m): world = base frame
    base_rpy: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # roll, pitch, yaw (rad)
    home: List[float] = field(default_factory=lambda: list(DEFAULT_HOME))  # arm joints (rad), out of the camera's view
    joint_forces: List[float] = field(
        default_factory=lambda: list(DEFAULT_JOINT_FORCES)
    )  # per-joint motor/drive torque limits (N m), the Panda's datasheet efforts
    max_joint_velocity: float = 1.0  # trajectories are slowed so no joint exceeds this (rad/s)
    reach_tolerance: float = 0.01  # a trajectory is reached when max |q - q_goal| is below this (rad)
    settle_timeout: float = 1.0  # extra time after a trajectory for the joints to converge (s)

    # --- the gripper --------------------------------------------------------------------
    opening_width: float = 0.08  # the finger opening is limited to this (m): the Panda hand's full 8 cm
    closing_width: float = 0.03  # the thesis gripper's closed width (m), used by the planner's model
    gripper_force: float = 40.0  # force limit of each finger's motor/drive (N)
    gripper_velocity: float = 0.1  # maximum speed of each finger (m/s)
    gripper_timeout: float = 1.5  # set_gripper steps at most this long (s)
    finger_friction: float = 1.0  # (Coulomb) friction coefficient of the finger pads, Bullet's sense

    # --- procedural textures ----------------------------------------------------------
    # What a stereo matcher needs: flat, evenly lit colours have no texture. Each body's colour
    # (table, bin, box and cylinder objects; not the arm) is modulated by seeded value noise
    # (tcf.textures): colour * (1 + c n) + 0.25 c n, n in [-1, 1] (noise of wavelengths 1, 2
    # and 4 x texture_feature), clipped to [0, 1], so the mean colour stays the body's. A body
    # gets the same image in every engine; its pattern depends only on texture_seed, its scene
    # name, its colour and its size, never on the run's seed.
    textures: bool = True
    texture_contrast: float = 0.3  # c above; 0 gives flat colours
    # Shortest noise wavelength (m): 6 mm is about 4 px at 0.8 m for a 571 px focal length, coarse
    # enough not to alias under nearest-texel sampling, fine enough for 5-15 px windows.
    texture_feature: float = 0.006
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
        problem = texture_problem(self.texture_contrast, self.texture_texel, self.texture_feature, self.texture_max_size)
        if problem:
            raise ValueError(problem)
