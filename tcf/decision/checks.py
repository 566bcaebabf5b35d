"""Physical pre-checks of an action, run before the reachability plugin (lazy, first action only).

The thesis checks only kinematics (IK) lazily. Failures that the symbolic state cannot see
made clutter episodes fail in simulation, so :class:`PhysicalChecks` rejects such an action
the way an unreachable one is rejected: the result is infeasible, the backtracking adds
``(ik_unfeasible_grasp o)`` / ``(ik_unfeasible_dir o d)`` (Sec. 3.5) and replans.

The checks are objects, applied in the order of ``loop.checks`` and each only to the actions
whose kind names it (:meth:`tcf.actions.ActionKind.checks`: the grasp names ``grasp_width``
and ``grip_depth``, the push ``tipping`` and ``table_edge``); the first that rejects answers.
A new check is one :class:`PhysicalCheck` subclass in :data:`CHECKS` and its name in
``loop.checks`` and in the kinds it applies to.

* ``grasp_width`` (:class:`GraspWidth`): a box that fits the open gripper with a millimetre to
  spare jams diagonally between the fingers and stays in the hand when they open (it then
  spoils every later grasp). The object's extent along the grasp's closing direction (tool y)
  is the 2nd-98th percentile span of its segment points (a hull grows with every flying
  pixel); grasps wider than the opening minus ``loop.grasp_width_margin`` are rejected (0
  turns the check off).
* ``grip_depth`` (:class:`GripDepth`): the grasp's fingertips are kept above the top of the
  object's supports (Sec. 5.2); when a wrong ``on`` (an over-segmented object's pieces
  overlap) raises them to the object's own top, the gripper closes on air, again and again.
  Grasps whose fingers would hold less than ``loop.min_grip_depth`` of the object (fingertip
  to the median height of its top surface) are rejected (0: off).
* ``tipping`` (:class:`Tipping`): the fingers touch the object's rear face from their tips up
  to its top (the palm stays above the top, Sec. 5.1), so on a tall, thin object the push acts
  high. Quasi-statically a box of base depth ``e`` along the push slides without tipping over
  its front edge while ``mu * h < e / 2``, with ``h`` the height of the push's line of action
  above the object's support and ``mu`` the object-table friction; the middle of the contact
  band is taken as ``h``. Pushes with ``mu * h >= e / 2`` are rejected
  (``loop.push_tipping_friction``; 0 turns the check off). A toppled box lies on its side,
  usually too wide to grasp. This one is soft: when no action is feasible without such
  pushes, the ``tipping`` last resort (:mod:`tcf.decision.last_resorts`) decides again with
  it allowed (:meth:`PhysicalChecks.allowing`).
* ``table_edge`` (:class:`TableEdge`): a push whose object's predicted final place (the
  predicted grasp's closing point, ``state.predicted_overshoot`` included) is less than
  ``loop.table_edge_margin`` inside the perceived table outline (the convex hull of the table
  points, those over the bin left out: its rim is level with the table) pushes it off the
  table or where the camera does not see the table; it is rejected (0: off). The same holds
  for the predicted centroids of the neighbours it would shove along (``PushAction.shoved``).

After the checks and the reachability plugin, the run's ``predictor`` (:mod:`tcf.interfaces.predictor`)
looks ahead at the actions of the kinds that list ``prediction``: a predicted loss, topple or
unmoved target rejects the action the same way (``predictor=geometric``, the default, predicts
nothing). Its predictions go to :attr:`PhysicalChecks.predictions` (the trace's ``predictions``).

Frames and units: ``world``, metres.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections import Counter
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar

import numpy as np

from tcf.actions import Action
from tcf.actions.kinds import ActionKinds, thesis_kinds
from tcf.errors import ConfigError
from tcf.gripper import GripperParams
from tcf.interfaces.predictor import Predictor
from tcf.interfaces.reachability import ReachabilityChecker, ReachabilityResult
from tcf.objects import ObjectModel
from tcf.perception.geometry import plane_basis
from tcf.plane import Plane
from tcf.pose import Pose


@dataclass
class CheckScene:
    """What the checks measure an action against, one iteration (``world``, m).

    Attributes:
        objects: the object models by name.
        table: the table plane.
        supports: object -> resting height (m above ``table``) of its highest ``on`` support.
        table_points: (N, 3) the seen table's points (those over the bin left out), or None.
    """

    objects: dict[str, ObjectModel]
    table: Plane
    supports: dict[str, float] = field(default_factory=dict)
    table_points: np.ndarray | None = None

    @classmethod
    def of(cls, objects: Sequence[ObjectModel], table: Plane, facts: set[tuple[str, ...]],
           table_points: np.ndarray | None = None) -> CheckScene:
        """The scene of ``objects`` on ``table``; ``facts``' ``on`` relations give the supports."""
        tops = {o.name: o.resting_height(table) for o in objects}
        supports: dict[str, float] = {}
        for fact in facts:
            if fact[0] == "on" and fact[2] in tops:
                supports[fact[1]] = max(supports.get(fact[1], 0.0), tops[fact[2]])
        return cls({o.name: o for o in objects}, table, supports, table_points)

    @cached_property
    def outline(self) -> tuple[np.ndarray, np.ndarray] | None:
        """``(basis, outline)``: the table plane's in-plane axes (2, 3) and the CCW convex hull
        (K, 2) of ``table_points`` in that basis; None without (enough) points."""
        if self.table_points is None:
            return None
        pts = np.asarray(self.table_points, float).reshape(-1, 3)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if len(pts) < 3:
            return None
        basis = plane_basis(self.table.normal)
        uv = pts @ basis.T
        from scipy.spatial import ConvexHull, QhullError  # here: importing SciPy costs every command's start-up

        try:
            hull = ConvexHull(uv)
        except QhullError:  # a degenerate table: no edge check
            return None
        return basis, uv[hull.vertices]  # counter-clockwise in (u, v)

    def inside_table(self, point: np.ndarray) -> float | None:
        """Signed distance (m) of ``point`` (world) inside the table outline, in the plane; None without one."""
        if self.outline is None:
            return None
        basis, outline = self.outline
        uv = basis @ np.asarray(point, float)
        a, b = outline, np.roll(outline, -1, axis=0)
        edge = b - a
        length = np.maximum(np.linalg.norm(edge, axis=1), 1e-12)
        cross = (edge[:, 0] * (uv[1] - a[:, 1]) - edge[:, 1] * (uv[0] - a[:, 0])) / length  # > 0: left of a CCW edge
        return float(cross.min())

    def tip_height(self, pose: Pose, gripper: GripperParams) -> float:
        """Height (m) above the table of the fingertips of the tool at ``pose``: they are
        ``closing_point_to_tip`` beyond the closing point along the approach (tool z)."""
        tip = pose.translation + gripper.closing_point_to_tip * pose.rotation[:, 2]
        return float(self.table.signed_distance(tip[None])[0])


class PhysicalCheck(ABC):
    """One physical pre-check. ``name`` is what action kinds list in :meth:`ActionKind.checks`;
    ``waypoint`` is reported as the failed one when it rejects."""

    name: ClassVar[str]
    waypoint: ClassVar[str]

    @property
    @abstractmethod
    def active(self) -> bool:
        """False when its parameter turns it off (0)."""

    @abstractmethod
    def reject(self, action: Action, scene: CheckScene) -> str | None:
        """Why ``action`` fails this check (naming the config key), or None."""

    @classmethod
    @abstractmethod
    def from_config(cls, gripper: GripperParams, lcfg: Any) -> PhysicalCheck:
        """The check with the parameters of ``lcfg`` (a :class:`tcf.config.LoopConfig`) and the arm's gripper."""


class GraspWidth(PhysicalCheck):
    """Grasps wider than the open gripper minus ``loop.grasp_width_margin`` (m; 0: off)."""

    name = "grasp_width"
    waypoint = "grasp"

    def __init__(self, gripper: GripperParams, margin: float) -> None:
        self.max_width = float(gripper.opening_width - margin) if margin > 0 else 0.0  # 0: off

    @classmethod
    def from_config(cls, gripper: GripperParams, lcfg: Any) -> GraspWidth:
        return cls(gripper, lcfg.grasp_width_margin)

    @property
    def active(self) -> bool:
        return self.max_width > 0

    def width(self, action: Action, scene: CheckScene) -> float | None:
        """The object's extent (m) along a grasp's closing direction (tool y), or None without data."""
        obj = scene.objects.get(action.obj)
        pose = dict(action.waypoints).get("grasp")
        if obj is None or pose is None or len(obj.points) < 10:
            return None
        lo, hi = np.percentile(np.asarray(obj.points, float) @ pose.rotation[:, 1], [2.0, 98.0])
        return float(hi - lo)

    def reject(self, action: Action, scene: CheckScene) -> str | None:
        width = self.width(action, scene)
        if width is None or width <= self.max_width:
            return None
        return (f"{action.obj} is {width * 100:.1f} cm across the closing direction; the open gripper takes "
                f"{self.max_width * 100:.1f} cm (loop.grasp_width_margin)")


class GripDepth(PhysicalCheck):
    """Grasps whose fingers would hold under ``loop.min_grip_depth`` (m; 0: off) of the object."""

    name = "grip_depth"
    waypoint = "grasp"

    def __init__(self, gripper: GripperParams, min_depth: float) -> None:
        self.gripper = gripper
        self.min_depth = float(min_depth)

    @classmethod
    def from_config(cls, gripper: GripperParams, lcfg: Any) -> GripDepth:
        return cls(gripper, lcfg.min_grip_depth)

    @property
    def active(self) -> bool:
        return self.min_depth > 0

    def depth(self, action: Action, scene: CheckScene) -> float | None:
        """How much of the object (m) a grasp's fingers hold: its top minus the fingertips'
        height, at most the finger length; None without data."""
        obj = scene.objects.get(action.obj)
        pose = dict(action.waypoints).get("grasp")
        if obj is None or pose is None or len(obj.top_points) < 10:
            return None
        return min(obj.top_level(scene.table) - scene.tip_height(pose, self.gripper), self.gripper.finger_height)

    def reject(self, action: Action, scene: CheckScene) -> str | None:
        depth = self.depth(action, scene)
        if depth is None or depth >= self.min_depth:
            return None
        return (f"the fingers would hold only {max(depth, 0.0) * 100:.1f} cm of {action.obj} (the grasp is raised "
                f"above its supports' top); at least {self.min_depth * 100:.1f} cm needed (loop.min_grip_depth)")


class Tipping(PhysicalCheck):
    """Pushes that would tip their object: ``mu h >= e / 2`` (``loop.push_tipping_friction`` = mu; 0: off)."""

    name = "tipping"
    waypoint = "pushing"

    def __init__(self, gripper: GripperParams, friction: float) -> None:
        self.gripper = gripper
        self.friction = float(friction)

    @classmethod
    def from_config(cls, gripper: GripperParams, lcfg: Any) -> Tipping:
        return cls(gripper, lcfg.push_tipping_friction)

    @property
    def active(self) -> bool:
        return self.friction > 0

    def measure(self, action: Action, scene: CheckScene) -> tuple[float, float] | None:
        """``(h, e)`` of a push (m): line-of-action height above the object's support and base
        depth along the push (span of the top surface, which a box's base equals); None without data."""
        obj = scene.objects.get(action.obj)
        poses = dict(action.waypoints)
        pose, end = poses.get("pushing"), poses.get("end")
        if obj is None or pose is None or end is None or len(obj.top_points) < 10:
            return None
        table = scene.table
        support = scene.supports.get(action.obj, 0.0)
        top = obj.top_level(table)
        lo = max(scene.tip_height(pose, self.gripper), support)
        direction = np.asarray(end.translation - pose.translation, float)
        direction = direction - (direction @ table.normal) * table.normal
        norm = np.linalg.norm(direction)
        if top <= lo or norm < 1e-9:
            return None
        lo_e, hi_e = np.percentile(np.asarray(obj.top_points, float) @ (direction / norm), [2.0, 98.0])
        return 0.5 * (lo + top) - support, float(hi_e - lo_e)

    def reject(self, action: Action, scene: CheckScene) -> str | None:
        he = self.measure(action, scene)
        if he is None or self.friction * he[0] < he[1] / 2:
            return None
        h, e = he
        return (f"pushing {action.obj} along {' '.join(action.args)} would tip it over: the push acts "
                f"{h * 100:.1f} cm above its support, its base is {e * 100:.1f} cm deep along the push "
                f"(tips when mu h >= e / 2, mu = {self.friction}, loop.push_tipping_friction)")


class TableEdge(PhysicalCheck):
    """Pushes leaving their object under ``loop.table_edge_margin`` (m; 0: off) inside the seen table."""

    name = "table_edge"
    waypoint = "pushing"

    def __init__(self, margin: float) -> None:
        self.margin = float(margin)

    @classmethod
    def from_config(cls, gripper: GripperParams, lcfg: Any) -> TableEdge:
        return cls(lcfg.table_edge_margin)

    @property
    def active(self) -> bool:
        return self.margin > 0

    def reject(self, action: Action, scene: CheckScene) -> str | None:
        predicted = dict(action.predicted).get("grasp")
        places = [] if predicted is None else [(action.obj, predicted.translation)]
        places += getattr(action, "shoved", [])  # the neighbours a shove moves along
        for name, point in places:
            inside = scene.inside_table(point)
            if inside is not None and inside < self.margin:
                whose = "it" if name == action.obj else f"{name}, shoved along,"
                return (f"pushing {action.obj} along {' '.join(action.args)} leaves {whose} {inside * 100:.1f} cm inside "
                        f"the seen table's edge; at least {self.margin * 100:.1f} cm needed (loop.table_edge_margin)")
        return None


#: The name a kind lists in :meth:`ActionKind.checks` to be looked ahead at by the run's ``predictor``.
PREDICTION = "prediction"

#: The known checks by name (the names of ``loop.checks`` and of :meth:`ActionKind.checks`).
CHECKS: dict[str, type[PhysicalCheck]] = {c.name: c for c in (GraspWidth, GripDepth, Tipping, TableEdge)}


def check_classes(names: Sequence[str]) -> list[type[PhysicalCheck]]:
    """The classes of the checks called ``names`` (``loop.checks``), in that order."""
    names = list(names)
    unknown = [n for n in names if n not in CHECKS]
    if unknown or len(set(names)) != len(names):
        raise ConfigError(f"loop.checks={names}: " + (f"unknown check(s) {unknown}" if unknown else "a check twice"),
                          f"list each of {sorted(CHECKS)} at most once, in the order to apply them "
                          "(loop.checks=[] for none)")
    return [CHECKS[n] for n in names]


def build_checks(names: Sequence[str], gripper: GripperParams, lcfg: Any) -> list[PhysicalCheck]:
    """The checks called ``names`` (``loop.checks``), in that order, with ``lcfg``'s parameters."""
    return [cls.from_config(gripper, lcfg) for cls in check_classes(names)]


class PhysicalChecks:
    """A reachability checker that first applies the physical pre-checks, in order.

    Call :meth:`update` with the iteration's perception every iteration, before the first ``check``.

    Attributes:
        inner: the reachability plugin (what answers when no check rejects).
        checks: the checks in the order they are applied.
        kinds: the run's action kinds (each kind says which checks apply to it).
        scene: this iteration's :class:`CheckScene` (None before :meth:`update`: nothing is rejected).
        rejected: check name -> actions it rejected since the last :meth:`update`.
    """

    def __init__(self, inner: ReachabilityChecker, checks: Sequence[PhysicalCheck],
                 kinds: ActionKinds | None = None, predictor: Predictor | None = None,
                 gripper: GripperParams | None = None) -> None:
        self.inner = inner
        self.checks = list(checks)
        self.kinds = kinds or thesis_kinds()
        self.predictor = predictor
        self.gripper = gripper or GripperParams()
        self.scene: CheckScene | None = None
        self.rejected: Counter[str] = Counter()
        self.predictions: list[dict[str, Any]] = []
        self._allowed: set[str] = set()
        for kind in self.kinds:
            unknown = [n for n in kind.checks() if n not in CHECKS and n != PREDICTION]
            if unknown:
                raise ConfigError(f"action kind {kind.name!r} names unknown physical check(s) {unknown}",
                                  f"name checks of {sorted([*CHECKS, PREDICTION])} in its checks(), or add the check "
                                  "to tcf.decision.checks.CHECKS")

    @classmethod
    def from_config(cls, inner: ReachabilityChecker, gripper: GripperParams, lcfg: Any,
                    kinds: ActionKinds | None = None, predictor: Predictor | None = None) -> PhysicalChecks:
        """``lcfg.checks`` with ``lcfg``'s parameters (a :class:`tcf.config.LoopConfig`) before ``inner``,
        and ``predictor``'s look-ahead after it."""
        return cls(inner, build_checks(lcfg.checks, gripper, lcfg), kinds, predictor, gripper)

    def update(self, objects: Sequence[ObjectModel], table: Plane, facts: set[tuple[str, ...]],
               table_points: np.ndarray | None = None) -> None:
        """This iteration's object models, table plane, symbolic facts (for the ``on`` supports)
        and, for the table-edge check, the table's points ((N, 3), world, m)."""
        self.scene = CheckScene.of(objects, table, facts, table_points)
        self.rejected.clear()
        self.predictions = []

    def set_obstacles(self, hulls: list[np.ndarray]) -> None:
        """The inner checker's optional ``set_obstacles`` (:class:`tcf.interfaces.reachability.ObstacleAware`);
        nothing for a checker without obstacles. Looked up as an attribute, not by ``isinstance``: a
        delegating wrapper (the fault injector's) offers it only through ``__getattr__``, which
        Python 3.12's protocol checks do not see."""
        set_obstacles = getattr(self.inner, "set_obstacles", None)
        if set_obstacles is not None:
            set_obstacles(hulls)

    @contextmanager
    def allowing(self, name: str) -> Iterator[None]:
        """Within the block, the check called ``name`` rejects nothing (a last resort's relaxation)."""
        self._allowed.add(name)
        try:
            yield
        finally:
            self._allowed.discard(name)

    def rejection(self, action: Action) -> tuple[PhysicalCheck, str] | None:
        """The first check of ``action``'s kind that rejects it, with the reason; None if it passes them all."""
        if self.scene is None:
            return None
        applies = self.kinds.of(action).checks()
        for check in self.checks:
            if check.name in applies and check.name not in self._allowed and check.active:
                why = check.reject(action, self.scene)
                if why is not None:
                    self.rejected[check.name] += 1
                    return check, why
        return None

    def check(self, action: Action, q_start: np.ndarray) -> ReachabilityResult:
        """Infeasible with the reason when a check rejects ``action``, otherwise the inner checker's answer."""
        rejected = self.rejection(action)
        if rejected is not None:
            return ReachabilityResult(False, failed_waypoint=rejected[0].waypoint, reason=rejected[1])
        result = self.inner.check(action, q_start)
        if not result.feasible or self.predictor is None or self.scene is None or PREDICTION in self._allowed \
                or PREDICTION not in self.kinds.of(action).checks():
            return result
        prediction = self.predictor.predict(action, self.scene, self.gripper)
        if prediction is None:
            return result
        self.predictions.append({"action": action.pddl, **prediction.to_dict()})
        if prediction.fails:
            self.rejected[PREDICTION] += 1
            moved = ", ".join(f"{k} {v * 100:.1f} cm" for k, v in prediction.moved.items()) or "nothing moves"
            return ReachabilityResult(False, failed_waypoint="end", reason=(
                f"the look-ahead (predictor) expects {action.pddl} to end {prediction.outcome.replace('_', ' ')} "
                f"({moved}; off the table: {prediction.off_table or 'none'}, toppled: {prediction.toppled or 'none'})"))
        return result
