"""The ground truth of ``on``: which scene object rests on which (scene specs, ``world`` frame, m).

``tests/test_state_on.py`` and ``tcf-bench bench=sensors`` compare state generation's
``(on top bottom)`` facts with it; the scene tests check the generated stacks with it.
"""

from __future__ import annotations

from pathlib import Path

from tcf.scenes.geometry import signed_distance_2d
from tcf.scenes.resolve import OVERLAP_TOL, SUPPORT_TOL, object_prism
from tcf.scenes.spec import SceneSpec


def resting_on(spec: SceneSpec, base_dir: str | Path | None = None, tol: float = SUPPORT_TOL) -> dict[str, list[str]]:
    """For each object, the names of the objects it rests on (empty: on the table). Ground truth of ``on``.

    An object rests on another when its bottom is within ``tol`` (m) of the other's top and
    their footprints overlap by more than ``OVERLAP_TOL`` (m). ``base_dir``: where relative
    mesh paths of the spec are looked up.
    """
    prisms = [object_prism(o, Path(base_dir) if base_dir else None) for o in spec.objects]
    result: dict[str, list[str]] = {}
    for k, (obj, fp) in enumerate(zip(spec.objects, prisms)):
        result[obj.name] = [
            spec.objects[j].name
            for j, other in enumerate(prisms)
            if j != k and abs(other.z_max - fp.z_min) <= tol and signed_distance_2d(fp, other) < -OVERLAP_TOL
        ]
    return result
