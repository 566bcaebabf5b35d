"""Per-call planning time of the planner backends on seeded random table states.

For 4, 8 and 12 objects (``--sizes``), ``--states`` random states each (the fact densities
of :mod:`tcf.planning.random_states`) are planned ``--repeats`` times by every planner
configuration; the table shows the median and the 90th percentile of the wall time of one
``plan()`` call, the medians of its parts (translator, search, the rest of the planner
subprocess: interpreter start-ups and process spawning; Python outside the subprocess)
and the subprocess's share of the call. The thesis reports under 0.5 s per plan.

    .venv/bin/python plugins/tcf-fast-downward/benchmarks/bench_planning.py [--sizes 4 8 12] [--quick]

Only solvable states are timed unless ``--include-unsolvable``. The last stdout line is the
results as JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from typing import Any

from tcf.planning.random_states import random_state
from tcf.planning.semantics import validate_plan
from tcf.registry import get_registry
from tcf.symbolic import SymbolicState

CONFIGS: dict[str, dict[str, Any]] = {
    "fd lifted blind (thesis)": {"name": "fast_downward"},
    "fd grounded blind": {"name": "fast_downward", "grounded": True},
    "fd strips lmcut": {"name": "fast_downward", "strips": True, "search": "astar(lmcut())"},
    "up fast-downward blind": {"name": "unified_planning", "engine": "fast-downward"},
}


def quantile(values: list[float], q: float) -> float:
    """The q-quantile (nearest rank) of ``values``."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


def pick_states(sizes: list[int], states: int, include_unsolvable: bool) -> dict[int, list[SymbolicState]]:
    """``states`` random states per size; only solvable ones unless ``include_unsolvable``.

    The loop plans solvable states almost always (a deadlock ends in sub-goals, Sec. 3.5),
    while a third to two thirds of the random states are deadlocks, whose exhaustive proof
    is another workload; solvability is checked with the fast optimal strips/lmcut encoding.
    """
    checker = get_registry().create("planner", {**CONFIGS["fd strips lmcut"], "time_limit": 60.0})
    picked: dict[int, list[SymbolicState]] = {}
    for n in sizes:
        picked[n] = []
        seed = 10_000 + 1000 * n
        while len(picked[n]) < states:
            state = random_state(n, seed)
            seed += 1
            if include_unsolvable or checker.plan(state).status == "solved":
                picked[n].append(state)
    return picked


def median_of(calls: list[dict[str, float]], key: str) -> float | None:
    """The median of ``key`` over the calls that report it."""
    values = [c[key] for c in calls if key in c]
    return statistics.median(values) if values else None


def bench(
    config: dict[str, Any], picked: dict[int, list[SymbolicState]], repeats: int, time_limit: float
) -> list[dict]:
    """One row per size: statuses and time statistics of every call."""
    registry = get_registry()
    planner = registry.create("planner", {**config, "time_limit": time_limit})
    planner.plan(random_state(3, 0))  # warm-up: imports, caches
    rows = []
    for n, states in picked.items():
        calls: list[dict[str, float]] = []
        statuses: dict[str, int] = {}
        for state in states:
            for _ in range(repeats):
                t0 = time.perf_counter()
                result = planner.plan(state)
                wall = time.perf_counter() - t0
                if result.plan is not None:
                    assert validate_plan(state, result.plan) == result.cost
                statuses[result.status] = statuses.get(result.status, 0) + 1
                calls.append({"wall": wall, **getattr(result, "timings", {})})
        walls = [c["wall"] for c in calls]

        share = [c["subprocess"] / c["wall"] for c in calls if "subprocess" in c and c["wall"] > 0]
        rows.append(
            {
                "objects": n,
                "calls": len(calls),
                "statuses": statuses,
                "median_s": statistics.median(walls),
                "p90_s": quantile(walls, 0.9),
                "max_s": max(walls),
                "translate_s": median_of(calls, "translate"),
                "search_s": median_of(calls, "search"),
                "overhead_s": median_of(calls, "overhead"),
                "python_s": median_of(calls, "python"),
                "subprocess_share": statistics.median(share) if share else None,
            }
        )
    return rows


def fmt(value: float | None, scale: float = 1.0, digits: int = 3) -> str:
    return "-" if value is None else f"{value * scale:.{digits}f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[4, 8, 12])
    parser.add_argument("--states", type=int, default=5, help="random states per size")
    parser.add_argument("--repeats", type=int, default=3, help="calls per state")
    parser.add_argument("--time-limit", type=float, default=30.0, help="planner.time_limit (s)")
    parser.add_argument("--planners", nargs="+", default=list(CONFIGS), choices=list(CONFIGS), metavar="NAME")
    parser.add_argument("--include-unsolvable", action="store_true", help="keep deadlocked random states too")
    parser.add_argument("--quick", action="store_true", help="2 states, 1 repeat, sizes 4 8")
    args = parser.parse_args()
    if args.quick:
        args.states, args.repeats, args.sizes = 2, 1, [4, 8]
    picked = pick_states(args.sizes, args.states, args.include_unsolvable)

    installed = set(get_registry().names("planner"))
    results: dict[str, list[dict]] = {}
    header = (
        f"{'planner':<26} {'n':>3} {'calls':>5} {'solved/unsolv/timeout':>21} {'median s':>9} {'p90 s':>7} "
        f"{'max s':>7} {'transl s':>8} {'search s':>8} {'spawn s':>8} {'py ms':>6} {'subproc':>7}"
    )
    print(header)
    print("-" * len(header))
    for label in args.planners:
        config = CONFIGS[label]
        if config["name"] not in installed:
            print(f"{label:<26} not installed", file=sys.stderr)
            continue
        results[label] = bench(config, picked, args.repeats, args.time_limit)
        for row in results[label]:
            st = row["statuses"]
            counts = f"{st.get('solved', 0)}/{st.get('unsolvable', 0)}/{st.get('timeout', 0)}"
            share = "-" if row["subprocess_share"] is None else f"{100 * row['subprocess_share']:.0f}%"
            print(
                f"{label:<26} {row['objects']:>3} {row['calls']:>5} {counts:>21} {fmt(row['median_s']):>9} "
                f"{fmt(row['p90_s']):>7} {fmt(row['max_s']):>7} {fmt(row['translate_s']):>8} {fmt(row['search_s']):>8} "
                f"{fmt(row['overhead_s']):>8} {fmt(row['python_s'], 1000, 1):>6} {share:>7}",
                flush=True,
            )
    print(json.dumps({"command": "bench_planning", "states": args.states, "repeats": args.repeats, "results": results}))


if __name__ == "__main__":
    main()
