"""Leaving out the segments that lie in regions known not to be the table (the robot's bin).

The robot knows where its bin is, as it knows the table. The default bin's rim is level with
the table top, so its rim points join the table plane and objects piled in the bin show up
as segments "on the table" (:func:`tcf.evaluation.places.in_bin_footprint`). The loop drops
them after perception and before state generation (:func:`tcf.pipeline.perceive_state`'s
``exclude``), so the symbolic state is generated once, for the objects on the table.
Frames: the cloud's (``world`` for a capture); units m.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from tcf.perception.pipeline import PerceptionResult

#: ``inside(points)``: (N,) bool, True for the (N, 3) points (m) in an excluded region.
Region = Callable[[np.ndarray], Any]


def exclude_regions(perception: PerceptionResult, inside: Region) -> list[dict[str, Any]]:
    """Remove from ``perception`` the objects whose centroid is ``inside``; the rest are relabelled ``o0..``.

    The per-point labels follow (the removed objects' points become -1, unassigned); the
    stage's seconds go to ``perception.timings["exclude_regions"]``. Returns one record per
    removed object for the trace: ``id`` (its name before), ``centroid`` (m, 4 decimals), ``points``.
    """
    t0 = time.perf_counter()
    objects = perception.objects
    drop = (np.asarray(inside(np.array([np.asarray(o.centroid, float) for o in objects])), bool).reshape(-1)
            if objects else np.zeros(0, bool))
    removed = [{"id": o.name, "centroid": [round(float(v), 4) for v in o.centroid], "points": int(len(o.points))}
               for o, out in zip(objects, drop) if out]
    if removed:
        keep = [o for o, out in zip(objects, drop) if not out]
        # Relabel o0..oK-1 in the old order; the per-point labels follow (dropped ones become -1).
        old_index = {o.name: k + 1 for k, o in enumerate(objects)}
        lut = np.full(len(objects) + 1, -1, np.int32)
        lut[0] = 0
        for k, o in enumerate(keep):
            lut[old_index[o.name]] = k + 1
        labels = np.asarray(perception.labels)
        perception.labels = np.where(labels > 0, lut[np.clip(labels, 0, None)], labels).astype(np.int32)
        perception.objects = [dataclasses.replace(o, name=f"o{k}") for k, o in enumerate(keep)]
    perception.timings["exclude_regions"] = time.perf_counter() - t0
    return removed
