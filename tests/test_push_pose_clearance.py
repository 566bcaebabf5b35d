"""state.push_pose_clearance: a near miss of the closed gripper at the pushing pose blocks the push."""

from __future__ import annotations

from dataclasses import replace

import pytest

from tcf.registry import discover
from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

TABLE = table_plane()


@pytest.fixture(scope="module")
def checker():
    return discover().create("collision", {"name": "coal"})


def test_a_neighbour_within_the_clearance_blocks_and_beyond_it_only_costs(checker) -> None:
    # A box and a neighbour 8 cm behind it: the closed gripper's pushing pose (5 cm behind
    # the box) comes within a few millimetres of the neighbour.
    specs = [ObjectSpec(name="a", size=[0.05, 0.05, 0.05], position=[0.5, 0.0, 0.025]),
             ObjectSpec(name="b", size=[0.05, 0.05, 0.05], position=[0.5, -0.13, 0.025])]
    objs = object_models_from_specs(specs)
    thesis = generate_state(objs, TABLE, checker, replace(StateConfig(), push_pose_clearance=0.0))
    pushes = [(d, r) for (o, d), r in thesis.push_results.items() if o == "o0" and 0 < r.d_min < 0.02]
    assert pushes, "the scene must put the neighbour near one pushing pose"
    d, res = pushes[0]
    assert ("block_push", "o1", "o0", d) not in thesis.state.facts and res.cost > 1  # only costly
    above = generate_state(objs, TABLE, checker, replace(StateConfig(), push_pose_clearance=res.d_min + 0.002))
    assert ("block_push", "o1", "o0", d) in above.state.facts
    below = generate_state(objs, TABLE, checker, replace(StateConfig(), push_pose_clearance=max(res.d_min - 0.002, 0.0)))
    assert ("block_push", "o1", "o0", d) not in below.state.facts


def test_the_clearance_cannot_exceed_the_cost_distance() -> None:
    from tcf.errors import ConfigError

    with pytest.raises(ConfigError, match="push_pose_clearance"):
        StateConfig(push_pose_clearance=0.06)
