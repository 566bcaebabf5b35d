"""``tcf-bench bench=planning``: per-call planning time of every planner on the same states.

For each size, ``states`` seeded random solvable states (``tcf.planning.random_states``, the
loop's workload: solvable, since deadlocks end in sub-goals) are planned by every planner
in ``planners``, in the same run: ``repeats`` calls each for in-process planners and one for
subprocess planners up to ``subprocess_max_objects``. Reported per planner and size: the
median wall-clock time per call (the subprocess included: it is what the loop pays), the
median nodes expanded where the planner reports them, how many calls finished within
``time_limit``, and the ratio of the ``baseline`` planner's median to each planner's on the
states both solved. Every plan is validated by the reference semantics and every solved
cost must equal the others' (optimal planners).
"""

from __future__ import annotations

import logging
import statistics
import time
from dataclasses import dataclass, field
from typing import Any, List

from omegaconf import DictConfig

from tcf.bench.common import format_table
from tcf.errors import TcfError
from tcf.planning.random_states import random_state
from tcf.planning.semantics import validate_plan
from tcf.registry import BuildContext, get_registry

log = logging.getLogger("tcf.bench")
IN_PROCESS = ("native",)


@dataclass
class PlanningBenchConfig:
    """Sizes, states, planners and limits of the planning benchmark."""

    name: str = "planning"
    sizes: List[int] = field(default_factory=lambda: [4, 8, 12, 16, 20])
    states: int = 5
    repeats: int = 3  # calls per state for in-process planners
    planners: List[str] = field(default_factory=lambda: ["native", "fast_downward", "unified_planning"])
    baseline: str = "fast_downward"
    reference: str = "native"  # picks the solvable states; must be installed
    time_limit: float = 20.0  # s per call
    subprocess_max_objects: int = 16  # larger states are not given to subprocess planners
    seed: int = 10_000


def _call(planner: Any, state: Any, repeats: int) -> tuple[float, Any]:
    walls, result = [], None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        result = planner.plan(state)
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), result


def run(cfg: DictConfig, bench: PlanningBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the JSON-ready figures (seconds, counts)."""
    registry = get_registry()
    names = list(dict.fromkeys([bench.reference, *bench.planners]))
    planners = {n: registry.create("planner", {"name": n, "time_limit": bench.time_limit}, BuildContext()) for n in names}
    for p in planners.values():
        p.plan(random_state(3, 0))  # warm-up: imports, file caches
    rows, figures = [], []
    for size in bench.sizes:
        states, seed = [], bench.seed + 1000 * size
        while len(states) < bench.states:
            state = random_state(size, seed)
            seed += 1
            if planners[bench.reference].plan(state).status == "solved":
                states.append(state)
        times: dict[str, list[float | None]] = {n: [] for n in names}
        nodes: dict[str, list[float]] = {n: [] for n in names}
        for state in states:
            costs = set()
            for name, planner in planners.items():
                if name not in IN_PROCESS and size > bench.subprocess_max_objects:
                    times[name].append(None)
                    continue
                wall, result = _call(planner, state, bench.repeats if name in IN_PROCESS else 1)
                if result.status != "solved":
                    times[name].append(None)
                    continue
                validate_plan(state, result.plan)
                costs.add(result.cost)
                times[name].append(wall)
                if "expanded" in result.timings:
                    nodes[name].append(result.timings["expanded"])
            if len(costs) > 1:
                raise TcfError(f"planners disagree on the optimal cost of a {size}-object state: {sorted(costs)}")
        base = times.get(bench.baseline, [])
        for name in names:
            done = [t for t in times[name] if t is not None]
            paired = [(b, t) for b, t in zip(base, times[name]) if b is not None and t is not None]
            ratio = (statistics.median(b for b, _ in paired) / statistics.median(t for _, t in paired)) if paired else None
            entry = {
                "planner": name,
                "objects": size,
                "states": len(states),
                "finished": len(done),
                "median_s": statistics.median(done) if done else None,
                "nodes_expanded_median": statistics.median(nodes[name]) if nodes[name] else None,
                f"speedup_vs_{bench.baseline}": ratio,
            }
            figures.append(entry)
            skipped = name not in IN_PROCESS and size > bench.subprocess_max_objects
            entry["finished"] = None if skipped else entry["finished"]
            rows.append([name, size, "skipped" if skipped else f"{len(done)}/{len(states)}",
                         "-" if entry["median_s"] is None else entry["median_s"] * 1000,
                         "-" if entry["nodes_expanded_median"] is None else entry["nodes_expanded_median"],
                         "-" if ratio is None else f"{ratio:.0f}x"])
        log.info("bench planning: %d objects done", size)
    table = format_table(["planner", "objects", "finished", "median ms", "nodes", f"vs {bench.baseline}"], rows)
    return {"table": f"time limit {bench.time_limit} s per call; subprocess planners up to "
                     f"{bench.subprocess_max_objects} objects\n" + table,
            "figures": {"planning": figures}}
