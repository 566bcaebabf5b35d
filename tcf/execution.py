"""Executing a grasp or a push on the robot backend (thesis Ch. 5) and judging its outcome.

The motions follow the reachability checker's ``joint_path`` (rad): the robot backend moves
linearly in joint space between consecutive solutions, which is what was checked. Each
segment's duration (s) is its largest joint change over the joint speed (free moves faster,
moves in contact slower), at least ``move_duration``.

Grasp (Sec. 5.2): home -> post_grasp -> approach, open, -> grasp, close, -> post_grasp (lift)
-> drop pose above the bin, open, -> home. Push (Sec. 5.1): close, home -> pre_push ->
pushing -> midway -> end -> post_push -> home, open. The arm always ends at ``arm.home``, out
of the camera's view.

Outcomes use the backend's ground truth (:mod:`tcf.evaluation`: ``object_poses``,
``scene.bin``/``scene.table``, ``world`` frame, m): a grasped object is ``in_bin``,
``slipped`` (still on the table) or ``lost`` (neither); a pushed object reports how far it moved.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tcf.actions import Action
from tcf.actions.kinds import ActionKinds, thesis_kinds
from tcf.bin_drop import BinMemory, drop_spot
from tcf.errors import RobotError
from tcf.evaluation.matching import match_object
from tcf.evaluation.places import classify
from tcf.faults import FaultInjector
from tcf.interfaces.reachability import ReachabilityChecker, ReachabilityResult
from tcf.interfaces.robot import RobotBackend
from tcf.pose import Pose
from tcf.sanity import Workspace, check_world

log = logging.getLogger("tcf.execution")

# Top-down tool frame (columns x, y, z in world): approach straight down.
DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


@dataclass
class ExecutionParams:
    """Speeds and poses of execution (rad/s, s, m); the loop fills it from ``LoopConfig``."""

    joint_speed: float = 0.8  # free moves: largest joint speed (rad/s)
    contact_joint_speed: float = 0.25  # approach -> grasp, lift, pushing: slower (rad/s)
    carry_joint_speed: float = 0.4  # post_grasp -> drop with the object in the hand (rad/s)
    move_duration: float = 0.5  # shortest segment (s)
    drop_height: float = 0.25  # tool origin this far above the bin's rim when releasing (m)
    release_time: float = 0.7  # simulated time to let a released object fall (s)
    shake: float = 0.6  # wrist tilt when an object stays in the hand after releasing (rad); 0: none
    release_retries: int = 1  # re-squeeze / open / tilt cycles when it does; 0: no check
    release_over_pile: bool = True  # release low over the pile's lowest spot seen (tcf.bin_drop); false: the thesis's drop
    release_clearance: float = 0.02  # ... with the object's bottom this far above the pile (m)


@dataclass
class Outcome:
    """What an executed action did (ground truth, ``world`` frame, m).

    Attributes:
        action: the PDDL action.
        kind: ``grasp`` or ``push``.
        target: the scene object the perceived object was matched to (nearest centre), or None.
        result: grasp: ``in_bin`` / ``slipped`` / ``lost`` / ``missed`` (no object matched);
            push: ``moved`` / ``not_moved`` / ``lost``.
        displacement: (3,) target's centre displacement (m).
        distance: its norm on the table plane (m).
        along: displacement along the push direction (m, push only).
        expected: the push length planned (m, push only).
        gripper_width: the width the fingers stopped at when closing (m, grasp only).
        others_moved: other objects whose centre moved more than 1 cm, with the distance (m).
        lost: objects that left the table and are not in the bin during this action.
        trajectories: per segment: name, reached, final joint error (rad), simulated time (s).
        time: wall-clock seconds; sim_time: simulated seconds.
    """

    action: str
    kind: str
    target: str | None
    result: str
    displacement: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    distance: float = 0.0
    along: float | None = None
    expected: float | None = None
    gripper_width: float | None = None
    others_moved: dict[str, float] = field(default_factory=dict)
    lost: list[str] = field(default_factory=list)
    trajectories: list[dict[str, Any]] = field(default_factory=list)
    time: float = 0.0
    sim_time: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly form."""
        return dict(self.__dict__)


class Executor:
    """Runs grasps and pushes on ``robot`` along a reachability result's joint path."""

    def __init__(self, robot: RobotBackend, reachability: ReachabilityChecker, params: ExecutionParams | None = None,
                 faults: FaultInjector | None = None, workspace: Workspace | None = None,
                 kinds: ActionKinds | None = None, opening: float | None = None) -> None:
        """``faults``: injected execution faults (:mod:`tcf.faults`); ``workspace``: checked after every segment;
        ``kinds``: the action kinds whose execution scripts run (the thesis's grasp and push when None);
        ``opening``: how wide the fingers open (m), the state's gripper model's (the robot's full opening
        when None)."""
        self.robot = robot
        self.reachability = reachability
        self.params = params or ExecutionParams()
        self.faults = faults
        self.workspace = workspace
        self.kinds = kinds or thesis_kinds()
        self.opening = float(robot.arm.gripper.opening_width if opening is None else opening)
        self._drop_q: np.ndarray | None = None
        self._action = ""
        self._bin_points = np.zeros((0, 3))
        self._objects: dict[str, Any] = {}
        self._released: BinMemory | None = None  # what this episode released into the bin

    def observe(self, bin_points: np.ndarray, objects: list[Any]) -> None:
        """This iteration's capture: the points over the bin (N, 3; world, m) and the perceived objects
        (:class:`tcf.objects.ObjectModel`), for :meth:`release_configurations`."""
        self._bin_points = np.asarray(bin_points, float).reshape(-1, 3)
        self._objects = {o.name: o for o in objects}

    # -- motions --------------------------------------------------------------------------
    def move(self, name: str, waypoints: list[np.ndarray], speed: float, log_to: list[dict[str, Any]]) -> None:
        """One joint-space trajectory through ``waypoints`` (rad) at ``speed`` (rad/s)."""
        if not waypoints:
            return
        path = np.vstack([self.robot.joint_positions(), *waypoints])
        length = float(np.abs(np.diff(path, axis=0)).max(axis=1).sum())
        # A minimum-jerk profile peaks at 1.875 x the mean speed: keep the peak at `speed`.
        duration = max(self.params.move_duration, 1.875 * length / speed)
        res = self.robot.execute_trajectory(np.vstack(waypoints), duration)
        log_to.append({"segment": name, "reached": res.reached, "final_error": res.final_error,
                       "sim_time": res.duration, "message": res.message})
        if not res.reached:
            log.warning("segment %s: %s", name, res.message)
        if self.workspace is not None:
            check_world(self.robot, self.workspace, f"in segment {name} of {self._action}")

    def drop_configuration(self) -> np.ndarray:
        """Joints (rad) with the tool pointing down ``drop_height`` above the bin centre; solved once.

        Uses the reachability checker's IK on a one-waypoint action (tried at four yaw angles).

        Raises:
            RobotError: no yaw gives an IK solution (bin out of reach).
        """
        if self._drop_q is not None:
            return self._drop_q
        b = self.robot.scene.bin  # type: ignore[union-attr]
        target = np.array([b.center[0], b.center[1], b.rim_height + self.params.drop_height])
        reasons = []
        for yaw in (0.0, np.pi / 2, -np.pi / 2, np.pi):
            c, s = np.cos(yaw), np.sin(yaw)
            rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ DOWN
            action = Action("bin", [("drop", Pose(rot, target, "world", "tool"))], kind="drop")
            res = self.reachability.check(action, self.robot.arm.home)
            if res.feasible:
                self._drop_q = np.asarray(res.joint_path[-1], float)
                return self._drop_q
            reasons.append(res.reason)
        raise RobotError(
            f"no IK solution for the drop pose {target.round(3).tolist()} m above the bin: {reasons[0]}",
            "move the bin (scene.bin.center) within the arm's reach or lower loop.drop_height",
        )

    def release_configurations(self, action: Action) -> tuple[np.ndarray, np.ndarray | None]:
        """Joints (rad) to carry a grasped object to and to release it at: (above, low).

        With ``release_over_pile`` and a capture of the bin (:meth:`observe`): ``above`` is
        ``drop_height`` over the rim at the pile's lowest spot for the object (:func:`tcf.bin_drop.drop_spot`;
        the cells the capture does not see are as high as this episode's releases made them),
        the wrist turned so the object's long side lies along the bin's, ``low`` the same pose
        lowered until the object's bottom (or the fingertips) is ``release_clearance`` above the
        pile, the opening fingers clear of the walls. Otherwise (or when neither turn has an IK solution) the thesis's drop
        (:meth:`drop_configuration`) and None.
        """
        obj = self._objects.get(action.obj)
        grasp = dict(action.waypoints).get("grasp")
        if not self.params.release_over_pile or obj is None or grasp is None or not len(self._bin_points):
            return self.drop_configuration(), None
        b = self.robot.scene.bin  # type: ignore[union-attr]
        if self._released is None:
            self._released = BinMemory(b)
        length, width = float(obj.box_dims[0]), float(obj.box_dims[1])
        fingers = self.robot.arm.gripper
        inset = max(self.opening - min(length, width), 0.0) / 2 + float(fingers.finger_thickness)
        spot = drop_spot(b, self._bin_points, max(length, width), min(length, width),
                         unseen=self._released.heights, inset=inset)
        hull = np.asarray(obj.hull_vertices, float)
        below = max(float(grasp.translation[2] - hull[:, 2].min()), float(self.robot.arm.gripper.closing_point_to_tip))
        low_z = spot.pile_top + self.params.release_clearance + below
        high_z = b.rim_height + self.params.drop_height
        # The object's long side in the tool frame, turned to the bin's long side at the drop.
        long_tool = np.asarray(grasp.rotation, float).T @ np.asarray(obj.directions[0], float)
        v = DOWN @ long_tool
        base = spot.long_axis_yaw - float(np.arctan2(v[1], v[0]))
        for yaw in (base, base + np.pi):
            c, s = np.cos(yaw), np.sin(yaw)
            rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ DOWN
            above = Pose(rot, np.array([*spot.xy, max(high_z, low_z)]), "world", "tool")
            low = Pose(rot, np.array([*spot.xy, min(high_z, low_z)]), "world", "tool")
            res = self.reachability.check(Action("bin", [("drop_above", above), ("drop", low)], kind="drop"),
                                          self.robot.arm.home)
            if res.feasible:
                _, q = self.by_label(res)
                self._released.add(spot, max(length, width), min(length, width), float(np.ptp(hull[:, 2])))
                return q["drop_above"], q["drop"]
        log.info("release: no IK solution over the bin's lowest spot %s; the thesis's drop instead", spot.xy.round(3))
        return self.drop_configuration(), None

    @staticmethod
    def by_label(reach: ReachabilityResult) -> tuple[list[np.ndarray], dict[str, np.ndarray]]:
        """(planned path states before the first waypoint, waypoint name -> joints)."""
        path = [np.asarray(q, float) for q, lab in zip(reach.joint_path, reach.labels) if lab == "path"]
        named = {lab: np.asarray(q, float) for q, lab in zip(reach.joint_path, reach.labels) if lab != "path"}
        return path, named

    # -- actions --------------------------------------------------------------------------
    def execute(self, action: Action, reach: ReachabilityResult, inside: np.ndarray) -> Outcome:
        """Execute ``action`` along ``reach.joint_path``; ``inside`` (m, world) is a point of the perceived object.

        Raises:
            RobotError: ``reach`` is not feasible or lacks a waypoint of the action.
        """
        if not reach.feasible:
            raise RobotError(f"cannot execute {action.pddl}: its reachability check failed ({reach.reason})")
        t0, sim0 = time.perf_counter(), self.robot.sim_time
        self._action = action.pddl
        before = {n: p.translation.copy() for n, p in self.robot.object_poses().items()}
        places_before = classify(self.robot)
        target = match_object(self.robot, inside)
        segments: list[dict[str, Any]] = []
        kind = self.kinds.of(action)
        extra = kind.execute(self, action, reach, segments, target)
        after = {n: p.translation.copy() for n, p in self.robot.object_poses().items()}
        places = classify(self.robot)
        lost = [n for n, where in places.items() if where == "lost" and places_before.get(n) != "lost"]
        others = {
            n: round(float(np.linalg.norm(after[n][:2] - before[n][:2])), 4)
            for n in after
            if n != target and n in before and np.linalg.norm(after[n][:2] - before[n][:2]) > 0.01
        }
        out = Outcome(action.pddl, action.kind, target, "missed", others_moved=others, lost=lost,
                      trajectories=segments, **extra)
        if target is not None:
            moved = (after[target] - before[target]) if target in after else np.zeros(3)
            out.displacement = [round(float(v), 4) for v in moved]
            out.distance = round(float(np.linalg.norm(moved[:2])), 4)
            kind.judge(action, out, moved, places.get(target, "lost"))
        out.time = time.perf_counter() - t0
        out.sim_time = self.robot.sim_time - sim0
        return out

    def release(self, drop: np.ndarray, segments: list[dict[str, Any]], check_from: np.ndarray | None = None) -> None:
        """Open over the bin, and make sure the hand is empty (gripper width feedback only).

        A box about as wide as the opening can stay wedged between the open fingers. Closing
        again tells: empty fingers close fully, a held object stops them. Then squeeze it
        (the coupled fingers square it up between the pads), open, tilt the wrist both ways
        and check again, up to ``release_retries`` times. ``check_from``: joints (rad) the arm
        rises to after opening, before the check: an object released low over the pile is
        still between the fingertips, and closing there grasped it again (23 % of the grasps),
        and the shake then threw it out of the bin (15 of 17 grasped objects lost, clutter and
        packed 7). ``drop``: the joints (rad) the object is released at.
        """
        p, robot = self.params, self.robot
        opening = self.opening
        here = drop
        for attempt in range(p.release_retries + 1):
            robot.set_gripper(opening)
            robot.step(p.release_time)
            if attempt == 0 and check_from is not None:
                self.move("raise", [check_from], p.joint_speed, segments)
                here = check_from
            if attempt > 0 and p.shake > 0:
                for sign in (1.0, -1.0):
                    tilted = here.copy()
                    tilted[5] = np.clip(tilted[5] + sign * p.shake, robot.arm.lower[5], robot.arm.upper[5])
                    self.move("shake", [tilted, here], p.joint_speed, segments)
            if p.release_retries == 0:
                return
            held = robot.set_gripper(0.0)
            segments.append({"segment": "release_check", "reached": held < 0.005, "final_error": float(held),
                             "sim_time": 0.0, "message": f"fingers closed to {held * 1000:.1f} mm"})
            if held < 0.005:  # nothing between the fingers
                robot.set_gripper(opening)
                return
            log.info("release: something stays between the fingers (%.1f mm), attempt %d", held * 1000, attempt + 1)
        robot.set_gripper(opening)
