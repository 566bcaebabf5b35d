"""Object modelling (thesis Sec. 4.4.1 "Objects Modeling", Sec. 5.1-5.2).

A segment is mostly the surface the sensor sees (the top). Its model:

- the top surface: the largest plane of the segment whose normal is within
  ``top_max_angle_deg`` of the table normal (seeded RANSAC,
  :func:`tcf.perception.geometry.ransac_plane`); all points when there is none or
  refinement is off;
- the projections of the points onto the table (Sec. 4.4.1 "Projection onto a plane");
- the convex collision model: the 3D convex hull of the points plus their projections, so the
  hidden sides reach the table (Fig. 4.29);
- the centroid of points plus projections (Fig. 5.1) and the top surface's centroid (the
  grasp reference, Sec. 5.2);
- pushing directions (Sec. 5.1): the first two principal axes (PCA) of the top surface,
  projected onto the table, or (``directions_from_outline``, tcf's rule) the sides of the top's
  minimum-area rectangle on the table, longer first: a square's principal axes are arbitrary. dir1 = first projected axis, dir2 = -dir1, dir3 = second projected
  axis made orthogonal to dir1 with the sign of ``n x dir1``, dir4 = -dir3. An axis within
  45 deg of the table normal (the height of a tall object whose top was not found) is skipped.

  dir1's sign is a convention (an eigenvector has none): of the table basis' axes ``u, v``
  (:func:`tcf.perception.geometry.plane_basis`; in ``world`` +x, away from the robot base,
  and +y), dir1 points along the positive side of the one it is closer to. The same cloud
  gives the same dir1 on every run, and axis-aligned objects (the common case in built
  scenes) are far from the flip; only an object whose long axis is within noise of a
  diagonal (45 deg between u and v, or between v and -u) can see dir1 and dir2 swap between
  captures. No sign rule avoids a flip somewhere: a line has no continuous choice of arrow.
- ``box_dims``: extents of points plus projections along dir1, dir3 and the normal;
  ``top_height``: the highest point above the table.

Every array is in the plane's frame (``world`` for a sensor's cloud), metres.
"""

from __future__ import annotations

import logging

import numpy as np

from tcf.objects import ObjectModel
from tcf.perception.config import PerceptionConfig
from tcf.perception.geometry import (
    column_max,
    column_min,
    convex_hull_3d,
    fit_plane_lsq,
    plane_basis,
    principal_axes,
    ransac_plane,
)
from tcf.plane import Plane

log = logging.getLogger("tcf.perception")

_DEGENERATE = 1e-6  # a projected axis shorter than this has no direction on the table
_TOP_REFITS = 3  # least-squares refits of the top plane (converges in 1-2)
_STEEP_AXIS_COS = np.cos(np.radians(45.0))


def top_surface_mask(
    points: np.ndarray, plane: Plane, cfg: PerceptionConfig | None = None, seed: int = 0
) -> tuple[np.ndarray, np.ndarray | None]:
    """(N,) bool: the segment's top surface, and its plane coefficients (None when not found).

    Planes are taken largest first (RANSAC, then its inliers are removed), at most
    ``top_max_planes``; the first whose normal is within ``top_max_angle_deg`` of the table
    normal and that holds ``top_min_points`` and ``top_min_fraction`` of the points wins,
    after least-squares refits on its inliers. Otherwise every point is the "top" (a rounded
    object, a segment seen edge-on).
    """
    cfg = cfg or PerceptionConfig()
    n = len(points)
    everything = np.ones(n, dtype=bool)
    need = max(cfg.top_min_points, int(np.ceil(cfg.top_min_fraction * n)), 3)
    if not cfg.refine_top or n < need:
        return everything, None
    cos_max = np.cos(np.radians(cfg.top_max_angle_deg))
    remaining = np.arange(n)
    for _ in range(cfg.top_max_planes):
        if len(remaining) < need:
            break
        coeffs, inl = ransac_plane(
            points[remaining], cfg.top_plane_threshold, cfg.top_ransac_iterations, cfg.ransac_points, seed
        )
        if inl.sum() < need:
            break
        if abs(coeffs[:3] @ plane.normal) >= cos_max:
            # Inliers over *all* points: the rejected side planes took the top's edge rows with
            # them. RANSAC maximises the count, so it likes a plane tilted to catch a wedge of a
            # side face along with the top (2.4 deg on a 12 x 6 cm box), and a one-sided wedge
            # turns the principal axes: least-squares refits on the inliers pull it back.
            mask = np.zeros(n, dtype=bool)
            mask[remaining[inl]] = True
            for _ in range(_TOP_REFITS):
                refit = fit_plane_lsq(points[mask])
                refit_mask = np.abs(points @ refit[:3] + refit[3]) <= cfg.top_plane_threshold
                if refit_mask.sum() < need or abs(refit[:3] @ plane.normal) < cos_max:
                    break
                coeffs, mask = refit, refit_mask
            return mask, coeffs if coeffs[:3] @ plane.normal > 0 else -coeffs
        remaining = remaining[~inl]
    return everything, None


def _on_table(axis: np.ndarray, normal: np.ndarray) -> np.ndarray | None:
    """The axis projected onto the plane with ``normal``, unit length; None if degenerate."""
    a = axis - (axis @ normal) * normal
    length = np.linalg.norm(a)
    return a / length if length > _DEGENERATE else None


def outline_axes(top_points: np.ndarray, plane: Plane) -> list[np.ndarray] | None:
    """The sides of the minimum-area rectangle of ``top_points`` projected on the table, longer first
    (unit (3,) vectors in the plane's frame), by OpenCV's rotating calipers; None for fewer than 3 points."""
    import cv2

    n = plane.normal
    u, v = plane_basis(n)
    pts = np.asarray(top_points, float).reshape(-1, 3)
    if len(pts) < 3:
        return None
    uv = np.column_stack([pts @ u, pts @ v]).astype(np.float32)
    (_, _), (w, h), angle = cv2.minAreaRect(uv)
    a = np.radians(angle)
    side_w = np.cos(a) * u + np.sin(a) * v  # the side of length w
    side_h = -np.sin(a) * u + np.cos(a) * v
    return [side_w, side_h] if w >= h else [side_h, side_w]


def pushing_directions(top_points: np.ndarray, plane: Plane, outline: bool = False) -> np.ndarray:
    """(4, 3) unit dir1..dir4 on the table from the PCA of ``top_points`` (module docstring), or with
    ``outline`` from the sides of their minimum-area rectangle (``perception.directions_from_outline``)."""
    n = plane.normal
    u, v = plane_basis(n)
    projected = outline_axes(top_points, plane) if outline else None
    if projected is None:
        _, axes = principal_axes(top_points)
        # An axis within 45 deg of the normal is a height, not a direction on the table (a tall
        # object whose top was not found); of three orthogonal axes at most one is that steep.
        flat = [ax for ax in axes if abs(ax @ n) < _STEEP_AXIS_COS]
        projected = [a for a in (_on_table(ax, n) for ax in flat) if a is not None]
    dir1 = projected[0] if projected else u  # unreachable: two of three orthogonal axes are flat
    along_u, along_v = dir1 @ u, dir1 @ v
    if (along_u if abs(along_u) >= abs(along_v) else along_v) < 0:
        dir1 = -dir1
    side = np.cross(n, dir1)
    dir3 = None
    if len(projected) > 1:
        second = projected[1] - (projected[1] @ dir1) * dir1
        if np.linalg.norm(second) > _DEGENERATE:
            dir3 = second / np.linalg.norm(second)
    if dir3 is None:
        dir3 = side
    if dir3 @ side < 0:
        dir3 = -dir3
    return np.stack([dir1, -dir1, dir3, -dir3])


def model_object(
    points: np.ndarray, plane: Plane, name: str, cfg: PerceptionConfig | None = None, seed: int = 0
) -> ObjectModel:
    """The :class:`ObjectModel` of one segment.

    Args:
        points: (N, 3) the segment's finite points (m, ``plane.frame``), N >= 3.
        plane: the table, normal pointing up (as :func:`extract_tabletop` returns it).
        name: the object's name (``o0``, ``o1``, ...).
        cfg: parameters (``refine_top`` and the ``top_*`` values).
        seed: seed of the top-surface RANSAC.
    """
    cfg = cfg or PerceptionConfig()
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(pts) < 3 or not np.isfinite(pts).all():
        raise ValueError(f"object {name}: need at least 3 finite points, got {len(pts)} rows")
    normal = plane.normal
    top_mask, top_plane = top_surface_mask(pts, plane, cfg, seed)
    top = pts[top_mask]
    projected = plane.project(pts)
    solid = np.vstack([pts, projected])  # the seen surface plus its shadow on the table
    hull_vertices, hull_triangles = convex_hull_3d(solid, triangles=True)  # state generation reuses the triangles
    directions = pushing_directions(top, plane, cfg.directions_from_outline)
    along = solid @ np.stack([directions[0], directions[2], normal]).T
    box_dims = column_max(along) - column_min(along)  # per column: axis-0 reductions of tall arrays are slow
    heights = plane.signed_distance(pts)
    return ObjectModel(
        name=name,
        points=pts,
        top_points=top,
        projected=projected,
        hull_vertices=hull_vertices,
        centroid=solid.mean(axis=0),
        top_centroid=top.mean(axis=0),
        directions=directions,
        normal=normal.copy(),
        box_dims=box_dims,
        top_height=float(max(heights.max(), 0.0)),
        frame=plane.frame,
        extra={
            "top_refined": top_plane is not None,
            "top_plane": None if top_plane is None else [float(c) for c in top_plane],
        },
        hull_triangles=hull_triangles,
    )


def model_objects(
    points: np.ndarray,
    labels: np.ndarray,
    plane: Plane,
    cfg: PerceptionConfig | None = None,
    seed: int = 0,
) -> list[ObjectModel]:
    """Model every segment with at least ``min_object_points`` points.

    Segments are taken in ascending segment id (the segmenter is deterministic, so is the
    order) and named ``o0``, ``o1``, ... in that order, skipping the dropped ones; -1 is
    "unassigned". Each model's ``extra["segment"]`` is its segment id.

    Args:
        points: (N, 3) finite points (m, ``plane.frame``).
        labels: (N,) integer segment ids, -1 unassigned.
        plane: the table plane, normal up.
    """
    cfg = cfg or PerceptionConfig()
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    ids = np.asarray(labels).reshape(-1)
    if len(ids) != len(pts):
        raise ValueError(f"{len(ids)} labels for {len(pts)} points")
    segments, counts = np.unique(ids[ids >= 0], return_counts=True)
    order = np.argsort(ids, kind="stable")  # one sort instead of one mask per segment
    starts = np.searchsorted(ids[order], segments)
    models: list[ObjectModel] = []
    for seg, start, count in zip(segments, starts, counts):
        if count < max(cfg.min_object_points, 4):
            log.debug("segment %d dropped: %d points < min_object_points %d", seg, count, cfg.min_object_points)
            continue
        rows = order[start : start + count]
        model = model_object(pts[rows], plane, f"o{len(models)}", cfg, seed)
        model.extra["segment"] = int(seg)
        models.append(model)
    return models
