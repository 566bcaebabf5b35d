"""``tcf-bench bench=planning``: rows of whole-goal and sub-goal states, timeouts reported
instead of redrawn, a cap on the states drawn (issue 20 item 4)."""

from __future__ import annotations

import json

import pytest

from tcf.bench.planning import PlanningBenchConfig, draw_row
from tcf.errors import ConfigError

pytestmark = pytest.mark.native


def _rows(result: dict) -> dict[tuple[int, float], dict]:
    return {(e["objects"], e["goal_fraction"]): e for e in result["planning"] if e["planner"] == "native"}


def test_bench_planning_times_whole_goal_and_sub_goal_rows(tmp_path, tcf_cli) -> None:
    out = tcf_cli("tcf-bench", "bench=planning", "bench.sizes=[6]", "bench.subgoal_sizes=[8]", "bench.states=2",
                  "bench.repeats=2", "bench.planners=[native]", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-2000:]
    rows = _rows(out.result)
    assert set(rows) == {(6, 1.0), (8, 0.5)}
    for row in rows.values():
        assert row["states"] == 2 and row["solved"] == 2 and row["timeouts"] == 0 and row["other"] == 0
        assert row["draws"] == row["states"] + row["rejected_unsolvable"]
        assert 0 < row["median_s"] <= row["max_s"] and row["nodes_expanded_median"] >= 1
    assert rows[(6, 1.0)]["rejected_unsolvable"] >= 1  # seeds 16000.. start with unsolvable states
    assert "goal" in out.stdout and " 0.5 " in out.stdout and "2/2" in out.stdout
    assert json.loads((tmp_path / "bench.json").read_text())["bench"] == "planning"


def test_states_not_solved_in_time_are_counted_not_drawn_again(tmp_path, tcf_cli) -> None:
    # With a time limit no call meets, the reference proves nothing unsolvable: the first two
    # states are kept and both calls are reported as timeouts (the old bench drew new states forever).
    out = tcf_cli("tcf-bench", "bench=planning", "bench.sizes=[10]", "bench.subgoal_sizes=[]", "bench.states=2",
                  "bench.planners=[native]", "bench.time_limit=1e-9", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-2000:]
    (row,) = _rows(out.result).values()
    assert (row["states"], row["draws"], row["solved"], row["timeouts"]) == (2, 2, 0, 2)
    assert row["median_s"] is not None and row["max_s"] < 5.0
    assert "0/2" in out.stdout


def test_draws_stop_at_the_cap() -> None:
    from tcf_native_planner.config import NativeConfig
    from tcf_native_planner.planner import create

    native = create(NativeConfig())
    bench = PlanningBenchConfig(states=3, max_draws=3)
    row = draw_row(16, 1.0, 26_000, bench, native)  # seeds 26000-26002: proved unsolvable
    assert (row.draws, row.rejected, row.states) == (3, 3, [])
    more = draw_row(16, 1.0, 26_000, PlanningBenchConfig(states=1, max_draws=50), native)
    assert len(more.states) == 1 and more.draws == more.rejected + 1 <= 50
    assert native.plan(more.states[0]).status == "solved"


@pytest.mark.parametrize("field, value, words", [
    ("states", 0, "bench.states must be at least 1"),
    ("max_draws", 2, "bench.max_draws (2) is below bench.states (5)"),
    ("subgoal_fraction", 0.0, "bench.subgoal_fraction must be in (0, 1]"),
    ("time_limit", 0.0, "bench.time_limit must be positive"),
])
def test_bad_bench_parameters_are_config_errors(field: str, value: object, words: str) -> None:
    with pytest.raises(ConfigError, match=words.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
        PlanningBenchConfig(**{field: value})
