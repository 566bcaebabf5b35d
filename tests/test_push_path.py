"""The closed gripper's whole path blocks a push: from the pushing pose to the object and on
along the push (``state.push_approach_step``). The palm, 12 cm wide just above the pushed
object's top, sweeps past taller neighbours beside it; in clutter such a neighbour was shoved,
toppled and rolled off the table. World frame, m."""

from __future__ import annotations

import pytest

from tcf.scenes.spec import ObjectSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

pytestmark = pytest.mark.coal


def facts_beside(height: float, cfg: StateConfig) -> set[tuple[str, ...]]:
    """A 5 cm high box pushed along +x (dir1) with a box of ``height`` beside it, 3 cm to the side of its path."""
    from tcf.registry import discover

    specs = [ObjectSpec("a", "box", [0.08, 0.06, 0.05], [0.55, 0.0, 0.025]),
             ObjectSpec("b", "box", [0.04, 0.04, height], [0.61, 0.06, height / 2])]
    objs = object_models_from_specs(specs, 0.0, 40_000.0, names=["o0", "o1"])
    assert objs[0].directions[0][0] > 0.99  # dir1 is +x
    return generate_state(objs, table_plane(0.0), discover().create("collision", {"name": "coal"}), cfg).state.facts


def test_a_taller_neighbour_beside_the_path_blocks_the_push() -> None:
    assert ("block_push", "o1", "o0", "dir1") in facts_beside(0.10, StateConfig())
    # Alg. 4 moves the object alone, which passes the neighbour by 3 cm; the thesis's rules see no block.
    assert ("block_push", "o1", "o0", "dir1") not in facts_beside(0.10, StateConfig(push_approach_step=0.0))


def test_a_neighbour_lower_than_the_palm_does_not() -> None:
    assert ("block_push", "o1", "o0", "dir1") not in facts_beside(0.03, StateConfig())
