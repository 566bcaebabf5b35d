"""The decision loop end to end: `tcf` clears a 3-object clutter (PyBullet, Kinect, lccp, coal,
Fast Downward, ik) and writes its trace, summary and pictures."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.planner, pytest.mark.ik, pytest.mark.slow]

# A seeded 3-object clutter the system clears (measured: 3 grasps in the bin, see README).
SCENE = ("scene=clutter", "scene.num_objects=3", "seed=5")


@pytest.fixture(scope="module")
def episode(tmp_path_factory, tcf_cli_module):
    run_dir = tmp_path_factory.mktemp("episode")
    out = tcf_cli_module("tcf", *SCENE, f"hydra.run.dir={run_dir}")
    assert out.returncode == 0, out.stderr
    return run_dir, out


def test_episode_clears_the_table(episode) -> None:
    run_dir, out = episode
    result = out.result
    assert result["run_dir"] == str(run_dir.resolve())
    assert result["cleared"] and result["stop_reason"] == "table_clear", result
    assert result["objects_initial"] == 3 and result["objects_removed"] == 3 and result["objects_lost"] == []
    assert result["actions"]["grasp"] >= 3 and result["grasps_in_bin"] == 3
    assert result["iterations"] <= 3 * 3
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["cleared"] and summary["objects_removed"] == 3
    assert set(summary["times"]) >= {"perception", "state", "planning", "reachability", "execution", "total"}
    assert all(v >= 0 for v in summary["times"].values()) and summary["times"]["execution"] > 0
    # one log line per iteration and a final summary line
    assert out.stderr.count("] iter ") + out.stdout.count("] iter ") >= result["iterations"]
    assert "episode: cleared" in out.stderr + out.stdout


def test_trace_records_every_iteration(episode) -> None:
    run_dir, out = episode
    trace = json.loads((run_dir / "trace.json").read_text())
    its = trace["iterations"]
    assert len(its) == out.result["iterations"] and trace["meta"]["objects_initial"] == 3
    assert trace["meta"]["summary"]["cleared"]
    for k, rec in enumerate(its):
        assert rec["iteration"] == k
        assert {"objects", "facts", "plan", "decision", "action", "outcome", "timings", "status"} <= set(rec)
        assert [o["id"] for o in rec["objects"]] == [f"o{i}" for i in range(len(rec["objects"]))]
    acted = [r for r in its if r["status"] == "acted"]
    assert acted and its[-1]["status"] == "clear" and its[-1]["objects"] == []
    for rec in acted:
        assert rec["plan"][0] == rec["action"] == rec["decision"]["action"]
        assert rec["outcome"]["kind"] in ("grasp", "push") and rec["outcome"]["trajectories"]
        assert rec["outcome"]["result"] in ("in_bin", "slipped", "lost", "missed", "moved", "not_moved")
        assert (run_dir / f"iter_{rec['iteration']:02d}" / "plan_00" / "problem.pddl").is_file()
    assert sum(r["outcome"]["result"] == "in_bin" for r in acted) == 3


def test_iteration_pictures(episode) -> None:
    run_dir, out = episode
    first = cv2.imread(str(run_dir / "iter_00.png"))
    rgb = cv2.imread(str(run_dir / "rgb.png"))
    assert rgb.shape == (480, 640, 3) and first is not None and first.ndim == 3
    # Cropped to the objects and scaled up (tcf.drawing.iteration_image): legible, not the whole frame.
    assert min(first.shape[:2]) >= 200 and first.shape != rgb.shape
    assert (first[:8] == 40).all()  # the banner (iteration, objects, action) above the picture
    for k in range(out.result["iterations"]):
        assert (run_dir / f"iter_{k:02d}.png").is_file()


def test_trace_is_written_when_the_episode_fails(tmp_path, tcf_cli) -> None:
    """A planner that cannot run raises mid-episode: the one-line error, and trace/summary exist."""
    out = tcf_cli("tcf", *SCENE, "planner=fast_downward", "planner.driver=/nonexistent/fast-downward.py", f"hydra.run.dir={tmp_path}")
    assert out.returncode != 0 and "Traceback" not in out.stderr
    assert "fast-downward" in out.stderr.strip().splitlines()[-1]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["stop_reason"].startswith("error") and not summary["cleared"]
    assert json.loads((tmp_path / "trace.json").read_text())["meta"]["objects_initial"] == 3
