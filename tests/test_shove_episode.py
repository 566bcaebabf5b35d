"""The shove last resort in an episode: a packed grid that deadlocks every push and grasp."""

from __future__ import annotations

import json

import pytest


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_a_deadlocked_packed_grid_is_opened_by_shoving_a_row(tcf_cli, tmp_path) -> None:
    # Seed 24's 7 packed blocks: every grasp blocked by a touching neighbour, every push either
    # needs the gripper inside the grid or runs into a neighbour. Only pushes that shove their
    # neighbours along are left (before they were allowed, the episode stopped here).
    run = tmp_path / "run"
    out = tcf_cli("tcf", "scene=packed", "scene.num_objects=7", "scene.seed=24", "seed=24", "loop.max_iterations=1",
                  "loop.images=false", "output.images=false", "output.cloud=false", "output.animation=false",
                  f"hydra.run.dir={run}", timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    first = json.loads((run / "trace.json").read_text())["iterations"][0]
    assert first["shove_fallback"]["first_decision"]["status"] == "no_plan"  # the strict decision, superseded
    assert first["action"].startswith("(push ")
    outcome = first["outcome"]
    assert outcome["others_moved"], outcome  # the push moved neighbours along
    assert not outcome["lost"]  # and put none of them off the table
