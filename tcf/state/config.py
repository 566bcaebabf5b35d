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
    # Beyond Alg. 3: a grasp blocked only by neighbours lower than the object is raised so the
    # fingertips clear their tops by grasp_clearance, if the fingers then still hold this much of
    # the object (m). A stacked box beside a box as tall as its support was never graspable: on
    # SAPIEN's default scene (seed 0) that left the stack deadlocked. None: the thesis rule.
    raised_grasp_min_hold: float | None = 0.015

    # --- block_push and push lengths (Sec. 4.4.4, Alg. 4) -----------------------------------
    push_step: float = 0.03  # rho: the object is translated by this much per test (m)
    max_push_length: float = 0.45  # give up after this far (m); the thesis gives no bound
    # Pushes are at least one step long: a 0 m push (object already graspable) would let the
    # planner "unblock" others without moving anything (the push effects of Sec. 3.4.3).
    min_push_steps: int = 1
    # Beyond Alg. 4: the moved object is tested with its hull eroded by this much (m) on its sides,
    # so a neighbour it only brushes does not block it. Perceived hulls of touching objects overlap
    # by a few mm (edge noise): tested as perceived, every push of either, even sliding along the
    # shared face, collides at once and two touching objects deadlock each other. 0: the thesis rule.
    push_contact_tolerance: float = 0.005
    # Beyond Alg. 4: the closed gripper is also tested along its approach, from the pushing pose to
    # the object (pushing_distance - the fingers' front extent), every this many metres. Alg. 4 tests
    # the pushing pose only, so an object standing in that gap, e.g. touching the pushed one's rear,
    # did not block the push, and the gripper shoved both (Fig. 7.2): on the default scene a box
    # with a stack behind it was pushed, stack and all, five times. 0: the thesis rule.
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
    on_margin: float = 0.003  # a point counts as inside a hull only this deep inside it (m): edge noise
    # Besides the thesis's area test, (on i j) needs at least this share of P_i inside C_Pj. On
    # simulated Kinect frames (16 clutter scenes, true segmentation) a few flying pixels stretch
    # a hull over a neighbour: 4 false (on ..) with 11-32 % of the neighbour's points inside,
    # true stacks 22-100 %. 0.15 drops half the false ones and no true one; 0 is the thesis rule.
    on_min_fraction: float = 0.15
    # (on i j) also needs i's points to stay above j's top: their 2nd-percentile height at least j's
    # top (median top-point height) minus this (m). A touching taller neighbour's hull bleeds over i
    # and gave (on i j), which raised i's grasp over its own top. On 16 Kinect + LCCP clutter scenes
    # with a stack each, 0.003-0.01 drop one false `on` of 4 and no true one; 0 drops 2 true ones.
    # None: the thesis rule only.
    on_height_margin: float | None = 0.003

    # --- grasp poses (Sec. 5.2) --------------------------------------------------------------
    closing_depth: float = 0.0225  # closing point below the top-surface centroid, along the approach (m)
    approach_distance: float = 0.10  # approach pose: the grasp pose this far back along the approach (m)
    # A push's predicted grasp (checked for reach, Sec. 3.5) is placed this much further along the
    # push than its length: pushed objects slide on (PyBullet clutter: 6 cm pushes moved objects
    # 7.3-8.3 cm), and an object left just past the edge of the reach cannot be grasped or pulled back.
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
    # End of the push path. False: the closing point stops where the object has travelled
    # ``length`` (its centroid at centroid + length * dir, where graspability was checked).
    # True: the thesis's literal end point, the closing point at centroid + length * dir,
    # which pushes the object further by its rear extent plus the fingers' front extent.
    end_at_centroid: bool = False

    # --- both ---------------------------------------------------------------------------------
    # Fingertips stay this far above the surface the object stands on (the table, or the top of
    # the object it is on): a 2.25 cm closing depth with 4.5 cm fingers would put the tips below
    # the table for objects lower than 4.5 cm. None: the thesis's fixed depths, unclamped.
    tip_clearance: float | None = 0.005

    gripper: GripperParams = field(default_factory=GripperParams)
    # Where the tool frame sits on the fingers is the robot's, not a model choice: the robot moves
    # its tool frame (the pads' closing point) to the poses planned here. True: with a robot at
    # hand (tcf, tcf-bench, tcf-perceive on a capture) gripper.closing_point_to_tip is the robot's
    # measured one (the Panda: 0.89 cm; the thesis's mid-finger 2.25 cm put every fingertip 1.4 cm
    # lower than the robot did). The other gripper.* values stay the thesis's collision model.
    # False: gripper.* as configured.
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
        for key in ("grasp_clearance", "cost_n", "on_margin", "pushing_distance", "approach_distance",
                    "push_contact_tolerance", "predicted_overshoot", "push_approach_step"):
            if getattr(self, key) < 0.0:
                problems.append(f"state.{key} must not be negative (m), got {getattr(self, key)}")
        if self.raised_grasp_min_hold is not None and not self.raised_grasp_min_hold > 0.0:
            problems.append(f"state.raised_grasp_min_hold must be positive (m) or null (off), got {self.raised_grasp_min_hold}")
        if not self.on_reference_density > 0.0 or (self.cloud_density is not None and not self.cloud_density > 0.0):
            problems.append("state.on_reference_density and state.cloud_density must be positive (points/m^2)")
        if problems:
            raise ConfigError("; ".join(problems), "fix the state.* values named (SI units)")

    def with_robot_tool(self, robot_gripper: GripperParams | None) -> StateConfig:
        """This config with the robot's ``closing_point_to_tip`` (m) when ``tool_from_robot``
        and a robot gripper is given (its measured :class:`~tcf.gripper.GripperParams`), else itself."""
        if not self.tool_from_robot or robot_gripper is None:
            return self
        tool = replace(self.gripper, closing_point_to_tip=float(robot_gripper.closing_point_to_tip))
        return replace(self, gripper=tool)

    @property
    def max_push_steps(self) -> int:
        """The most push steps tried: floor(max_push_length / push_step)."""
        return int(self.max_push_length / self.push_step + 1e-9)

    @property
    def on_threshold_area(self) -> float:
        """The ``on`` threshold as a projected area (m^2)."""
        return self.on_threshold / self.on_reference_density
