"""Grasp and push poses of an object model (thesis Ch. 5), as tool-frame poses in ``world``.

Every pose returned is a :class:`Pose` with ``frame = obj.frame`` (``world``) and
``child = "tool"``: its rotation's columns are the tool axes in world (x, y = closing
direction, z = approach direction), its translation the closing point (m). Heights are
measured along the table normal ``n`` from the table plane.

Grasp (Sec. 5.2): closing direction orthogonal to the principal axis, approach along the
third principal direction of the top surface (pointing down into the object), closing
point ``closing_depth`` below the top-surface centroid along the approach; approach pose
``approach_distance`` back along the approach; post-grasp ``lift_height`` up along n.

Push along direction d (Sec. 5.1, Eq. 5.1.1): tool z = -n, tool x = -d. The thesis's rows
(dir2, dir4, -n) for d = dir1 form a left-handed frame with our dir3 = sign(n x dir1)
(DESIGN.md), so the closing axis is y = z x x = n x d (= dir3 for dir1); the gripper is
symmetric about it, so the geometry is the thesis's. That is the *wide* pose (closing
direction orthogonal to the push, fingers far apart: stable). A *thin* object (narrower
across the push than ``thin_object_width``) is pushed with the closing direction parallel to
the push (y = d, x = n x d), so the fingers do not stick out sideways onto neighbours
(Fig. 5.4). The closing point is ``pushing_distance`` behind the object's rear extent, at the
height where the finger bases are ``push_palm_clearance`` above the object's top (the fingers
touch the object, the palm does not). Path: pre-push (``lift_height`` above), pushing pose,
midway, end, post-push (``lift_height`` above the end).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tcf.actions import GraspAction, PushAction
from tcf.objects import DIRECTIONS, ObjectModel
from tcf.plane import Plane
from tcf.pose import Pose
from tcf.state.config import StateConfig
from tcf.state.gripper_model import GripperModel

TOOL = "tool"


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3-vector cross product (np.cross costs ~15x more on single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def fast_pose(rotation: np.ndarray, translation: np.ndarray, frame: str = "world", child: str = "") -> Pose:
    """A :class:`Pose` without the constructor's conversions (about 5x cheaper).

    Only for arrays this package built itself: ``rotation`` a float (3, 3) rotation matrix,
    ``translation`` a float (3,) vector. State generation makes a few hundred poses per call.
    """
    pose = object.__new__(Pose)
    # one dict update instead of four frozen-dataclass setattrs (Pose has no __slots__)
    pose.__dict__.update(rotation=rotation, translation=translation, frame=frame, child=child)
    return pose


def _tool_pose(rotation: np.ndarray, point: np.ndarray, frame: str) -> Pose:
    return fast_pose(rotation, point, frame, TOOL)


def _translated(pose: Pose, offset: np.ndarray) -> Pose:
    return fast_pose(pose.rotation, pose.translation + offset, pose.frame, pose.child)


def approach_axis(obj: ObjectModel, normal: np.ndarray, cfg: StateConfig) -> np.ndarray:
    """The grasp's approach direction (unit, world): minus the top surface's third principal direction.

    Falls back to straight down (-``normal``, the table's) when the top surface has fewer than
    3 points, is degenerate, or its third direction is tilted more than ``cfg.max_approach_tilt``
    from the normal.
    """
    n = _unit(np.asarray(normal, float))
    pts = np.asarray(obj.top_points, float)
    if not cfg.approach_from_pca or len(pts) < 3:
        return -n
    centred = pts - pts.mean(axis=0)
    evals, evecs = np.linalg.eigh(centred.T @ centred)
    if evals[1] <= 1e-12 * max(evals[2], 1e-300):  # collinear points: no plane
        return -n
    third = evecs[:, 0] * (1.0 if evecs[:, 0] @ n >= 0.0 else -1.0)  # sign: pointing up
    if third @ n < np.cos(cfg.max_approach_tilt):
        return -n
    return -third


def grasp_pose(obj: ObjectModel, table: Plane, cfg: StateConfig, support: float = 0.0,
               approach: np.ndarray | None = None) -> Pose:
    """The grasp pose (tool in ``world``) of ``obj`` where it is.

    ``support`` is the height (m, above the table) of the surface ``obj`` stands on: the
    table (0) or the top of the object it is on. With ``cfg.tip_clearance`` > 0, the closing
    depth shrinks so the fingertips stay that far above it. ``approach``: the object's
    :func:`approach_axis` (unit, world) when the caller has it already.
    """
    g = cfg.gripper
    z = approach_axis(obj, table.normal, cfg) if approach is None else approach
    d1 = np.asarray(obj.directions[0], float)
    x = d1 - (d1 @ z) * z  # principal axis, orthogonal to the approach
    if np.linalg.norm(x) < 1e-6:  # principal axis along the approach: any orthogonal axis
        x = np.cross(z, [1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.cross(z, [0.0, 1.0, 0.0])
    x = _unit(x)
    y = _cross(z, x)  # closing direction: orthogonal to the principal axis
    top = np.asarray(obj.top_centroid, float)
    depth = cfg.closing_depth
    if cfg.tip_clearance > 0:
        cos_tilt = float(-(z @ table.normal))
        top_h = float(table.signed_distance(top[None])[0]) - support
        depth = min(depth, (top_h - cfg.tip_clearance) / cos_tilt - g.closing_point_to_tip)
        depth = max(depth, -g.closing_point_to_tip)  # at worst the fingertips at the top surface
    return _tool_pose(np.array([x, y, z]).T, top + depth * z, obj.frame)


def grasp_waypoints(pose: Pose, table: Plane, cfg: StateConfig) -> list[tuple[str, Pose]]:
    """``[("post_grasp", ..), ("approach", ..), ("grasp", ..)]`` from a grasp pose (Sec. 5.2)."""
    z = pose.rotation[:, 2]
    return [
        ("post_grasp", _translated(pose, cfg.lift_height * table.normal)),
        ("approach", _translated(pose, -cfg.approach_distance * z)),
        ("grasp", pose),
    ]


def grasp_action(obj: ObjectModel, table: Plane, cfg: StateConfig, support: float = 0.0) -> GraspAction:
    """The :class:`GraspAction` of ``obj`` with its three waypoints."""
    return GraspAction(obj.name, grasp_waypoints(grasp_pose(obj, table, cfg, support), table, cfg))


@dataclass(frozen=True)
class PushGeometry:
    """The geometry of pushing one object along one direction, before the length is known.

    Attributes:
        direction: ``dir1``..``dir4``.
        vector: (3,) unit push direction in world, on the table plane.
        thin: True when the object is narrower across the push than ``thin_object_width``
            (closing direction parallel to the push), False otherwise (orthogonal).
        width_across: the object's extent across the push, on the table plane (m).
        pushing_pose: the closed gripper's start pose (tool in world).
        rear_extent: how far the object reaches behind its centroid, against the push (m).
        front_extent: how far the closed fingers reach ahead of the closing point, along the push (m).
    """

    direction: str
    vector: np.ndarray
    thin: bool
    width_across: float
    pushing_pose: Pose
    rear_extent: float
    front_extent: float


def push_rotation(push: np.ndarray, normal: np.ndarray, thin: bool) -> np.ndarray:
    """Tool rotation (columns x, y, z in world) for pushing along the unit vector ``push``.

    z = -n always. Wide: x = -push, y = n x push (Eq. 5.1.1). Thin: y = push, x = n x push.
    """
    side = _cross(normal, push)
    if thin:
        return np.array([side, push, -normal]).T
    return np.array([-push, side, -normal]).T


def all_push_geometries(
    obj: ObjectModel, table: Plane, cfg: StateConfig, gripper: GripperModel, support: float = 0.0
) -> dict[str, PushGeometry]:
    """Pushing direction, thin/wide choice and pushing pose of ``obj`` along dir1..dir4.

    ``support`` is the height (m) of the surface ``obj`` stands on (see :func:`grasp_pose`).
    """
    n = table.normal
    dirs = np.asarray(obj.directions, float)
    dirs = dirs - np.outer(dirs @ n, n)  # on the table plane (perception gives them so; guard drift)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    # (4, 3) n x d: across each push, on the plane, as push_rotation (np.cross is slow on tiny arrays)
    dx, dy, dz = dirs[:, 0], dirs[:, 1], dirs[:, 2]
    sides = np.stack([n[1] * dz - n[2] * dy, n[2] * dx - n[0] * dz, n[0] * dy - n[1] * dx], axis=1)
    centroid = np.asarray(obj.centroid, float)
    rel = np.asarray(obj.hull_vertices, float) - centroid
    along, across = rel @ dirs.T, rel @ sides.T  # (K, 4)
    widths = across.max(axis=0) - across.min(axis=0)
    rears = -along.min(axis=0)
    g = cfg.gripper
    base_h = float(obj.top_height) + cfg.push_palm_clearance  # finger bases (palm bottom) above the top
    if cfg.tip_clearance > 0:
        base_h = max(base_h, support + cfg.tip_clearance + g.finger_height)
    closing_h = base_h - g.finger_height + g.closing_point_to_tip
    ground = centroid - (centroid @ n + table.offset) * n
    points = ground + closing_h * n - (rears + cfg.pushing_distance)[:, None] * dirs  # (4, 3) closing points
    # push_rotation for all four at once: columns (-d, n x d, -n) wide, (n x d, d, -n) thin
    thin = widths < cfg.thin_object_width
    rots = np.empty((4, 3, 3))
    rots[:, :, 0] = np.where(thin[:, None], sides, -dirs)
    rots[:, :, 1] = np.where(thin[:, None], dirs, sides)
    rots[:, :, 2] = -n
    out = {}
    for k, name in enumerate(DIRECTIONS):
        is_thin = bool(thin[k])
        front = gripper.front_thin if is_thin else gripper.front_wide
        out[name] = PushGeometry(name, dirs[k], is_thin, float(widths[k]), _tool_pose(rots[k], points[k], obj.frame),
                                 float(rears[k]), front)
    return out


def push_geometry(
    obj: ObjectModel,
    direction: str,
    table: Plane,
    cfg: StateConfig,
    gripper: GripperModel,
    support: float = 0.0,
) -> PushGeometry:
    """Pushing direction, thin/wide choice and pushing pose of ``obj`` along ``direction``."""
    return all_push_geometries(obj, table, cfg, gripper, support)[direction]


def push_waypoints(geom: PushGeometry, length: float, table: Plane, cfg: StateConfig) -> list[tuple[str, Pose]]:
    """``[("pre_push",..), ("pushing",..), ("midway",..), ("end",..), ("post_push",..)]`` for ``length`` (m)."""
    start = geom.pushing_pose
    d = geom.vector
    if cfg.end_at_centroid:
        # Thesis literal: closing point at (object centroid + length * d), at the pushing height.
        travel = geom.rear_extent + cfg.pushing_distance + length
    else:
        # Close the gap to the object, then move it by `length`.
        travel = max(cfg.pushing_distance - geom.front_extent, 0.0) + length
    end_point = start.translation + travel * d
    up = cfg.lift_height * table.normal
    end = _tool_pose(start.rotation, end_point, start.frame)
    return [
        ("pre_push", _translated(start, up)),
        ("pushing", start),
        ("midway", _tool_pose(start.rotation, (start.translation + end_point) / 2.0, start.frame)),
        ("end", end),
        ("post_push", _translated(end, up)),
    ]


def push_action(
    obj: ObjectModel,
    geom: PushGeometry,
    length: float,
    cost: int,
    grasp: Pose,
    table: Plane,
    cfg: StateConfig,
) -> PushAction:
    """The :class:`PushAction`: waypoints, length, cost and the predicted grasp at the final place.

    ``grasp`` is the object's grasp pose where it is now; ``predicted_grasp`` holds the
    waypoints of its grasp (post-grasp, approach, grasp) translated by ``length`` plus
    ``cfg.predicted_overshoot`` along the push. The post-grasp is part of it: a push that leaves an object where the arm can close
    on it but not lift it (30 cm up at the far edge of the reach) strands the object there.
    """
    moved = _translated(grasp, (length + cfg.predicted_overshoot) * geom.vector)
    predicted = list(grasp_waypoints(moved, table, cfg))
    return PushAction(
        obj.name,
        push_waypoints(geom, length, table, cfg),
        direction=geom.direction,
        length=float(length),
        cost=int(cost),
        predicted_grasp=predicted,
    )


# --- the same, for every object at once -----------------------------------------------------
# State generation needs each object's approach axis, grasp pose and four pushing poses; one
# object's take ~40 small numpy calls. The forms below compute them for all objects in a few
# calls and give the single forms' values to the bit: elementwise steps are the same IEEE
# operations in any batch, a 3-vector dot is written out as the single form's 1-D dot computes
# it (x0 y0 + x1 y1 + x2 y2, no fused multiply-add), and matrix products and eigh run stacked,
# the same kernel per object. tests/test_state_geometry.py checks them against the single forms.


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot products of (..., 3) arrays, summed as numpy's 1-D dot of two 3-vectors does."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def approach_axes(objects: list[ObjectModel], normal: np.ndarray, cfg: StateConfig) -> np.ndarray:
    """(N, 3) :func:`approach_axis` of every object (unit, world): the same vectors."""
    n = _unit(np.asarray(normal, float))
    out = np.tile(-n, (len(objects), 1))
    if not cfg.approach_from_pca:
        return out
    rows = [i for i, o in enumerate(objects) if len(o.top_points) >= 3]
    if not rows:
        return out
    scatter = []
    for i in rows:  # sizes differ: one scatter matrix per object, then one stacked eigh
        pts = np.asarray(objects[i].top_points, float)
        centred = pts - pts.mean(axis=0)
        scatter.append(centred.T @ centred)
    evals, evecs = np.linalg.eigh(np.array(scatter))
    first = evecs[:, :, 0]
    third = first * np.where(dot3(first, n) >= 0.0, 1.0, -1.0)[:, None]  # sign: pointing up
    plane = ~(evals[:, 1] <= 1e-12 * np.maximum(evals[:, 2], 1e-300))  # not collinear
    upright = ~(dot3(third, n) < np.cos(cfg.max_approach_tilt))
    keep = plane & upright
    out[np.asarray(rows)[keep]] = -third[keep]
    return out


def grasp_poses(objects: list[ObjectModel], table: Plane, cfg: StateConfig, supports: list[float],
                approaches: np.ndarray) -> list[Pose]:
    """:func:`grasp_pose` of every object (tool in ``world``), given each one's support height (m)
    and approach axis ((N, 3), :func:`approach_axes`): the same poses."""
    if not objects:
        return []
    g = cfg.gripper
    z = np.asarray(approaches, float)
    d1 = np.array([np.asarray(o.directions[0], float) for o in objects])
    x = d1 - dot3(d1, z)[:, None] * z  # principal axis, orthogonal to the approach
    length = np.sqrt(dot3(x, x))
    x = x / length[:, None]
    y = np.stack([z[:, 1] * x[:, 2] - z[:, 2] * x[:, 1], z[:, 2] * x[:, 0] - z[:, 0] * x[:, 2],
                  z[:, 0] * x[:, 1] - z[:, 1] * x[:, 0]], axis=1)  # z x x: the closing direction
    top = np.array([np.asarray(o.top_centroid, float) for o in objects])
    depth = np.full(len(objects), cfg.closing_depth)
    if cfg.tip_clearance > 0:
        n = table.normal
        cos_tilt = -dot3(z, n)
        top_h = (dot3(top, n) + table.offset) - np.asarray(supports, float)
        depth = np.minimum(depth, (top_h - cfg.tip_clearance) / cos_tilt - g.closing_point_to_tip)
        depth = np.maximum(depth, -g.closing_point_to_tip)
    points = top + depth[:, None] * z
    rot = np.stack([x, y, z], axis=2)  # columns x, y, z
    out = []
    for i, obj in enumerate(objects):
        if length[i] < 1e-6:  # principal axis along the approach: the single form picks an axis
            out.append(grasp_pose(obj, table, cfg, supports[i], approaches[i]))
        else:
            out.append(_tool_pose(rot[i], points[i], obj.frame))
    return out


def push_geometries(objects: list[ObjectModel], table: Plane, cfg: StateConfig, gripper: GripperModel,
                    supports: list[float], hull_rows: np.ndarray | None = None) -> list[dict[str, PushGeometry]]:
    """:func:`all_push_geometries` of every object, given each one's support height (m): the same
    geometries. ``hull_rows``: the objects' hull vertices as (N, K, 3) rows (world, m; a hull
    shorter than K padded with copies of its own vertices), when the caller has them."""
    if not objects:
        return []
    n = table.normal
    dirs = np.array([np.asarray(o.directions, float) for o in objects])  # (N, 4, 3)
    dirs = dirs - (dirs @ n)[:, :, None] * n  # on the table plane (perception gives them so; guard drift)
    dirs /= np.sqrt((dirs * dirs).sum(axis=2, keepdims=True))  # np.linalg.norm's reduction
    dx, dy, dz = dirs[..., 0], dirs[..., 1], dirs[..., 2]
    sides = np.stack([n[1] * dz - n[2] * dy, n[2] * dx - n[0] * dz, n[0] * dy - n[1] * dx], axis=2)
    centroid = np.array([np.asarray(o.centroid, float) for o in objects])
    if hull_rows is None:
        verts = [np.asarray(o.hull_vertices, float) for o in objects]
        sizes = np.array([len(v) for v in verts])
        hull_rows = np.stack([v[np.minimum(np.arange(sizes.max()), len(v) - 1)] for v in verts])
    rel = hull_rows - centroid[:, None]
    along, across = rel @ dirs.transpose(0, 2, 1), rel @ sides.transpose(0, 2, 1)  # (N, K, 4)
    widths = across.max(axis=1) - across.min(axis=1)
    rears = -along.min(axis=1)
    g = cfg.gripper
    base_h = np.array([float(o.top_height) for o in objects]) + cfg.push_palm_clearance
    if cfg.tip_clearance > 0:
        base_h = np.maximum(base_h, np.asarray(supports, float) + cfg.tip_clearance + g.finger_height)
    closing_h = base_h - g.finger_height + g.closing_point_to_tip
    ground = centroid - (dot3(centroid, n) + table.offset)[:, None] * n
    points = ground[:, None] + closing_h[:, None, None] * n - (rears + cfg.pushing_distance)[:, :, None] * dirs
    thin = widths < cfg.thin_object_width
    rots = np.empty((len(objects), 4, 3, 3))
    rots[..., 0] = np.where(thin[..., None], sides, -dirs)
    rots[..., 1] = np.where(thin[..., None], dirs, sides)
    rots[..., 2] = -n
    out = []
    thin_l, widths_l, rears_l = thin.tolist(), widths.tolist(), rears.tolist()
    for i, obj in enumerate(objects):
        geoms = {}
        for k, name in enumerate(DIRECTIONS):
            is_thin = thin_l[i][k]
            geoms[name] = PushGeometry(name, dirs[i, k], is_thin, widths_l[i][k],
                                       _tool_pose(rots[i, k], points[i, k], obj.frame), rears_l[i][k],
                                       gripper.front_thin if is_thin else gripper.front_wide)
        out.append(geoms)
    return out


def push_actions(objects: list[ObjectModel], geoms: list[PushGeometry], lengths: list[float], costs: list[int],
                 grasps: list[Pose], table: Plane, cfg: StateConfig) -> list[PushAction]:
    """:func:`push_action` of every ``(objects[i], geoms[i], lengths[i] (m), costs[i], grasps[i])``:
    the same actions, every waypoint an elementwise step of the single form (so the same bits),
    made for all pushes in a few numpy calls."""
    if not geoms:
        return []
    start = np.array([g.pushing_pose.translation for g in geoms])
    vec = np.array([g.vector for g in geoms])
    if cfg.end_at_centroid:
        travel = [g.rear_extent + cfg.pushing_distance + length for g, length in zip(geoms, lengths)]
    else:
        travel = [max(cfg.pushing_distance - g.front_extent, 0.0) + length for g, length in zip(geoms, lengths)]
    end = start + np.array(travel)[:, None] * vec
    up = cfg.lift_height * table.normal
    pre, mid, post = start + up, (start + end) / 2.0, end + up
    grasp_t = np.array([g.translation for g in grasps])
    moved = grasp_t + np.array([length + cfg.predicted_overshoot for length in lengths])[:, None] * vec
    lifted = moved + cfg.lift_height * table.normal
    back = moved + -cfg.approach_distance * np.array([g.rotation[:, 2] for g in grasps])
    out = []
    for i, (obj, g, grasp) in enumerate(zip(objects, geoms, grasps)):
        s = g.pushing_pose
        rot, frame = s.rotation, s.frame
        waypoints = [("pre_push", fast_pose(rot, pre[i], frame, s.child)), ("pushing", s),
                     ("midway", _tool_pose(rot, mid[i], frame)), ("end", _tool_pose(rot, end[i], frame)),
                     ("post_push", fast_pose(rot, post[i], frame, TOOL))]
        predicted = [("post_grasp", fast_pose(grasp.rotation, lifted[i], grasp.frame, grasp.child)),
                     ("approach", fast_pose(grasp.rotation, back[i], grasp.frame, grasp.child)),
                     ("grasp", fast_pose(grasp.rotation, moved[i], grasp.frame, grasp.child))]
        out.append(PushAction(obj.name, waypoints, direction=g.direction, length=float(lengths[i]), cost=int(costs[i]),
                              predicted_grasp=predicted))
    return out


def grasp_waypoints_many(poses: list[Pose], table: Plane, cfg: StateConfig) -> list[list[tuple[str, Pose]]]:
    """:func:`grasp_waypoints` of every grasp pose: the same waypoints (elementwise steps), in a few calls."""
    if not poses:
        return []
    t = np.array([p.translation for p in poses])
    lifted = t + cfg.lift_height * table.normal
    back = t + -cfg.approach_distance * np.array([p.rotation[:, 2] for p in poses])
    return [[("post_grasp", fast_pose(p.rotation, lifted[i], p.frame, p.child)),
             ("approach", fast_pose(p.rotation, back[i], p.frame, p.child)), ("grasp", p)]
            for i, p in enumerate(poses)]
