"""Segmentation quality against ground truth: per-object best-match IoU, and a capture's object points.

:func:`object_ious` only compares labels (any segmenter, any points: a cloud's or an image's
pixels); :func:`tabletop_from_capture` takes the object points of a simulated capture
(``world``, m) by the renderer's ground truth, a stand-in for perception's prism extraction
when scoring segmenters alone. Used by ``tcf-bench bench=sensors`` and the tcf-segmenters
plugin's tests and benchmark. numpy only (no engine import).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tcf.cloud import PointCloud

#: Objects with fewer visible points are not scored.
MIN_VISIBLE_POINTS = 30


@dataclass
class ObjectScore:
    """The best segment of one ground-truth object.

    Attributes:
        object_id: the ground-truth label.
        points: how many of the evaluated points belong to the object.
        segment: the segment with the highest IoU with it (-1: none overlaps).
        iou: that IoU, |object & segment| / |object | segment| over the evaluated points.
    """

    object_id: int
    points: int
    segment: int
    iou: float


def object_ious(labels: np.ndarray, truth: np.ndarray, min_points: int = MIN_VISIBLE_POINTS) -> list[ObjectScore]:
    """Match every ground-truth object (``truth`` >= 0) with at least ``min_points`` points to its best segment.

    ``labels`` and ``truth`` are (N,) over the same points; ``labels`` -1 (unassigned) never
    matches; a segment may be the best match of several objects (an under-segmentation then
    costs each of them). The scores come in increasing ``object_id``.
    """
    labels = np.asarray(labels, dtype=np.int64)
    truth = np.asarray(truth, dtype=np.int64)
    gt_ids, gt_count = np.unique(truth[truth >= 0], return_counts=True)
    seg_ids, seg_count = np.unique(labels[labels >= 0], return_counts=True)
    both = (truth >= 0) & (labels >= 0)
    pairs, inter = np.unique(np.stack([truth[both], labels[both]], axis=1), axis=0, return_counts=True)
    scores = []
    for g, n in zip(gt_ids.tolist(), gt_count.tolist()):
        if n < min_points:
            continue
        rows = pairs[:, 0] == g
        if not rows.any():
            scores.append(ObjectScore(g, n, -1, 0.0))
            continue
        segs, it = pairs[rows, 1], inter[rows]
        union = n + seg_count[np.searchsorted(seg_ids, segs)] - it
        iou = it / union
        k = int(np.argmax(iou))
        scores.append(ObjectScore(g, n, int(segs[k]), float(iou[k])))
    return scores


@dataclass
class Tabletop:
    """Tabletop points of a simulated capture with their ground truth.

    Attributes:
        cloud: the finite points whose ground-truth body is an object (m, ``world``, with rgb).
        truth: (N,) int64 ground-truth object index per point (0..M-1, order of ``names``).
        names: object names (``obj0``...), ``names[truth[i]]`` is point i's object.
        pixels: (N,) flat pixel index of each point in the organized capture.
    """

    cloud: PointCloud
    truth: np.ndarray
    names: list[str]
    pixels: np.ndarray


def tabletop_from_capture(capture: object, exclude: tuple[str, ...] = ("table", "bin", "robot")) -> Tabletop:
    """The object points of a :class:`tcf.interfaces.sensor.Capture` by its renderer's ground truth.

    A stand-in for the perception pipeline's prism extraction when testing segmenters: the
    finite points whose pixel the noise-free render labels as a body other than ``exclude``.
    """
    cloud = capture.cloud  # type: ignore[attr-defined]
    truth = capture.truth  # type: ignore[attr-defined]
    seg = np.asarray(truth.segmentation).reshape(-1)
    names = sorted(n for n in set(truth.body_names.values()) if n not in exclude)
    index = {n: k for k, n in enumerate(names)}
    lut = {body: index.get(n, -1) for body, n in truth.body_names.items()}
    body_ids = np.array(sorted(lut), dtype=np.int64)
    obj = np.full(len(seg), -1, dtype=np.int64)
    known = np.isin(seg, body_ids)
    obj[known] = np.array([lut[b] for b in body_ids])[np.searchsorted(body_ids, seg[known])]
    keep = np.nonzero(cloud.finite_mask() & (obj >= 0))[0]
    return Tabletop(cloud.select(keep), obj[keep], names, keep)
