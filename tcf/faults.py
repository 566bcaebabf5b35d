"""Fault injection (``faults.*``): the unexpected outcomes of the thesis's Sec. 7, on demand and seeded.

A researcher tests the loop's recovery (replanning, backtracking, sub-goals) against the
failures a real system meets. Each fault is off at 0 and draws from its own random stream
seeded by ``seed`` (``numpy.random.default_rng([seed, stream])``), so switching one fault on
does not change when another fires, and the same config gives the same faults.

Where each one acts (``world`` frame, SI units):

* ``push_noise`` / ``push_noise_rotation``: after a push, the pushed object ends offset by a
  normal draw of this standard deviation (m) in x and y and turned about the vertical by one
  of ``push_noise_rotation`` (rad): the "slightly different trajectory" of Sec. 7.
* ``neighbour_push``: with this probability per push, the nearest other object within
  ``neighbour_radius`` of the pushed one is moved ``neighbour_push_distance`` (m) along the
  push, as if the gripper had brushed it (Fig. 7.2).
* ``grasp_slip``: with this probability per grasp, the object slips out of the fingers
  early in the lift and falls back (Fig. 7.3): the fingers open ``slip_lift_fraction`` of the
  way (in joint space) from the grasp to the post-grasp pose.
* ``segmentation_split`` / ``segmentation_merge``: with this probability per iteration, one
  segment is cut in two across its longest horizontal axis, or one segment is merged with its
  nearest neighbour, for that iteration only (over- and under-segmentation, Sec. 4.4).
* ``missed_capture``: with this probability per capture, the sensor delivers no frame
  (:class:`~tcf.errors.SensorError`); the loop captures again (``loop.capture_retries``).
* ``planner_timeout``: with this probability per planner call, the call ends as a time-out
  (``status="timeout"``, no plan): that iteration has no action and the next replans.
* ``ik_failure``: with this probability per reachability query of the decision, the solver
  reports no solution: the backtracking marks the action ``ik_unfeasible_*`` and replans.
* ``abort_at_iteration`` (a test fault, not a fault of the thesis): at the first capture of
  this iteration (0-based; -1, the default, is off) the process calls :func:`os.abort`, as a
  segfault or an out-of-memory kill would end it. It tests that a sweep survives a dying
  worker (``tests/test_sweep_launchers.py``); no seed or stream is involved.

Object moves (push noise, neighbour) place the object directly (``set_object_pose`` of the
robot backend) and let the simulation settle; a move whose new footprint would interpenetrate
another object or leave the table is shortened (halved up to three times) or skipped, so the
fault never creates an impossible world. Every fault that fires is logged and recorded in
the iteration's trace record (``faults``) and counted in ``summary.json`` (``faults``).
"""

from __future__ import annotations

import dataclasses
import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tcf.errors import ConfigError, SensorError
from tcf.interfaces.reachability import ReachabilityResult
from tcf.pose import Pose
from tcf.symbolic import PlanResult

log = logging.getLogger("tcf.faults")

# One random stream per fault (the second entropy word), so they fire independently.
_STREAMS = {"push_noise": 1, "neighbour_push": 2, "grasp_slip": 3, "segmentation": 4,
            "missed_capture": 5, "planner_timeout": 6, "ik_failure": 7}
# The knobs that switch a fault on (the others shape a fault that is on).
LEVELS = ("push_noise", "push_noise_rotation", "neighbour_push", "grasp_slip", "segmentation_split",
          "segmentation_merge", "missed_capture", "planner_timeout", "ik_failure")
SETTLE_TIME = 0.3  # s of simulation after an object is placed by a fault


@dataclass
class FaultsConfig:
    """Fault injection levels (``faults.*``; every value 0 = off, the default; see :mod:`tcf.faults`)."""

    push_noise: float = 0.0  # std of the pushed object's final x, y offset (m)
    push_noise_rotation: float = 0.0  # std of its final turn about the vertical (rad)
    neighbour_push: float = 0.0  # probability per push that a neighbour is moved too (Fig. 7.2)
    neighbour_push_distance: float = 0.02  # how far that neighbour moves along the push (m)
    neighbour_radius: float = 0.12  # neighbours farther than this from the pushed object are left alone (m)
    grasp_slip: float = 0.0  # probability per grasp that the object slips out during the lift (Fig. 7.3)
    slip_lift_fraction: float = 0.15  # where in the lift (grasp -> post_grasp, joint space) it slips
    segmentation_split: float = 0.0  # probability per iteration that one segment is cut in two
    segmentation_merge: float = 0.0  # probability per iteration that one segment merges with its neighbour
    missed_capture: float = 0.0  # probability per capture that no frame arrives
    planner_timeout: float = 0.0  # probability per planner call that it times out
    ik_failure: float = 0.0  # probability per reachability query that the solver fails
    abort_at_iteration: int = -1  # test fault: os.abort() at this iteration's capture (-1: off)

    def __post_init__(self) -> None:
        probabilities = ("neighbour_push", "grasp_slip", "segmentation_split", "segmentation_merge",
                         "missed_capture", "planner_timeout", "ik_failure")
        for name in probabilities:
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ConfigError(f"faults.{name} is a probability, got {value}",
                                  f"give faults.{name}=P with 0 <= P <= 1 (0: off)")
        for name in ("push_noise", "push_noise_rotation", "neighbour_push_distance", "neighbour_radius"):
            if getattr(self, name) < 0:
                raise ConfigError(f"faults.{name} must not be negative, got {getattr(self, name)}",
                                  f"give faults.{name}=0 (off) or a positive value (m or rad)")
        if self.abort_at_iteration < -1:
            raise ConfigError(f"faults.abort_at_iteration must be -1 (off) or an iteration >= 0, got {self.abort_at_iteration}",
                              "give faults.abort_at_iteration=-1 (off) or e.g. 0")
        if not 0.0 < self.slip_lift_fraction <= 1.0:
            raise ConfigError(f"faults.slip_lift_fraction must be in (0, 1], got {self.slip_lift_fraction}",
                              "give e.g. faults.slip_lift_fraction=0.15")

    def levels(self) -> dict[str, float]:
        """The faults that can fire, with their levels (the shape parameters left out)."""
        return {name: getattr(self, name) for name in LEVELS if getattr(self, name) > 0}

    @property
    def any(self) -> bool:
        """Whether any fault can fire."""
        return bool(self.levels()) or self.abort_at_iteration >= 0


class FaultInjector:
    """The seeded random streams and the record of the faults that fired in an episode."""

    def __init__(self, cfg: FaultsConfig | None, seed: int) -> None:
        self.cfg = cfg or FaultsConfig()
        self._rngs = {name: np.random.default_rng([int(seed), k]) for name, k in _STREAMS.items()}
        self.iteration = 0
        self.events: list[dict[str, Any]] = []

    def fires(self, stream: str, probability: float) -> bool:
        """One Bernoulli draw of ``stream``'s generator (no draw when the probability is 0)."""
        return probability > 0 and bool(self._rngs[stream].random() < probability)

    def rng(self, stream: str) -> np.random.Generator:
        """The generator of ``stream`` (for the fault's own parameters)."""
        return self._rngs[stream]

    def record(self, fault: str, **detail: Any) -> None:
        """Log a fault that fired and keep it for the trace."""
        event = {"iteration": self.iteration, "fault": fault, **detail}
        self.events.append(event)
        log.info("fault injected: %s %s", fault, {k: v for k, v in detail.items()})

    def events_of(self, iteration: int) -> list[dict[str, Any]]:
        """The faults that fired in ``iteration``."""
        return [e for e in self.events if e["iteration"] == iteration]

    def counts(self) -> dict[str, int]:
        """How often each fault fired (for ``summary.json``)."""
        out: dict[str, int] = {}
        for e in self.events:
            out[e["fault"]] = out.get(e["fault"], 0) + 1
        return dict(sorted(out.items()))


# -- wrappers of the backends --------------------------------------------------------------
class _Delegating:
    """Forwards every attribute it does not define to the wrapped backend."""

    def __init__(self, inner: Any, faults: FaultInjector) -> None:
        self.inner = inner
        self.faults = faults

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)


class FaultySensor(_Delegating):
    """A depth sensor whose capture sometimes delivers no frame (``faults.missed_capture``)."""

    def capture(self, robot: Any) -> Any:
        """The wrapped sensor's capture, or :class:`SensorError` when the fault fires."""
        if self.faults.iteration == self.faults.cfg.abort_at_iteration:
            log.error("fault injected: abort_at_iteration=%d: the process aborts (os.abort)", self.faults.iteration)
            logging.shutdown()  # flush the job's log first: nothing runs after the abort
            os.abort()
        if self.faults.fires("missed_capture", self.faults.cfg.missed_capture):
            self.faults.record("missed_capture")
            raise SensorError("missed capture: the sensor delivered no frame (fault injection, faults.missed_capture)",
                              "set faults.missed_capture=0 to turn the fault off")
        return self.inner.capture(robot)


class FaultySegmenter(_Delegating):
    """A segmenter that sometimes over- or under-segments one object for one iteration."""

    def segment(self, cloud: Any, plane: Any) -> np.ndarray:
        """The wrapped segmenter's ids (one per point of ``cloud``, m, its frame), maybe split or merged."""
        ids = np.asarray(self.inner.segment(cloud, plane)).astype(np.int64).copy()
        cfg, f = self.faults.cfg, self.faults
        split = f.fires("segmentation", cfg.segmentation_split)
        merge = f.fires("segmentation", cfg.segmentation_merge)
        segments = [int(s) for s in np.unique(ids) if s >= 0]
        xyz = np.asarray(cloud.xyz, float)
        rng = f.rng("segmentation")
        if split and segments:
            s = segments[int(rng.integers(len(segments)))]
            rows = np.flatnonzero(ids == s)
            if len(rows) >= 20:
                flat = xyz[rows] - xyz[rows].mean(axis=0)
                flat -= np.outer(flat @ plane.normal, plane.normal)  # horizontal components only
                axis = np.linalg.svd(flat, full_matrices=False)[2][0]
                side = flat @ axis > np.median(flat @ axis)
                ids[rows[side]] = ids.max() + 1
                f.record("segmentation_split", segment=s, points=[int((~side).sum()), int(side.sum())])
        if merge and len(segments) >= 2:
            s = segments[int(rng.integers(len(segments)))]
            centres = {k: xyz[ids == k].mean(axis=0) for k in segments}
            other = min((k for k in segments if k != s), key=lambda k: float(np.linalg.norm(centres[k] - centres[s])))
            ids[ids == other] = s
            f.record("segmentation_merge", segment=s, merged=other)
        return ids


class FaultyPlanner(_Delegating):
    """A planner whose call sometimes times out (``faults.planner_timeout``)."""

    def plan(self, state: Any, workdir: Path | None = None) -> PlanResult:
        """The wrapped planner's result, or a time-out without a plan when the fault fires."""
        if self.faults.fires("planner_timeout", self.faults.cfg.planner_timeout):
            self.faults.record("planner_timeout")
            name = str(getattr(self.inner, "name", type(self.inner).__name__))
            return PlanResult(None, None, "timeout", name, 0.0, "time-out injected (faults.planner_timeout)")
        return self.inner.plan(state, workdir)


class FaultyReachability(_Delegating):
    """A reachability checker whose solver sometimes fails (``faults.ik_failure``)."""

    def check(self, action: Any, q_start: np.ndarray) -> ReachabilityResult:
        """The wrapped check, or an infeasible result (no solution) when the fault fires."""
        if self.faults.fires("ik_failure", self.faults.cfg.ik_failure):
            self.faults.record("ik_failure", action=str(action.pddl))
            first = action.waypoints[0][0] if action.waypoints else None
            return ReachabilityResult(False, failed_waypoint=first,
                                      reason="IK solver failed (fault injection, faults.ik_failure)")
        return self.inner.check(action, q_start)


# -- faults of execution ---------------------------------------------------------------------
def slip_configuration(faults: FaultInjector | None, q_grasp: np.ndarray, q_post: np.ndarray) -> np.ndarray | None:
    """Joints (rad) early in the lift where the object slips out, or None when no slip fires."""
    if faults is None or not faults.fires("grasp_slip", faults.cfg.grasp_slip):
        return None
    f = faults.cfg.slip_lift_fraction
    faults.record("grasp_slip", lift_fraction=f)
    return np.asarray(q_grasp, float) + f * (np.asarray(q_post, float) - np.asarray(q_grasp, float))


def _yaw_pose(pose: Pose, offset: np.ndarray, yaw: float) -> Pose:
    """``pose`` moved by ``offset`` (m, world) and turned by ``yaw`` (rad) about the world vertical."""
    c, s = np.cos(yaw), np.sin(yaw)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return Pose(turn @ pose.rotation, pose.translation + offset, pose.frame, pose.child)


def _fits(robot: Any, name: str, pose: Pose) -> bool:
    """Whether object ``name`` at ``pose`` (world) stays on the table without entering another object."""
    from tcf.scenes.geometry import margin_inside_rect, penetration
    from tcf.scenes.resolve import object_prism

    specs = {o.name: o for o in robot.scene.objects}
    poses = robot.object_poses()

    def prism(n: str, p: Pose) -> Any:
        return object_prism(dataclasses.replace(specs[n], position=list(p.translation), rpy=list(p.rpy)))

    try:
        moved = prism(name, pose)
    except Exception as exc:  # e.g. a mesh whose file is relative to a scene folder: do not move it
        log.info("fault: cannot check the footprint of %s (%s); not moved", name, exc)
        return False
    table = robot.scene.table
    lo = np.asarray(table.center, float) - np.asarray(table.size, float) / 2
    if margin_inside_rect(moved, lo, lo + np.asarray(table.size, float)) < 0:
        return False
    return all(penetration(moved, prism(n, p)) <= 1e-4 for n, p in poses.items() if n != name and n in specs)


def place_with_fault(robot: Any, faults: FaultInjector, fault: str, name: str, offset: np.ndarray, yaw: float) -> bool:
    """Move object ``name`` by ``offset`` (m, world) and ``yaw`` (rad); shortened or skipped where it does not fit.

    Returns whether the object was moved; settles the simulation for ``SETTLE_TIME`` s.
    """
    pose = robot.object_poses().get(name)
    if pose is None:
        return False
    for scale in (1.0, 0.5, 0.25, 0.125):
        target = _yaw_pose(pose, scale * np.asarray(offset, float), scale * yaw)
        if _fits(robot, name, target):
            robot.set_object_pose(name, target)
            robot.step(SETTLE_TIME)
            faults.record(fault, object=name, offset=[round(float(v), 4) for v in scale * np.asarray(offset)],
                          yaw=round(float(scale * yaw), 4))
            return True
    faults.record(fault, object=name, skipped="no collision-free place for the move")
    return False


def after_push(robot: Any, faults: FaultInjector | None, target: str | None, direction: np.ndarray) -> None:
    """Push noise on ``target`` and maybe a moved neighbour, after a push along ``direction`` (unit, world)."""
    if faults is None or target is None:
        return
    cfg = faults.cfg
    if cfg.push_noise > 0 or cfg.push_noise_rotation > 0:
        rng = faults.rng("push_noise")
        offset = np.array([*rng.normal(0.0, cfg.push_noise, 2), 0.0]) if cfg.push_noise > 0 else np.zeros(3)
        yaw = float(rng.normal(0.0, cfg.push_noise_rotation)) if cfg.push_noise_rotation > 0 else 0.0
        place_with_fault(robot, faults, "push_noise", target, offset, yaw)
    if faults.fires("neighbour_push", cfg.neighbour_push):
        poses = robot.object_poses()
        if target not in poses:
            return
        here = poses[target].translation
        others = [(float(np.linalg.norm(p.translation[:2] - here[:2])), n) for n, p in poses.items() if n != target]
        near = [(d, n) for d, n in others if d <= cfg.neighbour_radius]
        if not near:
            faults.record("neighbour_push", skipped=f"no object within {cfg.neighbour_radius} m")
            return
        _, neighbour = min(near)
        step = np.array([direction[0], direction[1], 0.0]) * cfg.neighbour_push_distance
        yaw = float(faults.rng("neighbour_push").normal(0.0, 0.2))
        place_with_fault(robot, faults, "neighbour_push", neighbour, step, yaw)
