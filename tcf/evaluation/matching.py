"""Which scene object a perceived object is, by ground truth (``world`` frame, m).

Perception labels objects ``o0..oN`` afresh every iteration and knows nothing of the scene's
names; the executor names an action's target with :func:`match_object` to judge its outcome, and
:func:`label_map` names every perceived object (``summary.json``'s ``labels``, the trace's ``scene_names``).
"""

from __future__ import annotations

from typing import Any, Iterable

import numpy as np

from tcf.evaluation.places import on_table
from tcf.interfaces.robot import RobotBackend
from tcf.scenes.resolve import object_extent


def match_object(robot: RobotBackend, point: np.ndarray) -> str | None:
    """The scene object on the table that contains ``point`` (m, world), else the nearest within 15 cm.

    ``point`` should lie inside the object, e.g. 1 cm below its perceived top-surface
    centroid: containment (in the object's bounding box, ``object_extent``: a mesh's scaled
    extents, not its scale factors, at its true pose) tells a
    stacked object from the one under it, which centre distances cannot.
    """
    point = np.asarray(point, float)
    specs = {o.name: o for o in robot.scene.objects}  # type: ignore[union-attr]
    best, best_score = None, float("inf")
    for name, pose in robot.object_poses().items():
        if not on_table(robot, pose.translation) or name not in specs:
            continue
        local = np.abs(pose.inverse().apply(point[None])[0])
        half = object_extent(specs[name]) / 2.0
        # 0 inside the box, else the distance outside it (m).
        score = float(np.linalg.norm(np.maximum(local - half, 0.0)))
        if score < best_score:
            best, best_score = name, score
    return best if best_score < 0.15 else None


def label_map(robot: RobotBackend, objects: Iterable[Any]) -> dict[str, str | None]:
    """Perceived label -> the scene object it lies in (ground truth), None where none; ``{}`` without a scene.

    ``objects``: the perceived models (``name``, ``top_centroid`` and the table ``normal``, m,
    world); each is matched by the point 1 cm below its top-surface centroid
    (:func:`match_object`), as the executor names an action's target. Two labels with one
    scene name: perception cut that object in two; a scene object no label names: unseen.
    """
    if getattr(robot, "scene", None) is None:
        return {}
    return {o.name: match_object(robot, np.asarray(o.top_centroid, float) - 0.01 * np.asarray(o.normal, float))
            for o in objects}
