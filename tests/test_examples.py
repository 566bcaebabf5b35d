"""The Python API example runs as a user would run it and reports its results."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "python_api.py"
pytestmark = [pytest.mark.pybullet, pytest.mark.kinect]


def test_python_api_example(tmp_path):
    """``examples/python_api.py`` through ``import tcf``: perceive, plan, an episode, and the label maps."""
    out = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path)], capture_output=True, text=True, timeout=600,
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    # every perceived object lies in one of the figure's boxes, and every box is seen
    assert set(result["scene_names"].values()) == {"thesis_o0", "thesis_o1", "thesis_o2"}
    assert result["objects_perceived"] == len(result["scene_names"]) >= 3
    assert result["objects_without_colour_rule"] >= 3
    assert result["perceived_plan"]  # the perceived state is solvable
    assert result["cost"] == 6 and len(result["plan"]) == 5  # the thesis's own state: the text's plan
    assert result["episode_cleared"]
    assert (tmp_path / "episode" / "summary.json").is_file()
    labels = result["episode_labels"]
    assert sorted(labels) == ["obj0", "obj1", "obj2"]  # scene names -> per-iteration labels
    assert all(len(v) == len(next(iter(labels.values()))) for v in labels.values())
