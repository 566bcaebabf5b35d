"""The native backend: registration, config errors, limits, timings, workdir."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

from tcf.errors import ConfigError
from tcf.planning.random_states import random_state
from tcf.registry import discover, to_dataclass
from tcf.testing.planner_contract import thesis_fig_4_32_state
from tcf_native_planner.config import NativeConfig
from tcf_native_planner.planner import NativePlanner, create

pytestmark = pytest.mark.native


def hard_state():  # type: ignore[no-untyped-def]
    """A 20-object solvable state that plain uniform-cost search cannot finish quickly."""
    return random_state(20, 100)


def test_entry_point_registers_the_backend() -> None:
    registry = discover(autoload=True)
    spec = registry.get("planner", "native")
    assert spec.factory == "tcf_native_planner.planner:create"
    assert spec.config is NativeConfig
    assert spec.distribution == "tcf-native-planner"
    planner = registry.create("planner", {"name": "native", "heuristic": "grasps"})
    assert isinstance(planner, NativePlanner) and planner.cfg.heuristic == "grasps"


def test_entry_module_imports_nothing_heavy() -> None:
    code = "import sys, tcf_native_planner.plugin; print('tcf_native_planner.planner' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False"]


def test_invalid_config_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="time_limit must be positive"):
        to_dataclass({"name": "native", "time_limit": 0}, NativeConfig)
    with pytest.raises(ConfigError, match="max_nodes must be positive"):
        NativeConfig(max_nodes=0)
    with pytest.raises(ConfigError, match="heuristic 'hmax' is unknown"):
        NativeConfig(heuristic="hmax")


def test_time_limit_is_honoured() -> None:
    planner = create(NativeConfig(time_limit=0.3, heuristic="zero", prune=False, max_nodes=10**9))
    t0 = time.perf_counter()
    result = planner.plan(hard_state())
    assert result.status == "timeout" and result.plan is None
    assert time.perf_counter() - t0 < 1.0
    assert "planner.time_limit" in result.output


def test_node_limit_is_honoured() -> None:
    result = create(NativeConfig(max_nodes=5, heuristic="zero", prune=False)).plan(hard_state())
    assert result.status == "timeout" and "max_nodes=5" in result.output
    assert result.timings["expanded"] == 5


def test_timings_and_trace_fields() -> None:
    result = create(NativeConfig()).plan(thesis_fig_4_32_state())
    assert result.status == "solved" and result.cost == 6
    assert set(result.timings) >= {"encode", "search", "total", "expanded", "generated"}
    assert result.timings["expanded"] >= 1 and result.timings["generated"] >= result.timings["expanded"]
    assert result.time == result.timings["total"]


def test_workdir_gets_the_pddl_and_a_log(tmp_path: Path) -> None:
    result = create(NativeConfig()).plan(thesis_fig_4_32_state(), workdir=tmp_path)
    log = (tmp_path / "planner.log").read_text()
    assert "solved" in log and result.plan[0] in log
    assert "(:action push" in (tmp_path / "domain.pddl").read_text()


def test_twenty_objects_solved_optimally_fast() -> None:
    from tcf.planning.semantics import validate_plan

    state = hard_state()
    result = create(NativeConfig()).plan(state)
    assert result.status == "solved" and validate_plan(state, result.plan) == result.cost
    unpruned = create(NativeConfig(prune=False, time_limit=60)).plan(random_state(10, 3))
    pruned = create(NativeConfig()).plan(random_state(10, 3))
    assert (pruned.status, pruned.cost) == (unpruned.status, unpruned.cost)


def test_the_clock_is_read_while_the_atoms_are_indexed() -> None:
    """A dense state's encoding builds ~n^2 atoms before its first mask (240k at 200 objects,
    most of a second): the clock is read once per first argument of every predicate and once
    per chunk of the bit index, not only per ground action (issue 21: ``time_limit`` overshot)."""
    from tcf_native_planner import planner as native

    class Counting(native._Clock):
        __slots__ = ("reads",)

        def __init__(self) -> None:
            super().__init__()
            self.reads = 0

        def tick(self) -> None:
            self.reads += 1

    state = random_state(30, 0, clutter=3.0)
    domain = state.planning_domain
    objects = list(state.objects)
    native._SKELETONS.clear()
    ground = domain.ground(objects)  # cached: the encoding's own grounding reads no clock below
    clock = Counting()
    enc = native.Encoding(state, clock)
    first_args = sum(len(domain.values(p.types[0], objects)) for p in domain.predicates.values() if p.name != "removed")
    chunks = -(-len(enc.atoms) // native._CHUNK)
    masks = len(ground) + len(ground)  # the masks and the deleters: one read per ground action each
    assert clock.reads >= first_args + chunks + masks, (clock.reads, first_args, chunks, masks)
    reads = []
    domain.ground_atoms(domain.predicates["on"], objects, tick=lambda: reads.append(1))
    assert len(reads) == len(objects)
