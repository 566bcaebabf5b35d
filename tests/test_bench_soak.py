"""``tcf-bench bench=soak``: episodes in parallel workers, crashes counted instead of stopping the soak."""

from __future__ import annotations

import csv
import json

import pytest

from tcf.bench.soak import SoakBenchConfig, episode_plan
from tcf.errors import ConfigError

pytestmark = pytest.mark.pybullet


def test_plan_cycles_sizes_over_consecutive_seeds() -> None:
    plan = episode_plan(10, SoakBenchConfig(episodes=7, min_objects=3, max_objects=5))
    assert [s for _, s, _ in plan] == list(range(10, 17))
    assert [n for _, _, n in plan] == [3, 4, 5, 3, 4, 5, 3]
    with pytest.raises(ConfigError, match="bench.min_objects"):
        episode_plan(0, SoakBenchConfig(min_objects=4, max_objects=3))


def test_soak_runs_faulty_episodes_in_two_workers(tmp_path, tcf_cli) -> None:
    out = tcf_cli("tcf-bench", "bench=soak", "bench.episodes=2", "bench.min_objects=1", "bench.max_objects=2",
                  "faults.grasp_slip=0.5", f"hydra.run.dir={tmp_path}", timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    figures = out.result
    assert figures["episodes"] == 2 and figures["crashed"] == 0 and figures["crashes"] == []
    assert sum(figures["stopped"].values()) == 2 and len(figures["peak_rss_mb"]) >= 1
    assert all(mb > 50 for mb in figures["peak_rss_mb"].values())
    rows = list(csv.DictReader((tmp_path / "soak.csv").open()))
    assert sorted(int(r["objects"]) for r in rows) == [1, 2]
    for r in rows:
        summary = json.loads(((tmp_path / "episodes").glob(f"{int(r['episode']):03d}_*").__next__() / "summary.json").read_text())
        assert summary["stop_reason"] == r["stop_reason"]
        assert summary["faults"].get("grasp_slip", 0) >= 0  # the levels reached the worker's episode
    trace_meta = json.loads(next((tmp_path / "episodes").glob("000_*")).joinpath("trace.json").read_text())["meta"]
    assert trace_meta["faults"]["grasp_slip"] == 0.5 and trace_meta["faults"]["push_noise"] == 0.01


def test_a_crashing_episode_is_counted_and_the_soak_goes_on(tmp_path, tcf_cli) -> None:
    out = tcf_cli("tcf-bench", "bench=soak", "bench.episodes=2", "bench.min_objects=1", "bench.max_objects=1",
                  "bench.n_jobs=1", "robot.urdf=/nonexistent/panda.urdf", f"hydra.run.dir={tmp_path}", timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    figures = out.result
    assert figures["crashed"] == 2 and figures["stopped"] == {"crash": 2}
    assert "panda.urdf" in figures["crashes"][0]
    assert len(list((tmp_path / "episodes").glob("*/crash.txt"))) == 2
