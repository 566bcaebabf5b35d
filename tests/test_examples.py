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
    out = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["objects_perceived"] >= 3
    assert result["cost"] == 6 and len(result["plan"]) == 5
    assert result["episode_cleared"]
    assert (tmp_path / "episode" / "summary.json").is_file()
