"""Aggregation of a bench=clearing sweep (results.csv, results.md, plots) from synthetic job files."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from tcf.bench.clearing import JOB_FILE, aggregate, mean_std
from tcf.errors import ConfigError


def job(folder: Path, strategy: str, n: int, seed: int, grasps: int, pushes: int, removed: int,
        experiment: str = "strategies") -> None:
    """Write one finished job's clearing_job.json (the fields the aggregation reads)."""
    folder.mkdir(parents=True)
    summary = {
        "objects_initial": n, "stop_reason": "table_clear" if removed == n else "step_limit", "iterations": grasps + pushes,
        "times": {"capture": 0.1, "perception": 1.0, "state": 0.5, "planning": 0.2, "reachability": 0.3,
                  "execution": 4.0, "total": 6.1},
        "sim_times": {"execution": 40.0}, "sim_time": 40.0,
        "metrics": {"completion": removed == n, "objects_removed": removed, "actions": grasps + pushes,
                    "grasps": grasps, "pushes": pushes, "grasp_success_rate": removed / grasps if grasps else None,
                    "action_efficiency": removed / (grasps + pushes), "backtracks": 1, "replans": 2, "objects_lost": n - removed},
    }
    params = {"experiment": experiment, "strategy": strategy, "scene_set": "clutter", "seed": seed, "planner": "native",
              "robot": "pybullet", "collision": "coal", "reachability": "ik", "segmenter": "lccp", "sensor": "kinect",
              "num_objects": n, "arrangement": None}
    iterations = [{k: 0.1 * (i + 1) for k in ("capture", "perception", "state", "planning", "reachability", "execution")}
                  for i in range(grasps + pushes)]
    (folder / JOB_FILE).write_text(json.dumps({"params": params, "scene": f"clutter_{n}_{seed}", "summary": summary,
                                               "iterations": iterations}))


def test_mean_and_sample_std_as_table_7_1() -> None:
    assert mean_std([4, 4, 5]) == pytest.approx((4.3333, 0.5774), abs=1e-4)  # the thesis's "4.33 +- 0.58"
    assert mean_std([7]) == (7.0, 0.0)


def test_aggregate_writes_csv_markdown_and_plots(tmp_path: Path) -> None:
    job(tmp_path / "a", "symbolic", 3, 0, grasps=3, pushes=1, removed=3)
    job(tmp_path / "b", "symbolic", 3, 1, grasps=3, pushes=2, removed=3)
    job(tmp_path / "c", "reactive", 3, 0, grasps=3, pushes=3, removed=2)
    job(tmp_path / "d", "reactive", 4, 0, grasps=4, pushes=0, removed=4)
    (tmp_path / "unfinished").mkdir()  # a job without its file (interrupted) is not counted
    out = aggregate(tmp_path)
    assert out["episodes"] == 4
    rows = list(csv.DictReader((tmp_path / "results.csv").open()))
    assert {r["strategy"] for r in rows} == {"symbolic", "reactive"} and len(rows) == 4
    groups = {(g["strategy"], g["objects"]): g for g in out["groups"]}
    assert groups[("symbolic", 3)]["actions_mean"] == 4.5 and groups[("symbolic", 3)]["completion_rate"] == 1.0
    assert groups[("reactive", 3)]["completion_rate"] == 0.0 and groups[("reactive", 4)]["episodes"] == 1
    md = (tmp_path / "results.md").read_text()
    assert "| 3 | symbolic | 2 | 0 | 100% | 3.00 ± 0.00 | 4.50 ± 0.71 |" in md
    assert "| 3 | reactive | 0/1 | - |" in md  # Table 7.1 counts only finished episodes
    for name in ("actions_vs_objects.png", "completion_rate.png", "time_per_iteration.png"):
        assert (tmp_path / name).stat().st_size > 1000


def test_thesis_reference_columns(tmp_path: Path) -> None:
    for k in range(3):
        job(tmp_path / f"j{k}", "symbolic", 5, k, grasps=5, pushes=k, removed=5, experiment="thesis_table_7_1")
    md = aggregate(tmp_path, reference="thesis_table_7_1", plots=False)["table"]
    line = next(l for l in md.splitlines() if l.startswith("| 5 | symbolic | 3/3"))
    # ours: 6 +- 1 actions, perception 1.6 s, planning 0.5 s, execution 4 s (40 s simulated); thesis beside.
    assert "| 6.00 ± 1.00 | 1.60 ± 0.00 | 0.50 ± 0.00 | 4.00 ± 0.00 | 40.00 ± 0.00 |" in line
    assert line.endswith("| 8.00 ± 1.00 | 17.97 ± 2.26 | 12.62 ± 1.74 | 194.21 ± 14.05 | 224.81 ± 16.73 | 0.00 |")


def test_aggregate_names_the_problem(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no clearing_job.json"):
        aggregate(tmp_path)
    with pytest.raises(ConfigError, match="does not exist"):
        aggregate(tmp_path / "missing")
