"""Executing a grasp or a push on the robot backend (thesis Ch. 5) and judging its outcome.

The motions follow the reachability checker's ``joint_path`` (rad): the robot backend moves
linearly in joint space between consecutive solutions, which is what was checked. Each
segment's duration (s) is its largest joint change over the joint speed (free moves faster,
moves in contact slower), at least ``move_duration``.

Grasp (Sec. 5.2): home -> post_grasp -> approach, open, -> grasp, close, -> post_grasp (lift)
-> drop pose above the bin, open, -> home. Push (Sec. 5.1): close, home -> pre_push ->
pushing -> midway -> end -> post_push -> home, open. The arm always ends at ``arm.home``, out
of the camera's view.

Outcomes use the backend's ground truth (``object_poses``, ``scene.bin``/``scene.table``,
``world`` frame, m): a grasped object is ``in_bin``, ``slipped`` (still on the table) or
``lost`` (neither); a pushed object reports how far it moved.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tcf.actions import Action, GraspAction, PushAction
from tcf.errors import RobotError
from tcf.faults import FaultInjector, after_push, slip_configuration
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


def in_bin(robot: RobotBackend, position: np.ndarray) -> bool:
    """Whether an object centre (m, world) lies over the bin's outline, below its rim + 20 cm.

    Above the rim too: the objects pile up in the bin (a 15 cm deep box), and one resting on
    the pile is in the bin, not on the table.
    """
    b = robot.scene.bin  # type: ignore[union-attr]
    sx, sy, depth = b.size
    x, y, z = position
    return bool(
        abs(x - b.center[0]) < sx / 2 and abs(y - b.center[1]) < sy / 2 and b.rim_height - depth - 0.02 < z < b.rim_height + 0.20
    )


def on_table(robot: RobotBackend, position: np.ndarray) -> bool:
    """Whether an object centre (m, world) is above the table top, within its outline."""
    t = robot.scene.table  # type: ignore[union-attr]
    x, y, z = position
    return bool(abs(x - t.center[0]) <= t.size[0] / 2 and abs(y - t.center[1]) <= t.size[1] / 2 and z > t.height)


def classify(robot: RobotBackend) -> dict[str, str]:
    """Every scene object's place by ground truth: ``table``, ``bin`` or ``lost`` (fell, gone)."""
    poses = robot.object_poses()
    out: dict[str, str] = {}
    for spec in robot.scene.objects:  # type: ignore[union-attr]
        pose = poses.get(spec.name)
        if pose is None:
            out[spec.name] = "lost"  # removed by the backend (fell below the table)
        elif in_bin(robot, pose.translation):
            out[spec.name] = "bin"
        elif on_table(robot, pose.translation):
            out[spec.name] = "table"
        else:
            out[spec.name] = "lost"
    return out


def match_object(robot: RobotBackend, point: np.ndarray) -> str | None:
    """The scene object on the table that contains ``point`` (m, world), else the nearest within 15 cm.

    ``point`` should lie inside the object, e.g. 1 cm below its perceived top-surface
    centroid: containment (in the object's box of its spec ``size``, at its true pose) tells a
    stacked object from the one under it, which centre distances cannot.
    """
    point = np.asarray(point, float)
    specs = {o.name: o for o in robot.scene.objects}  # type: ignore[union-attr]
    best, best_score = None, float("inf")
    for name, pose in robot.object_poses().items():
        if not on_table(robot, pose.translation) or name not in specs:
            continue
        local = np.abs(pose.inverse().apply(point[None])[0])
        half = np.asarray(specs[name].size, float) / 2.0
        # 0 inside the box, else the distance outside it (m).
        score = float(np.linalg.norm(np.maximum(local - half, 0.0)))
        if score < best_score:
            best, best_score = name, score
    return best if best_score < 0.15 else None


class Executor:
    """Runs grasps and pushes on ``robot`` along a reachability result's joint path."""

    def __init__(self, robot: RobotBackend, reachability: ReachabilityChecker, params: ExecutionParams | None = None,
                 faults: FaultInjector | None = None, workspace: Workspace | None = None) -> None:
        """``faults``: injected execution faults (:mod:`tcf.faults`); ``workspace``: checked after every segment."""
        self.robot = robot
        self.reachability = reachability
        self.params = params or ExecutionParams()
        self.faults = faults
        self.workspace = workspace
        self._drop_q: np.ndarray | None = None
        self._action = ""

    # -- motions --------------------------------------------------------------------------
    def _move(self, name: str, waypoints: list[np.ndarray], speed: float, log_to: list[dict[str, Any]]) -> None:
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
            action = GraspAction("bin", [("drop", Pose(rot, target, "world", "tool"))])
            res = self.reachability.check(action, self.robot.arm.home)
            if res.feasible:
                self._drop_q = np.asarray(res.joint_path[-1], float)
                return self._drop_q
            reasons.append(res.reason)
        raise RobotError(
            f"no IK solution for the drop pose {target.round(3).tolist()} m above the bin: {reasons[0]}",
            "move the bin (scene.bin.center) within the arm's reach or lower loop.drop_height",
        )

    @staticmethod
    def _by_label(reach: ReachabilityResult) -> tuple[list[np.ndarray], dict[str, np.ndarray]]:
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
        if isinstance(action, PushAction):
            width = None
            self._push(action, reach, segments, target)
        else:
            width = self._grasp(action, reach, segments)
        after = {n: p.translation.copy() for n, p in self.robot.object_poses().items()}
        places = classify(self.robot)
        lost = [n for n, where in places.items() if where == "lost" and places_before.get(n) != "lost"]
        others = {
            n: round(float(np.linalg.norm(after[n][:2] - before[n][:2])), 4)
            for n in after
            if n != target and n in before and np.linalg.norm(after[n][:2] - before[n][:2]) > 0.01
        }
        out = Outcome(action.pddl, action.kind, target, "missed", gripper_width=width, others_moved=others,
                      lost=lost, trajectories=segments)
        if target is not None:
            moved = (after[target] - before[target]) if target in after else np.zeros(3)
            out.displacement = [round(float(v), 4) for v in moved]
            out.distance = round(float(np.linalg.norm(moved[:2])), 4)
            where = places.get(target, "lost")
            if isinstance(action, PushAction):
                out.along = round(float(moved @ action.unit_vector()), 4)
                out.expected = round(float(action.length), 4)
                out.result = "lost" if where == "lost" else ("moved" if out.distance > 0.005 else "not_moved")
            else:
                out.result = {"bin": "in_bin", "table": "slipped"}.get(where, "lost")
        out.time = time.perf_counter() - t0
        out.sim_time = self.robot.sim_time - sim0
        return out

    def _grasp(self, action: Action, reach: ReachabilityResult, segments: list[dict[str, Any]]) -> float:
        """Grasp, lift, drop into the bin, go home; returns the closed gripper width (m)."""
        p, robot = self.params, self.robot
        path, q = self._by_label(reach)
        for need in ("post_grasp", "approach", "grasp"):
            if need not in q:
                raise RobotError(f"cannot execute {action.pddl}: the reachability result has no {need!r} solution")
        drop = self.drop_configuration()
        self._move("to_post_grasp", path + [q["post_grasp"]], p.joint_speed, segments)
        self._move("to_approach", [q["approach"]], p.joint_speed, segments)
        robot.set_gripper(robot.arm.gripper.opening_width)
        self._move("to_grasp", [q["grasp"]], p.contact_joint_speed, segments)
        width = robot.set_gripper(0.0)
        slip = slip_configuration(self.faults, q["grasp"], q["post_grasp"])
        if slip is not None:  # injected fault: the grip fails early in the lift (Fig. 7.3)
            self._move("lift_until_slip", [slip], p.contact_joint_speed, segments)
            robot.set_gripper(robot.arm.gripper.opening_width)
            robot.step(p.release_time)
        self._move("lift", [q["post_grasp"]], p.contact_joint_speed, segments)
        # Carried slower: a friction grasp of a wide object slips when the hand swings fast.
        self._move("to_drop", [drop], p.carry_joint_speed, segments)
        self._release(drop, segments)
        self._move("home", [np.asarray(robot.arm.home, float)], p.joint_speed, segments)
        return float(width)

    def _release(self, drop: np.ndarray, segments: list[dict[str, Any]]) -> None:
        """Open over the bin, and make sure the hand is empty (gripper width feedback only).

        A box about as wide as the opening can stay wedged between the open fingers. Closing
        again tells: empty fingers close fully, a held object stops them. Then squeeze it
        (the coupled fingers square it up between the pads), open, tilt the wrist both ways
        and check again, up to ``release_retries`` times.
        """
        p, robot = self.params, self.robot
        opening = robot.arm.gripper.opening_width
        for attempt in range(p.release_retries + 1):
            robot.set_gripper(opening)
            robot.step(p.release_time)
            if attempt > 0 and p.shake > 0:
                for sign in (1.0, -1.0):
                    tilted = drop.copy()
                    tilted[5] = np.clip(tilted[5] + sign * p.shake, robot.arm.lower[5], robot.arm.upper[5])
                    self._move("shake", [tilted, drop], p.joint_speed, segments)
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

    def _push(self, action: PushAction, reach: ReachabilityResult, segments: list[dict[str, Any]],
              target: str | None = None) -> None:
        """Closed gripper: pre_push, down to the pushing pose, push through midway to end, up, home.

        Injected push faults (``target``'s final pose, a brushed neighbour) act once the
        gripper is up at ``post_push``, clear of the objects.
        """
        p, robot = self.params, self.robot
        path, q = self._by_label(reach)
        for need in ("pre_push", "pushing", "midway", "end", "post_push"):
            if need not in q:
                raise RobotError(f"cannot execute {action.pddl}: the reachability result has no {need!r} solution")
        robot.set_gripper(0.0)
        self._move("to_pre_push", path + [q["pre_push"]], p.joint_speed, segments)
        self._move("to_pushing", [q["pushing"]], p.contact_joint_speed, segments)
        self._move("push", [q["midway"], q["end"]], p.contact_joint_speed, segments)
        self._move("to_post_push", [q["post_push"]], p.contact_joint_speed, segments)
        if self.faults is not None:
            after_push(robot, self.faults, target, action.unit_vector())
            if self.workspace is not None:
                check_world(robot, self.workspace, f"after the injected push faults of {action.pddl}")
        self._move("home", [np.asarray(robot.arm.home, float)], p.joint_speed, segments)
        robot.set_gripper(robot.arm.gripper.opening_width)
