"""A short table-clearing episode through the `tcf` command with robot=sapien (perception on SAPIEN pictures)."""

from __future__ import annotations

import json

import pytest

pytestmark = [pytest.mark.sapien, pytest.mark.slow, pytest.mark.render, pytest.mark.kinect]

# Two boxes apart from each other on the thesis table: each one is grasped into the bin.
TWO_BOXES = """\
name: sapien_two_boxes
generator: fixed
objects:
  - name: red_box
    shape: box
    size: [0.05, 0.05, 0.06]
    position: [0.50, -0.12, 0.03]
    color: [0.85, 0.15, 0.15, 1.0]
    mass: 0.1
  - name: green_box
    shape: box
    size: [0.08, 0.045, 0.05]
    position: [0.58, 0.12, 0.025]
    rpy: [0.0, 0.0, 0.5]
    color: [0.15, 0.7, 0.2, 1.0]
    mass: 0.15
"""


def test_two_object_episode_clears_the_table(tmp_path, tcf_cli) -> None:
    scene = tmp_path / "two_boxes.yaml"
    scene.write_text(TWO_BOXES)
    run_dir = tmp_path / "run"
    # Run from a folder holding a default/ folder (a sweep named "default", say): SAPIEN looks its
    # "default" shaders up in the working directory first, and every picture failed there.
    (tmp_path / "default").mkdir()
    out = tcf_cli("tcf", "robot=sapien", f"scene.file={scene}", "planner=native", "loop.max_iterations=6",
                  f"hydra.run.dir={run_dir}", cwd=tmp_path, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.result["robot"] == "sapien"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["cleared"] is True, summary
    assert summary["objects_removed"] == 2 and not summary["objects_left"], summary
    assert (run_dir / "rgb.png").is_file() and (run_dir / "trace.json").is_file()
