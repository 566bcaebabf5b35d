"""Physical pre-checks of an action, run before the reachability plugin (lazy, first action only).

The thesis checks only kinematics (IK) lazily. Two failures that the symbolic state cannot
see made clutter episodes fail in simulation, so :class:`PhysicalChecks` rejects such an
action the way an unreachable one is rejected: the result is infeasible, the backtracking
adds ``(ik_unfeasible_grasp o)`` / ``(ik_unfeasible_dir o d)`` (Sec. 3.5) and replans.

* Grasp width: a box that fits the open gripper with a millimetre to spare jams diagonally
  between the fingers and stays in the hand when they open (it then spoils every later
  grasp). The object's extent along the grasp's closing direction (tool y) is the 2nd-98th
  percentile span of its segment points (a hull grows with every flying pixel); grasps wider
  than the opening minus ``loop.grasp_width_margin`` are rejected (0 turns the check off).
* Grip depth: the grasp's fingertips are kept above the top of the object's supports (Sec.
  5.2); when a wrong ``on`` (an over-segmented object's pieces overlap) raises them to the
  object's own top, the gripper closes on air, again and again. Grasps whose fingers would
  hold less than ``loop.min_grip_depth`` of the object (fingertip to the median height of its
  top surface) are rejected.
* Table edge: a push whose object's predicted final place (the predicted grasp's closing
  point, ``state.predicted_overshoot`` included) is less than ``loop.table_edge_margin`` inside
  the perceived table outline (the convex hull of the table points, those over the bin left
  out: its rim is level with the table) pushes it off the table or where the camera does not
  see the table; it is rejected.
* Push tipping: the fingers touch the object's rear face from their tips up to its top (the
  palm stays above the top, Sec. 5.1), so on a tall, thin object the push acts high. Quasi-
  statically a box of base depth ``e`` along the push slides without tipping over its front
  edge while ``mu * h < e / 2``, with ``h`` the height of the push's line of action above the
  object's support and ``mu`` the object-table friction; the middle of the contact band is
  taken as ``h``. Pushes with ``mu * h >= e / 2`` are rejected (``loop.push_tipping_friction``;
  0 turns the check off). A toppled box lies on its side, usually too wide to grasp. This one
  is soft: when no action is feasible without such pushes, the loop decides again with
  ``allow_tipping`` set (``rejected_tipping`` says whether the check rejected any push).

Frames and units: ``world``, metres.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from tcf.gripper import GripperParams
from tcf.interfaces.reachability import ReachabilityResult
from tcf.objects import ObjectModel
from tcf.perception.geometry import plane_basis
from tcf.plane import Plane


class PhysicalChecks:
    """A reachability checker that first applies the grasp-width and push-tipping checks.

    Call :meth:`update` with the iteration's perception every iteration, before the first ``check``.
    """

    def __init__(self, inner: Any, gripper: GripperParams, grasp_width_margin: float,
                 push_tipping_friction: float, min_grip_depth: float = 0.01) -> None:
        """``inner``: the reachability plugin; ``gripper``: the arm's gripper (m);
        ``grasp_width_margin`` (m, 0: off), ``push_tipping_friction`` (-, 0: off) and ``min_grip_depth``
        (m, 0: off): see the module."""
        self.inner = inner
        self.gripper = gripper
        self.max_width = float(gripper.opening_width - grasp_width_margin) if grasp_width_margin > 0 else 0.0  # 0: off
        self.friction = float(push_tipping_friction)
        self.min_grip_depth = float(min_grip_depth)
        self.allow_tipping = False
        self.rejected_tipping = 0  # pushes rejected for tipping since the last update()
        self.points: dict[str, np.ndarray] = {}
        self.objects: dict[str, ObjectModel] = {}
        self.supports: dict[str, float] = {}
        self.table: Plane | None = None
        self.outline: np.ndarray | None = None  # (K, 2) CCW table hull in the plane basis (m)
        self.basis: np.ndarray | None = None  # (2, 3) the table plane's in-plane axes
        self.edge_margin = 0.0

    def update(self, objects: list[ObjectModel], table: Plane, facts: set[tuple[str, ...]],
               table_points: np.ndarray | None = None, edge_margin: float = 0.0) -> None:
        """This iteration's object models, table plane, symbolic facts (for the ``on`` supports)
        and, for the table-edge check, the table's points ((N, 3), world, m) and the margin (m, 0: off)."""
        self.outline, self.basis = None, None
        self.edge_margin = float(edge_margin)
        self.rejected_tipping = 0
        if table_points is not None and edge_margin > 0:
            pts = np.asarray(table_points, float).reshape(-1, 3)
            pts = pts[np.all(np.isfinite(pts), axis=1)]
            if len(pts) >= 3:
                self.basis = plane_basis(table.normal)
                uv = pts @ self.basis.T
                try:
                    hull = ConvexHull(uv)
                    self.outline = uv[hull.vertices]  # counter-clockwise in (u, v)
                except QhullError:  # a degenerate table: no edge check
                    self.outline = None
        self.objects = {o.name: o for o in objects}
        self.points = {o.name: np.asarray(o.points, float) for o in objects}
        self.table = table
        tops = {o.name: o.resting_height(table) for o in objects}
        self.supports = {}
        for fact in facts:
            if fact[0] == "on" and fact[2] in tops:
                self.supports[fact[1]] = max(self.supports.get(fact[1], 0.0), tops[fact[2]])

    def width(self, action: Any) -> float | None:
        """The object's extent (m) along a grasp's closing direction (tool y), or None without data."""
        pts = self.points.get(action.obj)
        pose = dict(action.waypoints).get("grasp")
        if pts is None or pose is None or len(pts) < 10:
            return None
        lo, hi = np.percentile(pts @ pose.rotation[:, 1], [2.0, 98.0])
        return float(hi - lo)

    def too_wide(self, action: Any) -> str | None:
        """Why a grasp ``action`` cannot take its object, or None."""
        width = self.width(action) if action.kind == "grasp" and self.max_width > 0 else None
        if width is None or width <= self.max_width:
            return None
        return (f"{action.obj} is {width * 100:.1f} cm across the closing direction; the open gripper takes "
                f"{self.max_width * 100:.1f} cm (loop.grasp_width_margin)")

    def _tip_height(self, pose: Any) -> float:
        """Height (m) above the table of the fingertips of the tool at ``pose``: they are
        ``closing_point_to_tip`` beyond the closing point along the approach (tool z)."""
        tip = pose.translation + self.gripper.closing_point_to_tip * pose.rotation[:, 2]
        return float(self.table.signed_distance(tip[None])[0])

    def grip_depth(self, action: Any) -> float | None:
        """How much of the object (m) a grasp's fingers hold: its top minus the fingertips'
        height, at most the finger length; None without data."""
        obj = self.objects.get(action.obj)
        pose = dict(action.waypoints).get("grasp")
        if obj is None or pose is None or self.table is None or len(obj.top_points) < 10:
            return None
        return min(obj.top_level(self.table) - self._tip_height(pose), self.gripper.finger_height)

    def too_shallow(self, action: Any) -> str | None:
        """Why a grasp ``action`` would close (nearly) above its object, or None."""
        depth = self.grip_depth(action) if action.kind == "grasp" and self.min_grip_depth > 0 else None
        if depth is None or depth >= self.min_grip_depth:
            return None
        return (f"the fingers would hold only {max(depth, 0.0) * 100:.1f} cm of {action.obj} (the grasp is raised "
                f"above its supports' top); at least {self.min_grip_depth * 100:.1f} cm needed (loop.min_grip_depth)")

    def inside_table(self, point: np.ndarray) -> float | None:
        """Signed distance (m) of ``point`` (world) inside the table outline, in the plane; None without one."""
        if self.outline is None or self.basis is None:
            return None
        uv = self.basis @ np.asarray(point, float)
        a, b = self.outline, np.roll(self.outline, -1, axis=0)
        edge = b - a
        length = np.maximum(np.linalg.norm(edge, axis=1), 1e-12)
        cross = (edge[:, 0] * (uv[1] - a[:, 1]) - edge[:, 1] * (uv[0] - a[:, 0])) / length  # > 0: left of a CCW edge
        return float(cross.min())

    def off_table(self, action: Any) -> str | None:
        """Why a push ``action`` would leave its object (nearly) off the table, or None."""
        if action.kind != "push" or self.edge_margin <= 0:
            return None
        predicted = dict(getattr(action, "predicted_grasp", [])).get("grasp")
        inside = None if predicted is None else self.inside_table(predicted.translation)
        if inside is None or inside >= self.edge_margin:
            return None
        return (f"pushing {action.obj} along {action.direction} leaves it {inside * 100:.1f} cm inside the seen table's "
                f"edge; at least {self.edge_margin * 100:.1f} cm needed (loop.table_edge_margin)")

    def tipping(self, action: Any) -> tuple[float, float] | None:
        """``(h, e)`` of a push (m): line-of-action height above the object's support and base
        depth along the push (span of the top surface, which a box's base equals); None without data."""
        obj = self.objects.get(action.obj)
        pose = dict(action.waypoints).get("pushing")
        end = dict(action.waypoints).get("end")
        if obj is None or pose is None or end is None or self.table is None or len(obj.top_points) < 10:
            return None
        support = self.supports.get(action.obj, 0.0)
        top = obj.top_level(self.table)
        lo = max(self._tip_height(pose), support)
        direction = np.asarray(end.translation - pose.translation, float)
        direction = direction - (direction @ self.table.normal) * self.table.normal
        norm = np.linalg.norm(direction)
        if top <= lo or norm < 1e-9:
            return None
        lo_e, hi_e = np.percentile(np.asarray(obj.top_points, float) @ (direction / norm), [2.0, 98.0])
        return 0.5 * (lo + top) - support, float(hi_e - lo_e)

    def tips_over(self, action: Any) -> str | None:
        """Why a push ``action`` would topple its object, or None."""
        if action.kind != "push" or self.friction <= 0 or self.allow_tipping:
            return None
        he = self.tipping(action)
        if he is None or self.friction * he[0] < he[1] / 2:
            return None
        self.rejected_tipping += 1
        h, e = he
        return (f"pushing {action.obj} along {action.direction} would tip it over: the push acts {h * 100:.1f} cm "
                f"above its support, its base is {e * 100:.1f} cm deep along the push "
                f"(tips when mu h >= e / 2, mu = {self.friction}, loop.push_tipping_friction)")

    def check(self, action: Any, q_start: np.ndarray) -> ReachabilityResult:
        """Infeasible with the reason when a check fails, otherwise the inner checker's answer."""
        why = self.too_wide(action) or self.too_shallow(action)
        if why is not None:
            return ReachabilityResult(False, failed_waypoint="grasp", reason=why)
        why = self.tips_over(action) or self.off_table(action)
        if why is not None:
            return ReachabilityResult(False, failed_waypoint="pushing", reason=why)
        return self.inner.check(action, q_start)
