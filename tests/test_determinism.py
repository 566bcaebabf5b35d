"""Determinism: the same config and seed give the same episode, for every backend that promises it.

An episode runs twice through the CLI (``tcf ... seed=3``) on a fixed 3-object clutter (scene
seed 5: a stacked pair and a neighbour, so the episode backtracks, pushes and grasps) for
two iterations, the first time with two BLAS threads (``TCF_BLAS_THREADS=2``: tcf's own default
is one, :mod:`tcf.threads`), the second time with one thread (``OMP_NUM_THREADS=1``,
``OPENBLAS_NUM_THREADS=1``: open3d's and the BLAS's thread pools; the results must not depend
on the thread count) and another string-hash order (``PYTHONHASHSEED`` 1, then 2: sets of
facts or names iterate in another order, which must not reach a decision). The two
``summary.json`` and ``trace.json`` files must be equal once the wall-clock fields are
removed (:data:`WALL_CLOCK`: ``times``, ``timings``, ``time``, ``seconds``, and the run
folders); everything else (objects, point counts, facts, push
costs, plans, backtracks, actions, outcomes, simulated times) is compared exactly. A run
with ``seed=4`` (the scene stays the same; the sensor noise and every other seeded choice
change) must differ, so the comparison is not vacuous.

Rows: one per robot backend with the configured defaults for the other kinds, and on the
first robot, rows that use every other registered backend at least once (names from the
registry at collection time: a third party's backend joins automatically).

Wall-clock budgets are the documented exception (a check cut short by a time limit depends
on the machine's speed: tcf_reachability.ik / .motion): the runs here raise every
``time_limit`` / ``planning_time`` of the selected backends so that a loaded CI machine
cannot trip them. A backend that cannot promise determinism is listed in
:data:`NOT_DETERMINISTIC` with the reason; its rows are ``xfail(strict=True)``.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any, Callable

import pytest
import yaml

from tcf.config import CONF_DIR
from tcf.registry import discover
from tcf.testing.pairwise import row_id, row_marks

REGISTRY = discover()
KINDS = ("robot", "sensor", "segmenter", "collision", "planner", "reachability")

#: backend name -> why the same seed can give a different episode (none known, Dec 2026)
NOT_DETERMINISTIC: dict[str, str] = {}

#: keys whose values are wall-clock measurements or run folders, removed before comparing
WALL_CLOCK = frozenset({"times", "timings", "time", "seconds", "run_dir", "workdir"})

SCENE = ("scene=clutter", "scene.num_objects=3", "scene.seed=5")
EPISODE = ("loop.max_iterations=2", "loop.images=false", "output.images=false", "output.cloud=false")
SEED, OTHER_SEED = 3, 4
#: the two runs of a seed: another string-hash order, and the second one on one thread
FIRST_RUN = {"PYTHONHASHSEED": "1", "TCF_BLAS_THREADS": "2"}  # tcf runs the BLAS on 1 thread unless told (tcf.threads)
ONE_THREAD = {"PYTHONHASHSEED": "2", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def configured_defaults() -> dict[str, str]:
    """kind -> the backend ``conf/config.yaml`` selects."""
    entries = yaml.safe_load((Path(CONF_DIR) / "config.yaml").read_text())["defaults"]
    chosen = {k: v for e in entries if isinstance(e, dict) for k, v in e.items()}
    return {k: chosen[k] for k in KINDS if k in chosen}


def determinism_rows() -> list[tuple[dict[str, str], dict[str, str]]]:
    """``(overrides, backends)`` rows: each robot with the defaults, then the other backends.

    Row ``j`` of the second part selects, on the first robot, the ``j``-th backend of each
    kind that is not the default (the default where a kind has fewer), so every registered
    backend runs in at least one row.
    """
    defaults = configured_defaults()
    names = {k: REGISTRY.names(k) for k in KINDS}
    base = {k: defaults.get(k) or names[k][0] for k in KINDS if names[k]}
    rows = [({"robot": r}, dict(base, robot=r)) for r in names["robot"]]
    others = {k: [n for n in names[k] if n != base[k]] for k in KINDS if k != "robot" and names[k]}
    for j in range(max((len(v) for v in others.values()), default=0)):
        overrides = {"robot": names["robot"][0]}
        overrides.update({k: v[j] for k, v in others.items() if j < len(v)})
        rows.append((overrides, dict(base, **overrides)))
    return rows


ROWS = determinism_rows()
ROBOT_ROWS = [r for r in ROWS if list(r[0]) == ["robot"]]


def _param(overrides: dict[str, str], backends: dict[str, str]) -> Any:
    marks = [*row_marks(backends), pytest.mark.slow, pytest.mark.render]
    broken = [f"{n}: {NOT_DETERMINISTIC[n]}" for n in backends.values() if n in NOT_DETERMINISTIC]
    if broken:
        marks.append(pytest.mark.xfail(strict=True, reason="; ".join(broken)))
    return pytest.param(overrides, backends, marks=marks, id=row_id(overrides))


def without_wall_clock(value: Any) -> Any:
    """``value`` (parsed JSON) with every :data:`WALL_CLOCK` key removed, recursively."""
    if isinstance(value, dict):
        return {k: without_wall_clock(v) for k, v in value.items() if k not in WALL_CLOCK}
    if isinstance(value, list):
        return [without_wall_clock(v) for v in value]
    return value


def differences(a: Any, b: Any, path: str = "", limit: int = 8) -> list[str]:
    """Up to ``limit`` paths where ``a`` and ``b`` differ, with both values (for the failure message)."""
    out: list[str] = []
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            out += differences(a.get(k, "<missing>"), b.get(k, "<missing>"), f"{path}/{k}", limit - len(out))
            if len(out) >= limit:
                break
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, f"{path}[{i}]", limit - len(out))
            if len(out) >= limit:
                break
    elif a != b:
        out.append(f"{path or '/'}: {str(a)[:160]!r} != {str(b)[:160]!r}")
    return out[:limit]


def budget_overrides(backends: dict[str, str]) -> list[str]:
    """Raise the wall-clock budgets of the selected backends (fields ``time_limit``, ``planning_time``)."""
    out = []
    for kind, name in backends.items():
        fields = {f.name for f in dataclasses.fields(REGISTRY.get(kind, name).config)}
        out += [f"{kind}.{key}={value}" for key, value in (("time_limit", 120), ("planning_time", 30)) if key in fields]
    return out


class Episodes:
    """Runs episodes through the CLI once per (row, seed, thread setting) and keeps their files."""

    def __init__(self, root: Path, cli: Callable[..., Any]) -> None:
        self.root, self.cli, self.runs = root, cli, {}

    def run(self, overrides: dict[str, str], backends: dict[str, str], seed: int, one_thread: bool = False) -> dict:
        key = (row_id(overrides), seed, one_thread)
        if key not in self.runs:
            run_dir = self.root / f"{len(self.runs):02d}"
            selection = [f"{k}={v}" for k, v in overrides.items()]
            args = [*selection, *SCENE, f"seed={seed}", *EPISODE, *budget_overrides(backends), f"hydra.run.dir={run_dir}"]
            out = self.cli("tcf", *args, timeout=900, env=ONE_THREAD if one_thread else FIRST_RUN)
            assert out.returncode == 0, out.stderr[-3000:]
            summary = json.loads((run_dir / "summary.json").read_text())
            trace = json.loads((run_dir / "trace.json").read_text())
            assert {k: trace["meta"]["backends"].get(k) for k in backends} == backends
            assert summary["iterations"] >= 1 and trace["iterations"], summary
            self.runs[key] = {"summary": without_wall_clock(summary), "trace": without_wall_clock(trace)}
        return self.runs[key]


@pytest.fixture(scope="module")
def episodes(tmp_path_factory: pytest.TempPathFactory, tcf_cli_module: Callable[..., Any]) -> Episodes:
    return Episodes(tmp_path_factory.mktemp("determinism"), tcf_cli_module)


@pytest.mark.parametrize(("overrides", "backends"), [_param(*row) for row in ROWS])
def test_same_seed_same_episode(overrides: dict[str, str], backends: dict[str, str], episodes: Episodes) -> None:
    first = episodes.run(overrides, backends, SEED)
    second = episodes.run(overrides, backends, SEED, one_thread=True)
    diff = differences(first["summary"], second["summary"])
    again = f"between two runs of seed {SEED} (the second with one thread and another PYTHONHASHSEED)"
    assert not diff, f"summary.json differs {again}:\n" + "\n".join(diff)
    for k, (a, b) in enumerate(zip(first["trace"]["iterations"], second["trace"]["iterations"])):
        for key in ("objects", "facts", "plan", "decision", "action", "outcome", "status"):
            diff = differences(a.get(key), b.get(key), f"iterations[{k}]/{key}")
            assert not diff, f"trace.json differs at iteration {k} ({key}) {again}:\n" + "\n".join(diff)
    diff = differences(first["trace"], second["trace"])
    assert not diff, f"trace.json differs {again}:\n" + "\n".join(diff)


@pytest.mark.parametrize(("overrides", "backends"), [_param(*row) for row in ROBOT_ROWS])
def test_other_seed_other_episode(overrides: dict[str, str], backends: dict[str, str], episodes: Episodes) -> None:
    """The comparison above can fail: another seed (same scene) changes what is compared."""
    first = episodes.run(overrides, backends, SEED)
    other = episodes.run(overrides, backends, OTHER_SEED)
    assert first["trace"]["meta"]["scene_objects"] == other["trace"]["meta"]["scene_objects"]  # the same scene
    assert differences(first["trace"]["iterations"], other["trace"]["iterations"]), (
        f"seeds {SEED} and {OTHER_SEED} gave the same trace: the seed reaches nothing that is compared"
    )


def test_wall_clock_fields_are_removed_and_nothing_else() -> None:
    record = {"times": {"total": 1.0}, "sim_time": 2.0, "plans": [{"time": 0.1, "cost": 3}], "outcome": {"time": 4}}
    assert without_wall_clock(record) == {"sim_time": 2.0, "plans": [{"cost": 3}], "outcome": {}}
    assert differences({"a": [1, {"b": 2}]}, {"a": [1, {"b": 3}]}) == ["/a[1]/b: '2' != '3'"]


def test_every_backend_is_in_a_row() -> None:
    used = {(k, v) for _, backends in ROWS for k, v in backends.items()}
    registered = {(k, n) for k in KINDS for n in REGISTRY.names(k)}
    assert registered <= used, f"not checked for determinism: {sorted(registered - used)}"
