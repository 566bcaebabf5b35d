"""``tcf strategy=...`` and ``tcf-bench -m bench=clearing`` as a user runs them: tiny sweeps with the
basic, joblib and Ray launchers, resuming, scene sets and the errors a user can make.

Episodes are one iteration of a 3-object clutter (``loop.max_iterations=1``) so each job takes
seconds; what is checked is the sweep machinery and the aggregated table, not the strategies.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.ik]

TINY = ("bench=clearing", "bench.num_objects=3", "loop.max_iterations=1", "loop.images=false",
        "output.images=false", "output.cloud=false")


def rows(sweep: Path) -> list[dict[str, str]]:
    return list(csv.DictReader((sweep / "results.csv").open()))


def test_unknown_strategy_lists_the_available_ones(tcf_cli) -> None:
    out = tcf_cli("tcf", "strategy=greedy", "--cfg", "job")
    assert out.returncode != 0
    assert "unknown strategy 'greedy'" in out.stderr and "grasp_only, reactive, symbolic" in out.stderr


def test_strategy_options_compose(tcf_cli, tmp_path: Path) -> None:
    out = tcf_cli("tcf", "strategy=reactive", "strategy.max_depth=2", "--cfg", "job")
    assert out.returncode == 0 and "name: reactive" in out.stdout and "max_depth: 2" in out.stdout
    bad = tcf_cli("tcf", "strategy=reactive", "strategy.max_depth=0", "loop.max_iterations=1", f"hydra.run.dir={tmp_path}")
    assert bad.returncode != 0 and "strategy.max_depth must be >= 1" in bad.stderr


@pytest.mark.slow
def test_basic_sweep_aggregates_and_resumes(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    args = ("-m", *TINY, "strategy=symbolic,grasp_only", f"hydra.sweep.dir={sweep}",
            "hydra.sweep.subdir=${hydra.job.override_dirname}")
    out = tcf_cli("tcf-bench", *args, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.result["aggregate"] is True and out.result["episodes"] == 2
    table = rows(sweep)
    assert sorted(r["strategy"] for r in table) == ["grasp_only", "symbolic"]
    assert all(r["objects"] == "3" and int(r["actions"]) <= 1 for r in table)  # one iteration: at most one action
    assert "| 3 | symbolic | 1 |" in (sweep / "results.md").read_text()
    assert (sweep / "actions_vs_objects.png").is_file()
    again = tcf_cli("tcf-bench", *args, timeout=600)  # finished jobs are not redone
    assert again.returncode == 0 and again.stderr.count("not rerun") + again.stdout.count("not rerun") == 2
    assert again.result["episodes"] == 2


@pytest.mark.slow
def test_joblib_sweep(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "joblib"
    out = tcf_cli("tcf-bench", "-m", *TINY, "strategy=symbolic,reactive", "hydra/launcher=joblib",
                  "hydra.launcher.n_jobs=2", "bench.plots=false", f"hydra.sweep.dir={sweep}", timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.result["episodes"] == 2
    assert sorted(r["strategy"] for r in rows(sweep)) == ["reactive", "symbolic"]


@pytest.mark.slow
def test_ray_sweep_on_a_local_ray(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "ray"
    out = tcf_cli("tcf-bench", "-m", *TINY, "seed=0,1", "hydra/launcher=ray", "+hydra.launcher.ray.init.num_cpus=2",
                  "bench.plots=false", f"hydra.sweep.dir={sweep}", timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.result["episodes"] == 2
    assert sorted(r["seed"] for r in rows(sweep)) == ["0", "1"]


@pytest.mark.slow
def test_scene_sets_thesis_fig_7_1_and_a_user_folder(tcf_cli, tmp_path: Path) -> None:
    shipped = Path(__file__).resolve().parents[1] / "tcf" / "scenes" / "data" / "thesis_fig_7_1"
    assert len(list(shipped.glob("n*_*.yaml"))) == 15
    mine = tmp_path / "my_scenes"
    mine.mkdir()
    (mine / "first.yaml").write_text((shipped / "n3_b.yaml").read_text())
    out = tcf_cli("tcf-bench", "bench=clearing", f"bench.scene_set={mine}", "bench.num_objects=0",
                  "loop.max_iterations=1", "loop.images=false", "output.images=false", "output.cloud=false",
                  f"hydra.run.dir={tmp_path / 'run'}", timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.result["scene"] == "thesis_fig_7_1_3b" and out.result["objects"] == 3
    bad = tcf_cli("tcf-bench", "bench=clearing", "bench.scene_set=thesis_fig_7_1", "bench.num_objects=4",
                  "bench.arrangement=3", f"hydra.run.dir={tmp_path / 'bad'}")
    assert bad.returncode != 0 and "bench.arrangement=3 is out of range" in bad.stderr
    assert "give bench.arrangement from 0 to 2" in bad.stderr
    nowhere = tcf_cli("tcf-bench", "bench=clearing", "bench.scene_set=nowhere", f"hydra.run.dir={tmp_path / 'x'}")
    assert nowhere.returncode != 0 and "thesis_fig_7_1" in nowhere.stderr


@pytest.mark.slow
def test_episode_metrics_in_summary_json(tcf_cli, tmp_path: Path) -> None:
    import json

    run = tmp_path / "run"
    out = tcf_cli("tcf", "strategy=reactive", "scene=thesis_fig_4_32", "loop.max_iterations=2", "loop.images=false",
                  "output.images=false", "output.cloud=false", f"hydra.run.dir={run}", timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    summary = json.loads((run / "summary.json").read_text())
    m = summary["metrics"]
    assert summary["strategy"] == "reactive" and out.result["strategy"] == "reactive"
    assert m["actions"] == m["grasps"] + m["pushes"] == summary["actions"]["grasp"] + summary["actions"]["push"]
    assert 1 <= m["actions"] <= 2 and m["replans"] == 0  # the reactive strategy calls no planner
    if m["grasps"]:
        assert m["grasp_success_rate"] == round(summary["grasps_in_bin"] / m["grasps"], 4)
    assert m["action_efficiency"] == round(m["objects_removed"] / m["actions"], 4)
    assert m["completion"] is False and m["objects_lost"] == len(summary["objects_lost"]) + summary["out_of_reach"]
    assert summary["sim_times"]["execution"] > 0 and summary["sim_times"]["planning"] == 0.0
    trace = json.loads((run / "trace.json").read_text())
    assert trace["iterations"][0]["decision"]["info"]["strategy"] == "reactive"
