"""The backend matrix: every registered backend through its kind's contract, and through short
episodes in which every pair of backends of two different kinds runs together.

Names come from the registry at collection time, so a newly registered backend (a third
party's included) goes through the same checks without writing a test. A backend whose
plugin is broken fails here; one that is not installed is not registered and so not
collected.

- Contracts (``tcf.testing.contracts``), one row per backend: robots, depth sensors (on the
  PyBullet world, the reference renderer), collision checkers and planners, each with its
  registered default config. Segmenters and reachability checkers have no contract suite
  yet; they are covered by the episodes.
- Episodes: ``tcf robot=.. sensor=.. segmenter=.. collision=.. planner=.. reachability=..``
  on two separate boxes, two iterations, one row per combination of a pairwise covering
  array (``tcf.testing.pairwise``) that avoids the pairs of :data:`KNOWN_GAPS`, plus one
  ``xfail(strict=True)`` row per known gap (Dec 2026: 8 rows for 96 combinations, no known gap). Each
  must exit 0, write summary.json and trace.json with the selected backends, act in its
  first iteration (both boxes are free) and put at least one box in the bin.

Every row carries one marker per backend in it (``-m sapien``, ``-m "stereo and ompl"``);
the episodes are also ``slow`` and ``render`` (``-m "not slow"`` keeps the contracts only).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable, Iterator

import pytest
import yaml

from tcf.registry import BuildContext, Registry, discover
from tcf.testing.contracts import CollisionContract, PlannerContract, RobotContract, SensorContract
from tcf.testing.pairwise import (
    marker_name,
    pairwise_rows,
    row_id,
    row_marks,
    row_with,
    uncovered_pairs,
    unused_values,
)

REGISTRY = discover()
ROBOTS = REGISTRY.names("robot")
SENSORS = REGISTRY.names("sensor")
COLLISIONS = REGISTRY.names("collision")
PLANNERS = REGISTRY.names("planner")

#: the kinds an episode combines (strategies are decision logic, not backends: tests/test_strategies_*)
MATRIX_KINDS = ("robot", "sensor", "segmenter", "collision", "planner", "reachability")


def matrix_factors(registry: Registry) -> dict[str, list[str]]:
    """kind -> registered names, for the kinds of :data:`MATRIX_KINDS` that have a backend."""
    return {k: registry.names(k) for k in MATRIX_KINDS if registry.names(k)}


FACTORS = matrix_factors(REGISTRY)


class KnownGap(AssertionError):
    """A row ran but put no box in the bin, because of a pair listed in :data:`KNOWN_GAPS`."""


#: pairs of backends that run together but do not work together yet -> why (the fix)
KNOWN_GAPS: dict[tuple[tuple[str, str], tuple[str, str]], str] = {
    # (("robot", "sapien"), ("sensor", "stereo")) was here until tcf-sapien got tcf.textures'
    # procedural textures (robot.textures): stereo now finds depth on SAPIEN as on PyBullet.
}


def _gaps(row: dict[str, str]) -> list[str]:
    items = set(row.items())
    return [why for (a, b), why in KNOWN_GAPS.items() if a in items and b in items]


#: the registered pairs of :data:`KNOWN_GAPS`, ordered as the factors
GAPS = [
    (a, b) if list(FACTORS).index(a[0]) < list(FACTORS).index(b[0]) else (b, a)
    for a, b in KNOWN_GAPS
    if a[1] in FACTORS.get(a[0], ()) and b[1] in FACTORS.get(b[0], ())
]
#: the episodes: a pairwise covering array without the known gaps, then one row per gap
COVERING = pairwise_rows(FACTORS, avoid=GAPS)
ROWS = COVERING + [row_with(gap, COVERING) for gap in GAPS]


def _create(kind: str, name: str, seed: int = 0) -> Any:
    return REGISTRY.create(kind, REGISTRY.get(kind, name).config(), BuildContext(seed=seed))


def _params(kind: str, names: list[str], robot: str | None = None) -> list[Any]:
    """One ``pytest.param`` per backend name (the id), marked with it and the ``robot`` it runs on."""
    return [pytest.param(n, marks=row_marks({kind: n, **({"robot": robot} if robot else {})}), id=n) for n in names]


# --- contracts -----------------------------------------------------------------------------
@pytest.mark.render
class TestEveryRobot(RobotContract):
    @pytest.fixture(params=_params("robot", ROBOTS))
    def robot(self, request: pytest.FixtureRequest) -> Iterator[Any]:
        backend = _create("robot", request.param)
        yield backend
        backend.close()


@pytest.fixture(scope="module")
def reference_world() -> Iterator[Any]:
    if "pybullet" not in ROBOTS:
        pytest.skip("the sensor matrix renders with the pybullet robot backend: pip install -e plugins/tcf-pybullet")
    world = _create("robot", "pybullet")
    yield world
    world.close()


@pytest.mark.render
class TestEverySensor(SensorContract):
    @pytest.fixture(params=_params("sensor", SENSORS, robot="pybullet"))
    def sensor_name(self, request: pytest.FixtureRequest) -> str:
        return request.param

    @pytest.fixture
    def robot(self, reference_world: Any) -> Any:
        return reference_world

    @pytest.fixture
    def sensor_factory(self, sensor_name: str) -> Callable[[int], Any]:
        return lambda seed: _create("sensor", sensor_name, seed)


class TestEveryCollisionChecker(CollisionContract):
    @pytest.fixture(params=_params("collision", COLLISIONS))
    def checker(self, request: pytest.FixtureRequest) -> Any:
        return _create("collision", request.param)


class TestEveryPlanner(PlannerContract):
    """The planner contract needs optimal planners: every registered planner's default config is."""

    @pytest.fixture(params=_params("planner", PLANNERS))
    def planner(self, request: pytest.FixtureRequest) -> Any:
        return _create("planner", request.param)


def test_the_matrix_covers_the_shipped_backends() -> None:
    """The backends this repository ships are registered (so the matrix runs them)."""
    shipped = {
        "robot": {"pybullet", "sapien"},
        "sensor": {"kinect", "stereo"},
        "segmenter": {"euclidean", "lccp"},
        "collision": {"coal", "fcl"},
        "planner": {"fast_downward", "native", "unified_planning"},
        "reachability": {"ik", "ompl"},
    }
    for kind, names in shipped.items():
        assert names <= set(FACTORS.get(kind, ())), f"{kind} backends registered: {FACTORS.get(kind)}"


# --- the pairwise covering array -----------------------------------------------------------
def _synthetic_registry() -> Registry:
    """A registry of made-up backends (3 robots, 1 sensor, 4 planners, ...; one odd name)."""
    from dataclasses import make_dataclass

    registry = Registry()
    sizes = {"robot": 3, "sensor": 1, "segmenter": 2, "collision": 3, "planner": 4, "reachability": 2}
    for kind, n in sizes.items():
        for i in range(n):
            name = f"{kind}-{i}" if i == 2 else f"{kind}{i}"
            cfg = make_dataclass(f"Cfg{i}", [("name", str, name)])
            registry.add(kind, name, factory="nowhere:create", config=cfg)
    return registry


@pytest.mark.parametrize("registry", [REGISTRY, _synthetic_registry()], ids=["registered", "synthetic"])
def test_pairwise_rows_cover_every_pair(registry: Registry) -> None:
    factors = matrix_factors(registry)
    rows = pairwise_rows(factors)
    assert not uncovered_pairs(rows, factors)
    assert not unused_values(rows, factors)
    for row in rows:
        assert list(row) == list(factors) and all(row[k] in factors[k] for k in factors), row
    product = 1
    for names in factors.values():
        product *= len(names)
    largest = sorted((len(v) for v in factors.values()), reverse=True)
    assert largest[0] * largest[1] <= len(rows) < product  # above the lower bound, below the full product
    assert pairwise_rows(factors) == rows  # deterministic: stable test ids
    assert len({row_id(r) for r in rows}) == len(rows)


def test_the_matrix_covers_every_pair_once_outside_the_known_gaps() -> None:
    """Every pair of registered backends runs in a row that is expected to pass, but the gaps,
    which run in one (xfail) row each."""
    assert COVERING == pairwise_rows(matrix_factors(discover()), avoid=GAPS)
    assert uncovered_pairs(COVERING, FACTORS) == set(GAPS)
    assert not uncovered_pairs(ROWS, FACTORS) and not unused_values(ROWS, FACTORS)
    assert not any(_gaps(row) for row in COVERING)
    assert [row for row in ROWS if _gaps(row)] == ROWS[len(COVERING):]


def test_pairwise_rows_avoid_pairs() -> None:
    factors = matrix_factors(_synthetic_registry())
    avoid = [(("robot", "robot0"), ("planner", "planner1")), (("planner", "planner0"), ("collision", "collision-2")),
             (("reachability", "reachability1"), ("segmenter", "segmenter0"))]  # fmt: skip
    rows = pairwise_rows(factors, avoid=avoid)
    ordered = {(a, b) if list(factors).index(a[0]) < list(factors).index(b[0]) else (b, a) for a, b in avoid}
    assert uncovered_pairs(rows, factors) == ordered
    assert not unused_values(rows, factors)
    gap_row = row_with(avoid[0], rows)
    assert gap_row["robot"] == "robot0" and gap_row["planner"] == "planner1"
    with pytest.raises(ValueError, match="no sensor completes the row"):
        pairwise_rows({"robot": ["a"], "sensor": ["x"], "planner": ["p"]}, avoid=[(("robot", "a"), ("sensor", "x"))])


def test_uncovered_pairs_finds_a_missing_pair() -> None:
    """The check the coverage test relies on does detect a gap (so that test can fail)."""
    factors = {"robot": ["a", "b"], "sensor": ["x", "y"], "planner": ["p"]}
    rows = pairwise_rows(factors)
    assert len(rows) == 4 and not uncovered_pairs(rows, factors)
    dropped = rows[0]
    assert uncovered_pairs(rows[1:], factors) == {(("robot", dropped["robot"]), ("sensor", dropped["sensor"]))}
    assert unused_values([], factors) == {(k, v) for k, vs in factors.items() for v in vs}


def test_pairwise_rows_edge_cases() -> None:
    assert pairwise_rows({}) == []
    assert pairwise_rows({"robot": ["a", "b"]}) == [{"robot": "a"}, {"robot": "b"}]
    assert pairwise_rows({"robot": ["a"], "sensor": ["x"]}) == [{"robot": "a", "sensor": "x"}]
    with pytest.raises(ValueError, match="kind 'sensor' has no names"):
        pairwise_rows({"robot": ["a"], "sensor": []})
    with pytest.raises(ValueError, match="repeats a name"):
        pairwise_rows({"robot": ["a", "a"]})


def test_row_ids_and_marks() -> None:
    row = {"robot": "sapien", "sensor": "stereo", "planner": "fast_downward"}
    assert row_id(row) == "robot=sapien-sensor=stereo-planner=fast_downward"
    assert [m.name for m in row_marks(row)] == ["sapien", "stereo", "fast_downward"]
    assert marker_name("my-robot") == "my_robot" and marker_name("3d") == "_3d"


# --- episodes ------------------------------------------------------------------------------
# Two boxes apart on the thesis table: each one can be grasped into the bin on its own, so
# every combination has a feasible action in its first iteration.
TWO_BOXES = {
    "name": "matrix_two_boxes",
    "generator": "fixed",
    "objects": [
        {"name": "red_box", "shape": "box", "size": [0.05, 0.05, 0.06], "position": [0.50, -0.12, 0.03],
         "color": [0.85, 0.15, 0.15, 1.0], "mass": 0.1},
        {"name": "green_box", "shape": "box", "size": [0.08, 0.045, 0.05], "position": [0.58, 0.12, 0.025],
         "rpy": [0.0, 0.0, 0.5], "color": [0.15, 0.7, 0.2, 1.0], "mass": 0.15},
    ],
}  # fmt: skip
EPISODE = ("loop.max_iterations=2", "loop.images=false", "output.images=false", "output.cloud=false", "seed=0")


@pytest.fixture(scope="module")
def two_boxes(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("matrix") / "two_boxes.yaml"
    path.write_text(yaml.safe_dump(TWO_BOXES, sort_keys=False))
    return path



def _episode_param(row: dict[str, str]) -> Any:
    marks = row_marks(row)
    if _gaps(row):
        # strict: once the gap is fixed the row passes and fails as XPASS: remove the entry then.
        marks.append(pytest.mark.xfail(strict=True, raises=KnownGap, reason="; ".join(_gaps(row))))
    return pytest.param(row, marks=marks, id=row_id(row))


@pytest.mark.slow
@pytest.mark.render
@pytest.mark.parametrize("row", [_episode_param(row) for row in ROWS])
def test_episode(row: dict[str, str], two_boxes: Path, tmp_path: Path, tcf_cli: Callable[..., Any]) -> None:
    run_dir = tmp_path / "run"
    selection = [f"{kind}={name}" for kind, name in row.items()]
    out = tcf_cli("tcf", *selection, f"scene.file={two_boxes}", *EPISODE, f"hydra.run.dir={run_dir}", timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    summary = json.loads((run_dir / "summary.json").read_text())
    trace = json.loads((run_dir / "trace.json").read_text())
    assert {k: trace["meta"]["backends"].get(k) for k in row} == row  # the selected backends ran
    assert summary["objects_initial"] == 2 and 1 <= summary["iterations"] <= 2, summary
    its = trace["iterations"]
    assert len(its) == summary["iterations"]
    decided = [r for r in its if r.get("decision") and r["decision"].get("status")]
    assert decided, f"no iteration reached a decision: {[r['status'] for r in its]}"
    # Both boxes are free: the first iteration has a feasible action, and it is executed.
    first = its[0]
    assert first["decision"]["status"] == "feasible" and first["status"] == "acted", (
        first["status"], first["decision"].get("message"), first["objects"],
    )  # fmt: skip
    assert first["outcome"]["kind"] in ("grasp", "push") and first["outcome"]["trajectories"]
    assert sum(summary["actions"].values()) >= 1
    # ... and at least one of the two boxes reaches the bin.
    if summary["objects_removed"] < 1:
        outcomes = [(r["action"], r["outcome"]["result"]) for r in its if r.get("outcome")]
        raise (KnownGap if _gaps(row) else AssertionError)(f"no box reached the bin: {outcomes}")
