"""Benchmark of the collision checkers: time per query on random 30-vertex convex hulls.

Measures, for every installed backend (fcl, coal; coal also unsigned) in the same run on the same seeded pairs
(:func:`tcf.testing.collision_contract.random_convex_pairs`, about half intersecting):

- ``collide`` / ``distance``: one Python call per pair (placement included);
- ``collide_many`` / ``distance_many``: one batch call over all pairs, per pair;
- ``*_static``: the state-generation pattern, one shape moved through 50 poses against 8
  fixed objects (shapes and Pose objects repeat, the shapes stay in the CPU caches), as
  single calls and as batches, per pair. The random pairs touch 4000 distinct shapes per
  backend, so their figures include cache misses.

Each figure is the median over ``--repetitions`` runs (the fastest run is reported beside
it), the backends alternating within every repetition so that they share the machine's
load. Times in microseconds. Prints a table, then, as the last line, one JSON object with
every figure and the load average.

Usage: ``python plugins/tcf-coal/benchmarks/bench_collision.py [--pairs 2000] [--repetitions 9]``
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import statistics
import time
from typing import Any, Callable

import numpy as np

from tcf.errors import PluginError
from tcf.registry import discover
from tcf.testing.collision_contract import random_convex_pairs

# column -> collision config; coal's signed distance runs EPA on every intersecting pair,
# so it is also measured unsigned (0.0 inside, as fcl reports).
BACKENDS: dict[str, dict[str, Any]] = {
    "fcl": {"name": "fcl"},
    "coal": {"name": "coal"},
    "coal_unsigned": {"name": "coal", "signed_distance": False},
}
N_VERTICES = 30
SPREAD = 0.075  # translation range of random_convex_pairs (m): about half the 30-vertex pairs intersect


def _timed(fn: Callable[[], Any]) -> float:
    """Seconds ``fn`` takes, with the garbage collector off (as timeit does)."""
    gc.collect()
    gc.disable()
    try:
        start = time.perf_counter()
        fn()
        return time.perf_counter() - start
    finally:
        gc.enable()


def _workloads(checker: Any, data: list, n_static_poses: int, n_objects: int) -> dict[str, tuple[Callable[[], Any], int]]:
    """name -> (callable, number of pairs it queries)."""
    pairs = [(checker.convex(va), pa, checker.convex(vb), pb) for va, pa, vb, pb in data]
    # One moving shape (the first hull) at several poses against n_objects fixed hulls.
    mover = pairs[0][0]
    objects = [(b, pb) for _, _, b, pb in pairs[:n_objects]]
    poses = [pa for _, pa, _, _ in pairs[:n_static_poses]]
    static = [(mover, p, b, pb) for p in poses for b, pb in objects]
    collide, distance = checker.collide, checker.distance

    def single(query: Callable[..., Any], batch: list) -> Callable[[], None]:
        def run() -> None:
            for a, pa, b, pb in batch:
                query(a, pa, b, pb)

        return run

    return {
        "collide": (single(collide, pairs), len(pairs)),
        "distance": (single(distance, pairs), len(pairs)),
        "collide_many": (lambda: checker.collide_many(pairs), len(pairs)),
        "distance_many": (lambda: checker.distance_many(pairs), len(pairs)),
        "collide_static": (single(collide, static), len(static)),
        "distance_static": (single(distance, static), len(static)),
        "collide_many_static": (lambda: checker.collide_many(static), len(static)),
        "distance_many_static": (lambda: checker.distance_many(static), len(static)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=2000, help="random hull pairs (default 2000)")
    parser.add_argument("--repetitions", type=int, default=9, help="repetitions; figures are medians (default 9)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    registry = discover()
    data = random_convex_pairs(args.pairs, seed=args.seed, n_vertices=N_VERTICES, spread=SPREAD)
    workloads, checkers, skipped = {}, {}, {}
    for name, cfg in BACKENDS.items():
        try:
            checkers[name] = registry.create("collision", dict(cfg))
        except PluginError as exc:
            skipped[name] = exc.one_line()
            continue
        workloads[name] = _workloads(checkers[name], data, n_static_poses=50, n_objects=8)
    if not workloads:
        raise SystemExit(f"no collision backend available: {skipped}")

    # Warm-up (first-call costs), then alternate backends within every repetition.
    for loads in workloads.values():
        for fn, _ in loads.values():
            fn()
    samples: dict[str, dict[str, list[float]]] = {n: {k: [] for k in w} for n, w in workloads.items()}
    for _ in range(args.repetitions):
        for name, loads in workloads.items():
            for key, (fn, count) in loads.items():
                samples[name][key].append(_timed(fn) / count * 1e6)
    medians = {n: {k: statistics.median(v) for k, v in s.items()} for n, s in samples.items()}
    # The fastest repetition is the least disturbed by other processes on a shared machine.
    minima = {n: {k: min(v) for k, v in s.items()} for n, s in samples.items()}

    first = next(iter(checkers.values()))
    shapes = [(first.convex(va), pa, first.convex(vb), pb) for va, pa, vb, pb in data]
    fraction = float(np.mean(first.collide_many(shapes)))
    keys = list(next(iter(medians.values())))
    print(f"collision checkers: {args.pairs} random pairs of {N_VERTICES}-vertex hulls, {fraction:.0%} intersecting; "
          f"{args.repetitions} repetitions, microseconds per pair: median (fastest)")
    print(f"{'query':22s}" + "".join(f"{n:>17s}" for n in medians))
    for key in keys:
        print(f"{key:22s}" + "".join(f"{f'{medians[n][key]:.2f} ({minima[n][key]:.2f})':>17s}" for n in medians))
    for name, reason in skipped.items():
        print(f"skipped {name}: {reason}")
    result = {
        "benchmark": "collision",
        "hull_vertices": N_VERTICES,
        "pairs": args.pairs,
        "repetitions": args.repetitions,
        "seed": args.seed,
        "intersecting_fraction": round(fraction, 4),
        "configs": {n: BACKENDS[n] for n in medians},
        "us_per_pair_median": {n: {k: round(v, 3) for k, v in m.items()} for n, m in medians.items()},
        "us_per_pair_min": {n: {k: round(v, 3) for k, v in m.items()} for n, m in minima.items()},
        "skipped": skipped,
        "load_average_1min": round(os.getloadavg()[0], 2),
        "python": platform.python_version(),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
