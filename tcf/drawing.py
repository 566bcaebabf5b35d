"""Pictures of a perceived scene: a top view of the object models (like thesis Fig. 4.32 / 6.11)
and the loop's camera view of an iteration.

:func:`draw_top_view` looks down the table normal; image right is the plane's first basis axis
(world x for a horizontal table), image up its second (world y). Scale is pixels per metre.
:func:`draw_iteration` draws on the camera picture (``iter_NN.png``).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from tcf.objects import DIRECTIONS, ObjectModel
from tcf.perception.geometry import plane_basis
from tcf.plane import Plane

if TYPE_CHECKING:
    from tcf.interfaces.sensor import Capture
    from tcf.interfaces.strategy import Decision

PALETTE = [(230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48), (145, 30, 180),
           (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212), (0, 128, 128), (170, 110, 40)]


def draw_top_view(
    objects: Sequence[ObjectModel],
    table: Plane,
    path: str | Path,
    table_outline: np.ndarray | None = None,
    px_per_m: float = 1500.0,
    arrow_length: float = 0.05,
    margin: float = 0.08,
) -> None:
    """Write a PNG of the objects' projected hulls, names and pushing directions dir1..dir4 (m)."""
    import cv2

    basis = plane_basis(table.normal)
    to2d = lambda pts: np.asarray(pts, float).reshape(-1, 3) @ basis.T  # noqa: E731
    clouds = [to2d(o.projected) for o in objects if len(o.projected)]
    # Frame the objects (the table outline is drawn clipped); a bare table shows the table.
    if clouds:
        extent = np.vstack(clouds)
    elif table_outline is not None and len(table_outline):
        extent = to2d(table_outline)
    else:
        extent = np.zeros((1, 2))
    lo, hi = extent.min(axis=0) - margin, extent.max(axis=0) + margin
    size = np.maximum(((hi - lo) * px_per_m).astype(int), 64)
    image = np.full((size[1], size[0], 3), 255, np.uint8)

    def px(p2: np.ndarray) -> np.ndarray:
        q = (np.atleast_2d(p2) - lo) * px_per_m
        return np.column_stack([q[:, 0], size[1] - q[:, 1]]).round().astype(np.int32)

    if table_outline is not None and len(table_outline) >= 3:
        cv2.polylines(image, [px(to2d(table_outline))], True, (180, 180, 180), 2)
    for i, obj in enumerate(objects):
        colour = PALETTE[i % len(PALETTE)][::-1]  # BGR
        pts = to2d(obj.projected)
        try:
            poly = pts[ConvexHull(pts).vertices]
        except (QhullError, ValueError):
            poly = pts
        cv2.fillPoly(image, [px(poly)], colour)
        cv2.polylines(image, [px(poly)], True, (40, 40, 40), 1)
        c2 = to2d(obj.centroid)[0]
        for k, d in enumerate(DIRECTIONS):
            tip = c2 + arrow_length * (obj.direction(d) @ basis.T)
            cv2.arrowedLine(image, tuple(px(c2)[0]), tuple(px(tip)[0]), (0, 0, 0), 1, tipLength=0.2)
            cv2.putText(image, d[-1], tuple(px(c2 + 1.2 * (tip - c2))[0] - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 0, 0), 1)
        cv2.putText(image, obj.name, tuple(px(c2)[0] + np.array([6, -6])), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 2)
    cv2.putText(image, "top view, 1 px = %.2f mm" % (1000.0 / px_per_m), (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (90, 90, 90), 1)
    cv2.imwrite(str(path), image)


def draw_iteration(path: str | Path, it: int, capture: Capture, perception: Any, decision: Decision | None) -> None:
    """Write ``path``: the camera RGB of ``capture``, the objects of ``perception`` (a
    :class:`tcf.perception.pipeline.PerceptionResult`) tinted by label, their names and dir1..dir4
    (5 cm arrows, world), and the decision's action: a push-shaped action's arrow from its
    ``pushing`` to its ``end`` waypoint, else a circle at its ``grasp`` waypoint."""
    import cv2

    img = cv2.cvtColor(np.ascontiguousarray(capture.rgb), cv2.COLOR_RGB2BGR)
    h, w = img.shape[:2]
    labels = np.asarray(perception.labels)
    if labels.size == h * w:  # organized cloud: one label per pixel
        tint_labels(img, labels.reshape(h, w))
    k_ = capture.intrinsics
    cam_T_world = capture.pose.inverse()

    def px(points: np.ndarray) -> np.ndarray:
        pc = cam_T_world.apply(np.atleast_2d(np.asarray(points, float)))
        z = np.maximum(pc[:, 2], 1e-6)
        return np.column_stack([k_.fx * pc[:, 0] / z + k_.cx, k_.fy * pc[:, 1] / z + k_.cy]).round().astype(int)

    for obj in perception.objects:
        c = np.asarray(obj.centroid, float)
        tips = px(np.array([c + 0.05 * obj.direction(d) for d in DIRECTIONS]))
        pc = tuple(px(c)[0])
        for d, tip in zip(DIRECTIONS, tips):
            cv2.arrowedLine(img, pc, tuple(tip), (255, 255, 255), 1, tipLength=0.25)
            cv2.putText(img, d[-1], tuple(tip + 2), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (255, 255, 255), 1)
        cv2.putText(img, obj.name, (pc[0] + 6, pc[1] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 3)
        cv2.putText(img, obj.name, (pc[0] + 6, pc[1] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1)
    text = f"iter {it:02d}: {len(perception.objects)} objects"
    if decision is not None:
        action = decision.action
        if action is not None:
            poses = dict(action.waypoints)
            if "pushing" in poses and "end" in poses:
                a, b = px(np.array([poses["pushing"].translation, poses["end"].translation]))
                cv2.arrowedLine(img, tuple(a), tuple(b), (0, 0, 255), 3, tipLength=0.25)
            elif "grasp" in poses:
                g = px(poses["grasp"].translation)[0]
                cv2.circle(img, tuple(g), 9, (0, 0, 255), 2)
            text += f", action {action.pddl}"
        else:
            text += f", no action ({decision.status})"
        text += f", {len(decision.backtracks)} backtracks"
    (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)
    cv2.rectangle(img, (0, 0), (min(tw + 16, w - 1), th + 14), (40, 40, 40), -1)
    cv2.putText(img, text, (8, th + 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    cv2.imwrite(str(path), img)


def tint_labels(img_bgr: np.ndarray, labels: np.ndarray) -> None:
    """Tint, in place, the pixels of (H, W, 3) BGR ``img_bgr`` whose (H, W) label is k >= 1 with PALETTE[k-1]."""
    tint = np.zeros_like(img_bgr)
    for k in range(1, int(labels.max(initial=0)) + 1):
        tint[labels == k] = PALETTE[(k - 1) % len(PALETTE)][::-1]
    mask = labels > 0
    img_bgr[mask] = (0.5 * img_bgr[mask] + 0.5 * tint[mask]).astype(np.uint8)


def draw_overlay(path: str | Path, rgb: np.ndarray, labels: np.ndarray, names: Sequence[str],
                 title: str = "") -> None:
    """Write ``path``: :func:`overlay_image` of the arguments."""
    import cv2

    cv2.imwrite(str(path), overlay_image(rgb, labels, names, title))


def overlay_image(rgb: np.ndarray, labels: np.ndarray, names: Sequence[str], title: str = "") -> np.ndarray:
    """(H, W, 3) uint8 BGR: the RGB image with each segment tinted and named, the table darkened, and a
    legend (name, colour, pixels). ``labels`` are (H*W,) or (H, W): 0 table, k >= 1 ``names[k-1]``, -1 none
    (the perception labels of an organized cloud, one per pixel)."""
    import cv2

    img = cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.uint8), cv2.COLOR_RGB2BGR)
    h, w = img.shape[:2]
    lab = np.asarray(labels).reshape(h, w)
    table = lab == 0
    img[table] = (0.6 * img[table]).astype(np.uint8)
    tint_labels(img, lab)
    font = cv2.FONT_HERSHEY_SIMPLEX
    rows = []
    for k, name in enumerate(names, start=1):
        vs, us = np.nonzero(lab == k)
        if not len(vs):
            continue
        k_at = int(np.argmin((us - np.median(us)) ** 2 + (vs - np.median(vs)) ** 2))  # on the segment itself
        at = (int(us[k_at]), int(vs[k_at]))
        cv2.putText(img, name, at, font, 0.5, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(img, name, at, font, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
        rows.append((name, PALETTE[(k - 1) % len(PALETTE)][::-1], len(vs)))
    lines = [title or f"{len(rows)} objects"] + [f"{n}  {c} px" for n, _, c in rows]
    width = max(cv2.getTextSize(t, font, 0.45, 1)[0][0] for t in lines) + 34
    height = 18 * len(lines) + 8
    cv2.rectangle(img, (0, 0), (min(width, w - 1), min(height, h - 1)), (40, 40, 40), -1)
    for i, text in enumerate(lines):
        y = 18 * i + 16
        if i:
            cv2.rectangle(img, (6, y - 10), (18, y + 1), rows[i - 1][1], -1)
        cv2.putText(img, text, (24 if i else 6, y), font, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
    return img
