"""Optimality and speed of the native planner against Fast Downward ``astar(blind())``.

1. Optimality: ``--optimality-states`` seeded random states of 3-10 objects (varied
   clutter, stacks, ik facts, sub-goals) planned by ``native`` and by ``fast_downward``
   (lifted, astar(blind()), the thesis's set-up); a mismatch is a different status or cost
   among the states FD finishes within ``--fd-time-limit``. Every plan is validated with
   :func:`tcf.planning.semantics.validate_plan`. The FD calls run ``--jobs`` at a time.
2. Timing: for each size in ``--sizes``, ``--states`` random states that native does not
   prove unsolvable (at most 500 draws; one it does not solve counts in ``native_unsolved``), each planned
   ``--repeats`` times by native (median per-call wall time, median nodes expanded) and
   once by FD, serially, up to ``--fd-max-objects`` objects; the ratio is FD's median over
   native's on the states FD solved in time.

    .venv/bin/python plugins/tcf-native-planner/benchmarks/bench_native.py \
        [--optimality-states 500] [--sizes 4 8 12 16 20] [--states 5] [--fd-time-limit 20]

The last stdout line is the results as JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from tcf.planning.random_states import random_state
from tcf.planning.semantics import validate_plan
from tcf.registry import get_registry
from tcf.symbolic import PlanResult, SymbolicState


def optimality_state(i: int) -> SymbolicState:
    """State ``i`` of the optimality run: 3-10 objects, densities, stacks, ik facts, sub-goals varied."""
    return random_state(
        3 + i % 8,
        900_000 + i,
        clutter=(0.6, 1.0, 1.5, 2.0, 1.2)[i % 5],
        p_on=(0.0, 0.1, 0.3)[i % 3],
        p_ik=(0.0, 0.1, 0.3)[(i // 3) % 3],
        goal_fraction=(1.0, 1.0, 0.7, 0.4)[(i // 2) % 4],
    )


def checked(state: SymbolicState, result: PlanResult) -> PlanResult:
    """``result``, after checking its plan and cost with the reference semantics."""
    if result.plan is not None:
        assert validate_plan(state, result.plan) == result.cost, result.planner
    return result


def optimality(n_states: int, fd_limit: float, jobs: int) -> dict[str, Any]:
    """Native vs FD on ``n_states`` states: counts of agreements, mismatches and FD timeouts."""
    registry = get_registry()
    native = registry.create("planner", {"name": "native", "time_limit": 60.0})
    fd = registry.create("planner", {"name": "fast_downward", "time_limit": fd_limit})
    states = [optimality_state(i) for i in range(n_states)]
    t0 = time.perf_counter()
    ours = [checked(s, native.plan(s)) for s in states]
    native_s = time.perf_counter() - t0
    with ThreadPoolExecutor(max_workers=jobs) as pool:  # FD runs in subprocesses: threads suffice
        theirs = list(pool.map(lambda s: checked(s, fd.plan(s)), states))
    mismatches, fd_unfinished, solved, unsolvable = [], 0, 0, 0
    for i, (a, b) in enumerate(zip(ours, theirs)):
        if b.status not in ("solved", "unsolvable"):
            fd_unfinished += 1
            continue
        if (a.status, a.cost) != (b.status, b.cost):
            mismatches.append({"index": i, "native": [a.status, a.cost], "fd": [b.status, b.cost]})
        solved += b.status == "solved"
        unsolvable += b.status == "unsolvable"
    return {
        "states": n_states,
        "compared": n_states - fd_unfinished,
        "solved": solved,
        "unsolvable": unsolvable,
        "fd_unfinished": fd_unfinished,
        "mismatches": len(mismatches),
        "mismatch_list": mismatches[:20],
        "native_total_s": native_s,
    }


def timing(sizes: list[int], n_states: int, repeats: int, fd_limit: float, fd_max: int) -> list[dict[str, Any]]:
    """One row per size: native median time and nodes, FD median time where it finished, ratio."""
    registry = get_registry()
    native = registry.create("planner", {"name": "native", "time_limit": 60.0})
    fd = registry.create("planner", {"name": "fast_downward", "time_limit": fd_limit})
    native.plan(random_state(3, 0))
    fd.plan(random_state(3, 0))  # warm-up: imports, file caches
    rows = []
    for n in sizes:
        states, seed = [], 10_000 + 1000 * n
        # the loop's workload is solvable (deadlocks end in sub-goals): states native proves
        # unsolvable are drawn again, at most 500 draws; one it does not finish stays (a timeout)
        while len(states) < n_states and seed < 10_500 + 1000 * n:
            state = random_state(n, seed)
            seed += 1
            if native.plan(state).status != "unsolvable":
                states.append(state)
        per_state, nodes, fd_times, paired_native = [], [], [], []
        timeouts = 0
        for state in states:
            walls = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                result = checked(state, native.plan(state))
                walls.append(time.perf_counter() - t0)
            per_state.append(statistics.median(walls))
            nodes.append(result.timings["expanded"])
            timeouts += result.status != "solved"
            if n <= fd_max:
                t0 = time.perf_counter()
                other = checked(state, fd.plan(state))
                wall = time.perf_counter() - t0
                if other.status == "solved":
                    assert other.cost == result.cost, (n, other.cost, result.cost)
                    fd_times.append(wall)
                    paired_native.append(per_state[-1])
        if not states:
            print(f"{n:>4} no state in 500 draws", flush=True)
            continue
        native_med = statistics.median(per_state)
        fd_med = statistics.median(fd_times) if fd_times else None
        ratio = fd_med / statistics.median(paired_native) if fd_times else None
        rows.append(
            {
                "objects": n,
                "states": len(states),
                "native_median_s": native_med,
                "native_max_s": max(per_state),
                "native_unsolved": timeouts,
                "nodes_expanded_median": statistics.median(nodes),
                "fd_finished": len(fd_times) if n <= fd_max else None,
                "fd_median_s": fd_med,
                "speedup": ratio,
            }
        )
        row = rows[-1]
        fd_text = "-" if fd_med is None else f"{fd_med:.3f}"
        done = "skipped" if n > fd_max else f"{len(fd_times)}/{len(states)}"
        speed = "-" if ratio is None else f"{ratio:.0f}x"
        print(
            f"{n:>4} {len(states):>6} {native_med * 1000:>12.2f} {row['native_max_s'] * 1000:>10.2f} "
            f"{row['nodes_expanded_median']:>8.0f} {done:>9} {fd_text:>10} {speed:>8}",
            flush=True,
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--optimality-states", type=int, default=500)
    parser.add_argument("--sizes", type=int, nargs="+", default=[4, 8, 12, 16, 20])
    parser.add_argument("--states", type=int, default=5, help="solvable states per size (timing)")
    parser.add_argument("--repeats", type=int, default=5, help="native calls per state")
    parser.add_argument("--fd-time-limit", type=float, default=20.0)
    parser.add_argument("--fd-max-objects", type=int, default=16, help="no FD timing above this size")
    parser.add_argument("--jobs", type=int, default=2, help="parallel FD calls in the optimality run")
    args = parser.parse_args()

    results: dict[str, Any] = {"command": "bench_native"}
    if args.optimality_states > 0:
        opt = optimality(args.optimality_states, args.fd_time_limit, args.jobs)
        results["optimality"] = opt
        print(
            f"optimality: {opt['states']} states, {opt['compared']} compared ({opt['solved']} solved, "
            f"{opt['unsolvable']} unsolvable), FD unfinished {opt['fd_unfinished']}, "
            f"mismatches {opt['mismatches']}, native total {opt['native_total_s']:.2f} s",
            flush=True,
        )
    if args.sizes:
        print(
            f"{'n':>4} {'states':>6} {'native ms':>12} {'max ms':>10} {'nodes':>8} "
            f"{'fd done':>9} {'fd s':>10} {'fd/nat':>8}"
        )
        results["timing"] = timing(args.sizes, args.states, args.repeats, args.fd_time_limit, args.fd_max_objects)
    print(json.dumps(results))


if __name__ == "__main__":
    main()
