"""``tcf-bench bench=decision``: the per-iteration decision latency by stage (issue 20 item 7)."""

from __future__ import annotations

import json

import pytest

from tcf.bench.decision import STAGES, iteration_stages, percentile, summarize, thesis_per_iteration


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_bench_decision_reports_stage_medians_and_the_thesis_beside_them(tmp_path, tcf_cli) -> None:
    out = tcf_cli("tcf-bench", "bench=decision", "bench.sizes=[2]", "bench.seeds=[0]", "bench.max_iterations=1",
                  "bench.warmup=false", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-2000:]
    figures = out.result
    assert figures["bench"] == "decision" and figures["sizes"] == [2] and figures["seeds"] == [0]
    (entry,) = figures["decision"]
    assert entry["objects"] == 2 and entry["episodes"] == 1 and entry["errors"] == []
    assert entry["stops"] == {"iteration_cap": 1}
    for over in ("all", "first"):
        s = entry[over]
        assert s["iterations"] == 1 and s["objects_seen_median"] >= 1
        med = s["median_s"]
        assert set(med) == {*STAGES, "other", "total", "cpu"}
        assert all(v >= 0 for v in med.values())
        assert med["total"] >= sum(med[k] for k in STAGES) - 1e-6  # the stages are parts of the latency
        assert med["capture"] > 0 and med["perception"] > 0 and med["state"] > 0 and med["cpu"] > 0
    assert figures["median_total_ms"] == {"2": pytest.approx(entry["all"]["median_s"]["total"] * 1000, abs=0.1)}
    assert figures["thesis_per_iteration_s"]["3"] == {"perception": 1.859, "planning": 1.764}
    assert "decision latency per iteration" in out.stdout and "thesis 3" in out.stdout
    assert json.loads((tmp_path / "bench.json").read_text())["bench"] == "decision"
    trace = json.loads((tmp_path / "episodes" / "clutter_02_seed0" / "trace.json").read_text())
    assert trace["iterations"][0]["timings"]["decision_latency"] == pytest.approx(entry["all"]["median_s"]["total"])
    assert not list((tmp_path / "episodes").rglob("*.png"))  # no images: their writing is not a decision's


@pytest.mark.parametrize("override, named", [("bench.scene_set=scene", "bench.scene_set"),
                                             ("bench.sizes=[]", "bench.sizes")])
def test_bench_decision_bad_parameters_are_one_line_errors(tmp_path, tcf_cli, override, named) -> None:
    out = tcf_cli("tcf-bench", "bench=decision", override, f"hydra.run.dir={tmp_path}")
    lines = [line for line in out.stderr.strip().splitlines() if line.strip()]
    assert out.returncode != 0 and "Traceback" not in out.stderr, out.stderr
    assert lines[-1].startswith("tcf-bench: error: ") and named in lines[-1] and "fix:" in lines[-1], out.stderr


def _record(**timings: float) -> dict:
    return {"iteration": 0, "objects": [{}, {}], "timings": {s: 0.0 for s in STAGES} | timings}


def test_iteration_stages_add_the_superseded_decisions_and_keep_the_rest_as_other() -> None:
    rec = _record(capture=0.010, perception=0.020, state=0.005, checks=0.001, planning=0.002, reachability=0.003,
                  decision_latency=0.050, decision_cpu=0.045)
    rec["shove_fallback"] = {"first_decision": {"timings": {"planning": 0.004, "reachability": 0.001}}}
    stages = iteration_stages(rec)
    assert stages["planning"] == pytest.approx(0.006) and stages["reachability"] == pytest.approx(0.004)
    assert stages["other"] == pytest.approx(0.050 - 0.010 - 0.020 - 0.005 - 0.001 - 0.006 - 0.004)
    assert stages["total"] == 0.050 and stages["cpu"] == 0.045
    # no decision (the table clear, a failed capture): not a sample
    assert iteration_stages({"timings": {"capture": 0.01, "perception": 0.02}}) is None
    assert iteration_stages({"status": "capture_failed"}) is None


def test_summary_medians_sides_and_percentile() -> None:
    samples = []
    for i in range(1, 6):
        s = iteration_stages(_record(capture=0.01 * i, planning=0.02, decision_latency=0.1 * i))
        s["objects"] = i
        samples.append(s)
    out = summarize(samples)
    assert out["iterations"] == 5 and out["objects_seen_median"] == 3
    assert out["median_s"]["total"] == pytest.approx(0.3) and out["median_s"]["capture"] == pytest.approx(0.03)
    assert out["thesis_sides_median_s"] == {"perception": pytest.approx(0.03), "planning": pytest.approx(0.02)}
    assert out["total_p90_s"] == pytest.approx(0.46)
    assert percentile([3.0], 90) == 3.0 and percentile([1.0, 2.0], 50) == 1.5


def test_thesis_per_iteration_is_table_7_1_over_its_actions() -> None:
    thesis = thesis_per_iteration()
    assert sorted(thesis) == [3, 4, 5, 6, 7]
    assert thesis[3]["perception"] == pytest.approx(8.05 / 4.33) and thesis[3]["planning"] == pytest.approx(7.64 / 4.33)
    assert thesis[5] == {"perception": pytest.approx(17.97 / 8), "planning": pytest.approx(12.62 / 8)}
