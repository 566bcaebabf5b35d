"""``tcf-bench bench=state``: state generation against its query floor, coal and fcl in one run.

The command runs on two small perceived clutter scenes; the figures' structure is checked (per
backend and size: the families, the warm total, the query floor, the ratio, the counts), never
their values (timings are noisy). The recording proxy the floor comes from is unit-tested: it
sees exactly the queries the state generation counts.
"""

from __future__ import annotations

import math

import pytest

from tcf.bench.state import RecordingChecker, growth_exponent, replay_seconds
from tcf.registry import discover
from tcf.scenes.clutter import generate_clutter
from tcf.scenes.spec import ClutterSpec, TableSpec
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane


@pytest.mark.parametrize("name", ["coal", "fcl"])
def test_the_recorder_sees_every_counted_query(name) -> None:
    pytest.importorskip(f"tcf_{name}", exc_type=ModuleNotFoundError)
    checker = discover().create("collision", {"name": name})
    objs = object_models_from_specs(generate_clutter(6, 3, ClutterSpec(min_stacks=1), TableSpec()), 0.0, 40_000.0)
    for fast in (True, False):
        recorder = RecordingChecker(checker)
        res = generate_state(objs, table_plane(0.0), recorder, StateConfig(fast_setup=fast))
        assert len(recorder.calls) == res.narrow_phase_queries > 0
        assert {c[0] for c in recorder.calls} == {"collide", "distance"}
    floor = replay_seconds(checker, recorder.calls, 2)
    assert set(floor) == {"all", "collide", "distance"} and all(v > 0 for v in floor.values())


def test_growth_exponent_is_the_log_log_slope() -> None:
    assert growth_exponent([4, 8, 16], [1.0, 4.0, 16.0]) == pytest.approx(2.0)
    assert growth_exponent([4, 8], [2.0, 2.0]) == pytest.approx(0.0)
    assert math.isnan(growth_exponent([4], [1.0]))


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.render
@pytest.mark.segmenters
def test_bench_state_reports_totals_beside_the_query_floor(tmp_path, tcf_cli) -> None:
    for plugin in ("tcf_pybullet", "tcf_kinect", "tcf_segmenters", "tcf_coal", "tcf_fcl"):
        pytest.importorskip(plugin, exc_type=ModuleNotFoundError)
    out = tcf_cli("tcf-bench", "bench=state", "bench.sizes=[3,5]", "bench.seeds=[0]", "bench.repetitions=1",
                  "bench.query_repetitions=1", f"hydra.run.dir={tmp_path}", timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    res = out.result
    assert res["bench"] == "state" and res["clock"] == "thread"
    rows = {(r["collision"], r["objects"]): r for r in res["state_generation"]}
    assert set(rows) == {("coal", 3), ("coal", 5), ("fcl", 3), ("fcl", 5)}
    for row in rows.values():
        assert set(row["median_s"]) == {"setup", "on", "block_grasp", "block_push", "total"}
        assert row["query_floor_s"] > 0 and row["warm_total_s"] > 0 and math.isfinite(row["total_over_floor"])
        assert row["narrow_phase_queries_median"] == row["collide_queries_median"] + row["distance_queries_median"]
    assert set(res["growth_exponent"]) == {"coal", "fcl"}
    assert any(k.startswith("coal growth exponent") for k in res["acceptance"])
    for text in ("floor ms", "total/floor", "warm ms", "growth exponent", "CPU time"):
        assert text in out.stdout, text
    assert (tmp_path / "bench.json").exists()


def test_bad_bench_values_are_one_line_errors(tmp_path, tcf_cli) -> None:
    out = tcf_cli("tcf-bench", "bench=state", "bench.sizes=[1]", "bench.clock=sundial", f"hydra.run.dir={tmp_path}")
    assert out.returncode != 0
    assert "bench.sizes" in out.stderr and "bench.clock" in out.stderr and "Traceback" not in out.stderr
