"""``bench=throughput``: episodes per hour per core and the plan of a large sweep, from a sweep folder's job files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from tcf.bench.clearing import JOB_FILE
from tcf.bench.throughput import ThroughputBenchConfig, makespan, power_model, run
from tcf.errors import ConfigError


def job(folder: Path, n: int, seed: int, cpu: float, wall: float, error: str | None = None) -> None:
    """One finished clearing job with its measured resources (the fields bench=throughput reads)."""
    folder.mkdir(parents=True)
    summary = {"objects_initial": n, "stop_reason": "table_clear", "iterations": n, "times": {"total": wall},
               "sim_times": {}, "metrics": {}}
    record = {"params": {"experiment": "x", "strategy": "symbolic", "seed": seed, "num_objects": n},
              "summary": summary, "resources": {"cpu_s": cpu, "wall_s": wall, "peak_rss_mb": 500.0 + n}}
    if error:
        record["error"] = error
    (folder / JOB_FILE).write_text(json.dumps(record))


def test_makespan_is_longest_first_list_scheduling() -> None:
    assert makespan([4, 3, 2, 1], 2) == 5  # {4, 1} and {3, 2}
    assert makespan([4, 3], 128) == 4  # more cores than jobs: the longest job
    assert makespan([10.0] * 600, 16) == 10.0 * 38  # ceil(600 / 16) rounds
    assert makespan([], 4) == 0.0


def test_power_model_through_the_measured_sizes() -> None:
    assert power_model({5: 25.0, 10: 100.0}) == pytest.approx((1.0, 2.0))  # 1 x n^2
    assert power_model({2: 8.0, 4: 64.0, 8: 512.0}) == pytest.approx((1.0, 3.0))
    assert power_model({5: 20.0}) == (4.0, 1.0)  # one size: proportional to the object count


def test_throughput_per_size_and_the_plan(tmp_path: Path) -> None:
    for seed, cpu in enumerate((18.0, 20.0, 25.0)):
        job(tmp_path / f"n5_{seed}", 5, seed, cpu, wall=cpu + 2)
    for seed, cpu in enumerate((40.0, 44.0)):
        job(tmp_path / f"n9_{seed}", 9, seed, cpu, wall=cpu + 3)
    job(tmp_path / "n9_bad", 9, 7, 1.0, 1.0, error="EpisodeProcessDied: killed by SIGABRT")  # left out
    out = run(None, ThroughputBenchConfig(sweep=str(tmp_path), plan_sizes=[3, 5, 9, 12], plan_episodes_per_size=10,
                                          cores=[2, 128]))
    sizes = {s["objects"]: s for s in out["figures"]["sizes"]}
    assert sizes[5]["episodes"] == 3 and sizes[5]["cpu_s_median"] == 20.0 and sizes[5]["episodes_per_hour_per_core"] == 180.0
    assert sizes[9]["episodes"] == 2 and sizes[9]["cpu_s_median"] == 42.0 and sizes[9]["peak_rss_mb_max"] == 509
    plan = out["figures"]["plan"]
    # mean cpu s 21 at 5 objects, 42 at 9: k with (9 / 5)^k = 2; 3 and 12 objects scale the
    # episodes of 5 and 9 objects, taken in turn (10 planned of 3 measured: 18, 20, 25, 18, ...)
    k = math.log(2) / math.log(9 / 5)
    at3 = [c * (3 / 5) ** k for c in (18, 20, 25, 18, 20, 25, 18, 20, 25, 18)]
    at5 = [18, 20, 25, 18, 20, 25, 18, 20, 25, 18]
    at9 = [40, 44] * 5
    at12 = [c * (12 / 9) ** k for c in (40, 44) * 5]
    assert plan["model"]["k"] == round(k, 3)
    assert plan["model"]["cpu_s_per_episode"] == {n: round(sum(v) / 10, 1) for n, v in
                                                  ((3, at3), (5, at5), (9, at9), (12, at12))}
    assert plan["model"]["extrapolated"] == [3, 12] and plan["episodes"] == 40
    assert plan["core_hours"] == round(sum(at3 + at5 + at9 + at12) / 3600, 2)
    assert plan["wall_hours"][128] == round(max(at12) / 3600, 3)  # every episode on its own core: the longest
    assert "episodes/h/core" in out["table"] and "extrapolated at [3, 12]" in out["table"]


def test_throughput_needs_a_measured_sweep(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="needs the sweep folder"):
        run(None, ThroughputBenchConfig())
    with pytest.raises(ConfigError, match="does not exist"):
        run(None, ThroughputBenchConfig(sweep=str(tmp_path / "nowhere")))
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / JOB_FILE).write_text(json.dumps({"params": {}, "summary": {"objects_initial": 3}}))
    with pytest.raises(ConfigError, match="bench.isolate=true"):
        run(None, ThroughputBenchConfig(sweep=str(tmp_path)))
