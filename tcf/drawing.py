"""Pictures of a perceived scene: a top view of the object models (like thesis Fig. 4.32 / 6.11)
and the loop's camera view of an iteration.

:func:`draw_top_view` looks down the table normal; image right is the plane's first basis axis
(world x for a horizontal table), image up its second (world y). Scale is pixels per metre.
:func:`draw_iteration` draws on the camera picture (``iter_NN.png``): cropped to the table,
the segments outlined in their colours over the real ones, labels that do not overlap.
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
    """Write ``path`` (PNG): :func:`iteration_image` of the arguments."""
    import cv2

    cv2.imwrite(str(path), iteration_image(it, capture, perception, decision))


def iteration_image(it: int, capture: Capture, perception: Any, decision: Decision | None,
                    min_width: int = 640, margin_px: int = 12) -> np.ndarray:
    """(H, W, 3) uint8 BGR picture of iteration ``it`` (``iter_NN.png``).

    The camera RGB of ``capture`` in its real colours, cropped to the perceived table (the
    objects perception found and the action's marks, with room around them; the bare table when
    there is no object) and scaled up to at least ``min_width`` pixels (4x at most); every object of ``perception`` (a
    :class:`tcf.perception.pipeline.PerceptionResult` of an organized cloud: one label per
    pixel) outlined in its palette colour and named in a box of that colour beside it, placed
    so that no box covers a segment or another box (a leader line to the object); the decision's
    action drawn: a push-shaped action's arrow from its ``pushing`` to its ``end`` waypoint
    (world, projected with the capture's intrinsics and pose), a grasp's ring and cross at its
    ``grasp`` waypoint. A banner above the picture says the iteration, the objects, the action
    (or why none) and the backtracks.
    """
    import cv2

    img = cv2.cvtColor(np.ascontiguousarray(capture.rgb), cv2.COLOR_RGB2BGR)
    h, w = img.shape[:2]
    labels = np.asarray(perception.labels)
    lab = labels.reshape(h, w) if labels.size == h * w else None
    k_ = capture.intrinsics
    cam_T_world = capture.pose.inverse()

    def project(points: np.ndarray) -> np.ndarray:  # world (m) -> full-image pixels (float)
        pc = cam_T_world.apply(np.atleast_2d(np.asarray(points, float)))
        z = np.maximum(pc[:, 2], 1e-6)
        return np.column_stack([k_.fx * pc[:, 0] / z + k_.cx, k_.fy * pc[:, 1] / z + k_.cy])

    action = decision.action if decision is not None else None
    poses = dict(action.waypoints) if action is not None else {}
    marks = [poses[k].translation for k in ("pushing", "end", "grasp") if k in poses]
    # The crop: the objects and the action's marks on the table (the whole table when it is bare),
    # with room around them for the labels.
    if lab is not None and (lab > 0).any():
        vs, us = np.nonzero(lab > 0)
    elif lab is not None and (lab == 0).any():
        vs, us = np.nonzero(lab == 0)
    else:
        vs, us = np.array([0, h - 1]), np.array([0, w - 1])
    box = [us.min(), vs.min(), us.max(), vs.max()]
    if marks:
        m = project(np.array(marks))
        box = [min(box[0], m[:, 0].min()), min(box[1], m[:, 1].min()), max(box[2], m[:, 0].max()), max(box[3], m[:, 1].max())]
    pad = margin_px + 0.35 * max(box[2] - box[0], box[3] - box[1], 40)
    x0 = int(np.clip(np.floor(box[0] - pad), 0, w - 1))
    y0 = int(np.clip(np.floor(box[1] - pad), 0, h - 1))
    x1 = int(np.clip(np.ceil(box[2] + pad) + 1, x0 + 1, w))
    y1 = int(np.clip(np.ceil(box[3] + pad) + 1, y0 + 1, h))
    s = float(np.clip(min_width / (x1 - x0), 1.0, 4.0))
    out = cv2.resize(img[y0:y1, x0:x1], (int(round((x1 - x0) * s)), int(round((y1 - y0) * s))),
                     interpolation=cv2.INTER_CUBIC if s > 1 else cv2.INTER_AREA)
    oh, ow = out.shape[:2]

    def px(points: np.ndarray) -> np.ndarray:  # world (m) -> picture pixels (int)
        q = (project(points) - [x0 - 0.5, y0 - 0.5]) * s - 0.5
        return q.round().astype(int)

    font = cv2.FONT_HERSHEY_SIMPLEX
    anchors: list[tuple[str, tuple[int, int], tuple[int, int, int]]] = []
    boxes: list[tuple[int, int, int, int]] = []  # each segment's bounding box in the picture
    by_name = {o.name: o for o in perception.objects}
    for k in range(1, int(lab.max(initial=0)) + 1 if lab is not None else 1):
        name = f"o{k - 1}"
        if name not in by_name:
            continue
        colour = PALETTE[(k - 1) % len(PALETTE)][::-1]
        mask = (lab[y0:y1, x0:x1] == k).astype(np.uint8)
        if not mask.any():
            continue
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        scaled = [((c.astype(float) + 0.5) * s - 0.5).round().astype(np.int32) for c in contours]
        cv2.polylines(out, scaled, True, (255, 255, 255), 4, cv2.LINE_AA)
        cv2.polylines(out, scaled, True, colour, 2, cv2.LINE_AA)
        vs, us = np.nonzero(mask)
        at = int(np.argmin((us - np.median(us)) ** 2 + (vs - np.median(vs)) ** 2))  # on the segment itself
        anchors.append((name, (int((us[at] + 0.5) * s), int((vs[at] + 0.5) * s)), colour))
        boxes.append((int(us.min() * s), int(vs.min() * s), int((us.max() + 1) * s), int((vs.max() + 1) * s)))
    if lab is None:  # an unorganized cloud: no segments on the picture, the names at the centroids
        for k, obj in enumerate(perception.objects):
            c = tuple(px(obj.centroid)[0])
            anchors.append((obj.name, c, PALETTE[k % len(PALETTE)][::-1]))
            boxes.append((c[0] - 4, c[1] - 4, c[0] + 4, c[1] + 4))

    if action is not None:
        if "pushing" in poses and "end" in poses:
            a, b = px(np.array([poses["pushing"].translation, poses["end"].translation]))
            cv2.arrowedLine(out, tuple(a), tuple(b), (255, 255, 255), 7, cv2.LINE_AA, tipLength=0.25)
            cv2.arrowedLine(out, tuple(a), tuple(b), (0, 0, 230), 3, cv2.LINE_AA, tipLength=0.25)
        elif "grasp" in poses:
            g = tuple(px(poses["grasp"].translation)[0])
            r = max(int(7 * s), 9)
            cv2.circle(out, g, r, (255, 255, 255), 5, cv2.LINE_AA)
            cv2.circle(out, g, r, (0, 0, 230), 2, cv2.LINE_AA)
            cv2.drawMarker(out, g, (0, 0, 230), cv2.MARKER_CROSS, r, 2)
    _place_labels(out, anchors, boxes, font)

    text = f"iter {it:02d}: {len(perception.objects)} objects"
    if decision is not None:
        text += f", action {action.pddl}" if action is not None else f", no action ({decision.status})"
        text += f", {len(decision.backtracks)} backtracks"
    return _with_banner(out, text, font)


def _place_labels(img: np.ndarray, anchors: Sequence[tuple[str, tuple[int, int], tuple[int, int, int]]],
                  segments: Sequence[tuple[int, int, int, int]], font: int,
                  scale: float = 0.55) -> list[tuple[int, int, int, int]]:
    """Draw each (name, anchor pixel, BGR colour) as a box of its colour beside its segment, in place;
    returns the boxes (x0, y0, x1, y1 pixels).

    ``segments`` are the segments' bounding boxes (x0, y0, x1, y1 pixels). Greedy: for each
    label, the first candidate position (just above its segment, right, below, left, then
    further out) whose box lies inside the image and covers no segment and no box placed
    before; a leader line joins the box to the anchor (a pixel of the segment).
    """
    import cv2

    h, w = img.shape[:2]
    placed: list[tuple[int, int, int, int]] = []

    def free(rect: tuple[int, int, int, int], others: Sequence[tuple[int, int, int, int]]) -> bool:
        return all(rect[2] <= p[0] or rect[0] >= p[2] or rect[3] <= p[1] or rect[1] >= p[3] for p in others)

    for k, (name, (ax, ay), colour) in enumerate(anchors):
        (tw, th), base = cv2.getTextSize(name, font, scale, 1)
        bw, bh = tw + 8, th + base + 6
        sx0, sy0, sx1, sy1 = segments[k]
        cx, cy = (sx0 + sx1) // 2, (sy0 + sy1) // 2
        choice = None
        for gap in (4, 4 + bh, 4 + 2 * bh, 4 + 4 * bh):
            for x, y in ((cx - bw // 2, sy0 - gap - bh), (sx1 + gap, cy - bh // 2), (cx - bw // 2, sy1 + gap),
                         (sx0 - gap - bw, cy - bh // 2), (sx1 + gap, sy0 - gap - bh), (sx0 - gap - bw, sy0 - gap - bh),
                         (sx1 + gap, sy1 + gap), (sx0 - gap - bw, sy1 + gap)):
                rect = (int(x), int(y), int(x) + bw, int(y) + bh)
                if rect[0] < 0 or rect[1] < 0 or rect[2] > w or rect[3] > h:
                    continue
                if free(rect, placed) and free(rect, segments):
                    choice = rect
                    break
            if choice is not None:
                break
        if choice is None:  # crowded: beside the segment, over whatever is there
            x = int(np.clip(sx1 + 4, 0, max(w - bw, 0)))
            y = int(np.clip(cy - bh // 2, 0, max(h - bh, 0)))
            choice = (x, y, x + bw, y + bh)
        placed.append(choice)
        bx = int(np.clip(ax, choice[0], choice[2] - 1))
        by = int(np.clip(ay, choice[1], choice[3] - 1))
        cv2.line(img, (ax, ay), (bx, by), (255, 255, 255), 3, cv2.LINE_AA)
        cv2.line(img, (ax, ay), (bx, by), colour, 1, cv2.LINE_AA)
        cv2.circle(img, (ax, ay), 3, colour, -1, cv2.LINE_AA)
        cv2.rectangle(img, choice[:2], (choice[2] - 1, choice[3] - 1), colour, -1)
        cv2.rectangle(img, choice[:2], (choice[2] - 1, choice[3] - 1), (30, 30, 30), 1)
        ink = (0, 0, 0) if 0.114 * colour[0] + 0.587 * colour[1] + 0.299 * colour[2] > 140 else (255, 255, 255)
        cv2.putText(img, name, (choice[0] + 4, choice[3] - base - 3), font, scale, ink, 1, cv2.LINE_AA)
    return placed


def _with_banner(img: np.ndarray, text: str, font: int, scale: float = 0.5) -> np.ndarray:
    """``img`` below a dark banner holding ``text``, wrapped at the image's width."""
    import cv2

    h, w = img.shape[:2]
    lines, line = [], ""
    for word in text.split(" "):
        trial = f"{line} {word}".strip()
        if line and cv2.getTextSize(trial, font, scale, 1)[0][0] > w - 16:
            lines.append(line)
            line = word
        else:
            line = trial
    lines.append(line)
    step = cv2.getTextSize("Ag", font, scale, 1)[0][1] + 10
    banner = np.full((step * len(lines) + 8, w, 3), 40, np.uint8)
    for i, t in enumerate(lines):
        cv2.putText(banner, t, (8, step * (i + 1)), font, scale, (255, 255, 255), 1, cv2.LINE_AA)
    return np.vstack([banner, img])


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
