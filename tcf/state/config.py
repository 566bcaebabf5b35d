"""Parameters of state generation, with the thesis defaults (Ch. 3-5). SI units throughout.

Every length is metres in the ``world`` frame (table plane), every angle radians. The
defaults reproduce the thesis: 2 cm grasp clearance (Sec. 4.4.2), 3 cm push step
(Sec. 4.4.4), pushing pose 5 cm behind the object and 30 cm pre/post-push lift (Sec. 5.1),
push cost ``ceil(exp(k (n - d_min)))`` with k = 100, n = 5 cm (Sec. 3.4.3), ``on``
threshold of 100 projected points (Eq. 4.4.1), closing point 2.25 cm below the top-surface
centroid, 10 cm approach and 30 cm post-grasp (Sec. 5.2).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from tcf.errors import ConfigError
from tcf.gripper import GripperParams


@dataclass
class StateConfig:
    """What :func:`tcf.state.generate_state` needs besides the objects, the table and a checker."""

    # --- block_grasp (Sec. 4.4.2, Alg. 3) ---------------------------------------------------
    grasp_clearance: float = 0.02  # a grasp is blocked when the open gripper is closer than this to an object (m)
    # Rule: the palm's own clearance (m); it passes over the grasped object's neighbours, and with the
    # fingers' 2 cm every block of a packed grid blocked every other's grasp. Thesis: grasp_clearance.
    palm_clearance: float = 0.005
    # Rule (docs/rules.md): a grasp blocked only by lower neighbours is raised over them if the fingers still
    # hold this much (m); a stack beside a box as tall as its support deadlocked SAPIEN's default scene. 0: Alg. 3.
    raised_grasp_min_hold: float = 0.015

    # --- block_push and push lengths (Sec. 4.4.4, Alg. 4) -----------------------------------
    push_step: float = 0.03  # rho: the object is translated by this much per test (m)
    max_push_length: float = 0.45  # give up after this far (m); the thesis gives no bound (Alg. 4's loop would not end)
    # Rule: pushes are at least this many steps long; a 0 m push of a graspable object would "unblock"
    # others without moving anything (Sec. 3.4.3's push effects). 0: Alg. 4 (push until graspable, maybe 0 steps).
    min_push_steps: int = 1
    # Rule: the pushed object's sides are eroded by this (m), so a neighbour it only touches does not
    # block it; Alg. 4 as written deadlocked every touching pair (their perceived hulls overlap). 0: Alg. 4.
    push_contact_tolerance: float = 0.005
    # Rule: the closed gripper is also tested every this many m on its approach to the object; on the
    # default scene a box with a stack behind it was pushed, stack and all, five times. 0: Alg. 4 (pushing
    # pose only; also no shove fallback, loop.last_resorts' shove in tcf/decision/last_resorts.py).
    push_approach_step: float = 0.01

    # --- push cost (Sec. 3.4.3) -------------------------------------------------------------
    cost_k: float = 100.0  # gain k (1/m)
    cost_n: float = 0.05  # safe distance n (m): d_min >= n costs 1

    # --- on (Sec. 4.4.3, Eq. 4.4.1) ---------------------------------------------------------
    # The thesis threshold is a count, 100 points, at its Kinect density. A count only means
    # something at a density, so it is applied as an area: on_threshold points at
    # on_reference_density, i.e. 100 / 250000 m^2 = 4 cm^2 of projected surface. Counts of
    # a cloud are converted with that cloud's own density (``cloud_density``, or estimated per
    # object as points / area of the 2D hull of its projection), so the rule is the same for a
    # raw Kinect frame, a 5 mm voxel-downsampled cloud (40000 /m^2) or a synthetic grid.
    on_threshold: float = 100.0  # points at on_reference_density (thesis value)
    on_reference_density: float = 250_000.0  # points/m^2: Kinect v1 at ~1.1 m, one point per ~2 x 2 mm
    cloud_density: float | None = None  # points/m^2 of the projected clouds; None: estimate per object
    # Rule: a point counts as inside a hull only this deep inside it (m), against edge noise. 0: Eq. 4.4.1.
    on_margin: float = 0.003
    # Rule: (on i j) also needs this share of P_i inside C_Pj; on 16 Kinect clutter scenes it dropped 2 of
    # 4 false `on` (11-32 % inside) and no true one (22-100 %). 0: Eq. 4.4.1.
    on_min_fraction: float = 0.15
    # Rule: (on i j) also needs i's low points no lower than j's top minus this (m); on 16 Kinect + LCCP
    # stack scenes 3-10 mm dropped 1 false `on` of 4 and no true one. 0: Eq. 4.4.1.
    on_height_margin: float = 0.003

    # --- grasp poses (Sec. 5.2) --------------------------------------------------------------
    closing_depth: float = 0.0225  # closing point below the top-surface centroid, along the approach (m)
    approach_distance: float = 0.10  # approach pose: the grasp pose this far back along the approach (m)
    # Rule: a push's predicted grasp (checked for reach, Sec. 3.5) lies this much (m) past its length:
    # on PyBullet clutter 6 cm pushes moved objects 7.3-8.3 cm. 0: the grasp at the push length.
    predicted_overshoot: float = 0.02
    lift_height: float = 0.30  # post-grasp / pre-push / post-push: this far up along the table normal (m)
    # Approach along the third principal direction of the top surface (thesis), unless it is
    # tilted more than this from the table normal; then straight down (-n).
    approach_from_pca: bool = True
    max_approach_tilt: float = 0.35  # rad (20 deg)

    # --- pushing poses (Sec. 5.1) ------------------------------------------------------------
    pushing_distance: float = 0.05  # closing point this far behind the object's rear extent (m)
    # Thin/wide rule: an object narrower than this across the push is "thin" and is pushed with
    # the closing direction parallel to the push; a wider one with it orthogonal (Eq. 5.1.1).
    # Default: the closed fingers' outer span (closing_width + 2 finger_thickness = 5 cm): an
    # object narrower than the fingers' span would let them stick out on both sides (Fig. 5.4a).
    thin_object_width: float = 0.05
    push_palm_clearance: float = 0.005  # finger base (palm) this far above the pushed object's top (m)
    # Rule: false: the pushed object travels exactly the length Alg. 4 checked. true, the thesis's (the one
    # switch whose thesis value is true): the closing point ends at centroid + length * dir (Sec. 5.1),
    # which moves the object its rear extent + the fingers' front extent further.
    end_at_centroid: bool = False

    # --- both ---------------------------------------------------------------------------------
    # Rule: fingertips stay this far (m) above the surface the object stands on; the thesis's fixed 2.25 cm
    # depth puts them under the table for objects lower than the fingers. 0: Sec. 5.1/5.2's fixed depths.
    tip_clearance: float = 0.005

    # Not a rule, how the same facts are computed: true: each object's hull by one Qhull (its eroded copy
    # reuses the triangles), shapes kept per checker for hulls seen before, the broad phase pruned on three
    # axes before its full bound; false: the plain setup (a Qhull per shape, every pair on every axis).
    fast_setup: bool = True

    # The open-gripper model: the Panda's 8 cm opening (null: the robot's opening; rules=thesis: 7 cm).
    gripper: GripperParams = field(default_factory=lambda: GripperParams(opening_width=0.08))
    # Not a rule, the robot's fact (docs/rules.md): with a robot at hand, gripper.closing_point_to_tip is the
    # robot's tool frame (the Panda's pads: 0.89 cm; the thesis's 2.25 cm put every fingertip 1.4 cm off).
    # false: gripper.* as configured. (gripper.opening_width null: the robot's opening, whatever this says.)
    tool_from_robot: bool = True

    def __post_init__(self) -> None:
        if isinstance(self.gripper, dict):  # plain mappings from YAML / scripts
            self.gripper = GripperParams(**self.gripper)
        problems = []
        if not self.push_step > 0.0:
            problems.append(f"state.push_step must be positive (m), got {self.push_step}")
        elif self.max_push_length < self.push_step * max(self.min_push_steps, 1):
            problems.append(
                f"state.max_push_length ({self.max_push_length} m) is below min_push_steps x push_step"
                f" ({max(self.min_push_steps, 1)} x {self.push_step} m)"
            )
        if not 0.0 <= self.on_min_fraction <= 1.0:
            problems.append(f"state.on_min_fraction must be in [0, 1], got {self.on_min_fraction}")
        for key in ("grasp_clearance", "palm_clearance", "cost_n", "on_margin", "pushing_distance", "approach_distance",
                    "push_contact_tolerance", "predicted_overshoot", "push_approach_step"):
            if getattr(self, key) < 0.0:
                problems.append(f"state.{key} must not be negative (m), got {getattr(self, key)}")
        for key in ("raised_grasp_min_hold", "on_height_margin", "tip_clearance"):  # 0 is off, null is not
            if getattr(self, key) is None:
                problems.append(f"state.{key} is null; give 0 to turn it off (m)")
            elif getattr(self, key) < 0.0:
                problems.append(f"state.{key} must not be negative (m, 0: off), got {getattr(self, key)}")
        if not self.on_reference_density > 0.0 or (self.cloud_density is not None and not self.cloud_density > 0.0):
            problems.append("state.on_reference_density and state.cloud_density must be positive (points/m^2)")
        if problems:
            raise ConfigError("; ".join(problems), "fix the state.* values named (SI units)")

    def with_robot_tool(self, robot_gripper: GripperParams | None, robot_opening: float | None = None) -> StateConfig:
        """This config with the robot's gripper facts filled in.

        ``robot_gripper``: the robot backend's measured :class:`~tcf.gripper.GripperParams`, or None
        without a robot at hand. With ``tool_from_robot`` its ``closing_point_to_tip`` (m) is taken.
        ``gripper.opening_width`` null means the robot's opening (m): the measured gripper's, else
        ``robot_opening`` (the configured robot's ``opening_width``, for a run that builds no robot,
        e.g. ``tcf-perceive``); with neither it is a :class:`~tcf.errors.ConfigError`.
        """
        tool = self.gripper
        if self.tool_from_robot and robot_gripper is not None:
            tool = replace(tool, closing_point_to_tip=float(robot_gripper.closing_point_to_tip))
        if tool.opening_width is None:
            opening = robot_gripper.opening_width if robot_gripper is not None else robot_opening
            if opening is None:
                raise ConfigError("state.gripper.opening_width is null (the robot's opening), but the run has no robot",
                                  "give it in metres, e.g. state.gripper.opening_width=0.08 (the Panda's)")
            tool = replace(tool, opening_width=float(opening))
        return self if tool is self.gripper else replace(self, gripper=tool)

    @property
    def max_push_steps(self) -> int:
        """The most push steps tried: floor(max_push_length / push_step)."""
        return int(self.max_push_length / self.push_step + 1e-9)

    @property
    def on_threshold_area(self) -> float:
        """The ``on`` threshold as a projected area (m^2)."""
        return self.on_threshold / self.on_reference_density
