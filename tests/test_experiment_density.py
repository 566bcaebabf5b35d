"""``tcf-bench -m experiment=density`` as a user runs it, at a small size: clutter and packed scene
sets in one sweep, aggregated per scene set."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.ik]


@pytest.mark.slow
def test_density_experiment_runs_both_scene_sets_and_reports_them_apart(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "density"
    out = tcf_cli("tcf-bench", "-m", "experiment=density", "bench.num_objects=3", "seed=0", "strategy=symbolic",
                  "loop.max_iterations=2", "loop.images=false", "output.images=false", "output.cloud=false",
                  "bench.plots=false", f"hydra.sweep.dir={sweep}", timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    rows = list(csv.DictReader((sweep / "results.csv").open()))
    assert sorted(r["scene_set"] for r in rows) == ["clutter", "packed"]
    assert {r["experiment"] for r in rows} == {"density"} and {r["objects"] for r in rows} == {"3"}
    table = (sweep / "results.md").read_text()
    assert "| objects | strategy | scene_set |" in table
    assert "| 3 | symbolic | clutter | 1 |" in table and "| 3 | symbolic | packed | 1 |" in table
    assert sorted(g["scene_set"] for g in out.result["groups"]) == ["clutter", "packed"]
    # The packed job's scene is the packed generator's (named after it), not the clutter's.
    packed = next(p for p in sweep.iterdir() if "packed" in p.name)
    assert json.loads((packed / "clearing_job.json").read_text())["scene"] == "packed_3_0"
