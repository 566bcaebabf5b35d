"""``tcf-bench bench=perception``: per-stage times, CPU time and whole-pipeline quality, run as a user runs it."""

from __future__ import annotations

import json

import pytest


@pytest.mark.pybullet
@pytest.mark.segmenters
def test_bench_perception_reports_stages_cpu_and_quality(tmp_path, tcf_cli) -> None:
    out = tcf_cli("tcf-bench", "bench=perception", "bench.num_objects=3", "bench.seeds=[4]", "bench.repetitions=2",
                  "bench.segmenters=[lccp]", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr
    (fig,) = out.result["perception"]
    assert fig["segmenter"] == "lccp" and fig["samples"] == 2 and fig["points"] == 640 * 480
    med = fig["median_s"]
    for stage in ("tabletop", "filter", "segment", "model", "total", "cpu"):
        assert med[stage] > 0.0, stage
    assert med["total"] >= med["tabletop"] + med["segment"]
    assert set(fig["tabletop_median_s"]) == {"validate", "downsample", "ransac", "hull", "prism"}
    cpu = fig["cpu_median_s"]  # process CPU per stage: positive, and the stages fit in the call's CPU
    for stage in ("tabletop", "filter", "segment", "model", "total"):
        assert cpu[stage] > 0.0, stage
    assert cpu["tabletop"] + cpu["filter"] + cpu["segment"] + cpu["model"] <= 1.05 * cpu["total"]
    assert set(fig["tabletop_cpu_median_s"]) == set(fig["tabletop_median_s"])
    q = fig["quality"]
    assert q["objects"] >= 2 and 0 <= q["iou_ge_0.5"] <= q["objects"] and 0.0 <= q["mean_iou"] <= 1.0
    assert q["iou_ge_0.5"] >= q["objects"] - 1  # three separated boxes: at most one missed
    assert out.result["first_call_s"] > 0.0
    assert "IoU>=0.5" in (tmp_path / "bench.md").read_text()
    assert "process CPU per stage" in (tmp_path / "bench.md").read_text()
    assert json.loads((tmp_path / "bench.json").read_text())["perception"][0]["quality"] == q
