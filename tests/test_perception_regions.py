"""Leaving out the segments over the robot's bin (tcf.perception.regions), before state generation (world, m)."""

from __future__ import annotations

import numpy as np

from tcf.perception.pipeline import PerceptionResult
from tcf.perception.regions import exclude_regions
from tcf.scenes.spec import ObjectSpec
from tcf.state.from_scene import object_models_from_specs, table_plane


def perception_of(xs: list[float]) -> PerceptionResult:
    """Boxes at x = ``xs`` (y = 0) as perceived objects o0.., with two points per object labelled."""
    specs = [ObjectSpec(name=f"b{k}", shape="box", size=[0.04, 0.04, 0.04], position=[x, 0.0, 0.02])
             for k, x in enumerate(xs)]
    objs = object_models_from_specs(specs, names=[f"o{k}" for k in range(len(xs))])
    labels = np.array([-1, 0, 0] + [k + 1 for k in range(len(xs)) for _ in range(2)], np.int32)
    return PerceptionResult(table_plane(0.0), None, labels, objs)  # type: ignore[arg-type]


def beyond(x0: float):  # noqa: ANN202
    """The region x > x0 (a stand-in for the bin's footprint)."""
    return lambda points: np.asarray(points, float)[..., 0] > x0


def test_objects_in_the_region_are_dropped_and_the_rest_relabelled_in_order():
    perception = perception_of([0.4, 0.9, 0.5, 0.95])
    kept_centroids = [perception.objects[k].centroid for k in (0, 2)]
    removed = exclude_regions(perception, beyond(0.8))
    assert [r["id"] for r in removed] == ["o1", "o3"]
    assert all(set(r) == {"id", "centroid", "points"} and r["centroid"][0] > 0.8 for r in removed)
    assert [o.name for o in perception.objects] == ["o0", "o1"]  # o2 is o1 now
    np.testing.assert_allclose([o.centroid for o in perception.objects], kept_centroids)
    # the old labels 1..4 -> 1, -1, 2, -1; table (0) and unassigned (-1) stay
    assert perception.labels.tolist() == [-1, 0, 0, 1, 1, -1, -1, 2, 2, -1, -1]
    assert "exclude_regions" in perception.timings


def test_nothing_in_the_region_changes_nothing():
    perception = perception_of([0.4, 0.5])
    names, labels = [o.name for o in perception.objects], perception.labels.copy()
    assert exclude_regions(perception, beyond(0.8)) == []
    assert [o.name for o in perception.objects] == names and np.array_equal(perception.labels, labels)
    empty = perception_of([])
    assert exclude_regions(empty, beyond(0.8)) == [] and empty.objects == []
