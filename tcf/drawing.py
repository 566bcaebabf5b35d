"""Pictures of a perceived scene: a top view of the object models (like thesis Fig. 4.32 / 6.11).

The view looks down the table normal; image right is the plane's first basis axis (world x
for a horizontal table), image up its second (world y). Scale is pixels per metre.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from tcf.objects import DIRECTIONS, ObjectModel
from tcf.perception.geometry import plane_basis
from tcf.plane import Plane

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
