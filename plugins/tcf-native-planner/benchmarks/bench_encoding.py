"""CPU seconds of grounding and of the native planner's whole encoding per state size.

For each size in ``--sizes`` a dense seeded state (``random_state(n, 0, clutter=3.0)``) is
grounded (:meth:`tcf.domain.Domain.ground`) and encoded (:class:`tcf_native_planner.planner.Encoding`,
which grounds too) with the caches emptied before each call; medians of ``--repeats`` calls
(one above 100 objects), ``time.process_time`` seconds.

    .venv/bin/python plugins/tcf-native-planner/benchmarks/bench_encoding.py [--sizes 20 40 60 100] [--repeats 3]

One line per size, then the results as JSON on the last stdout line.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from tcf.planning.random_states import random_state
from tcf_native_planner import planner as native


def measure(n: int, repeats: int) -> dict[str, float]:
    """Median CPU seconds of grounding and of encoding a dense ``n``-object state."""
    state = random_state(n, 0, clutter=3.0)
    domain = state.planning_domain
    ground, encode = [], []
    for _ in range(repeats if n <= 100 else 1):
        domain.__dict__.pop("_structures", None)  # the grounding cache (a cached_property)
        native._SKELETONS.clear()
        t = time.process_time()
        domain.ground(list(state.objects))
        ground.append(time.process_time() - t)
        domain.__dict__.pop("_structures", None)
        native._SKELETONS.clear()
        t = time.process_time()
        native.Encoding(state)
        encode.append(time.process_time() - t)
    return {"objects": n, "ground_s": statistics.median(ground), "encoding_s": statistics.median(encode)}


def main() -> None:
    """Print the figures of every size, then all of them as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[20, 40, 60, 100])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rows = []
    for n in args.sizes:
        rows.append(measure(n, args.repeats))
        print(f"{n:4d} objects: ground {rows[-1]['ground_s']:.3f} s, encoding {rows[-1]['encoding_s']:.3f} s", flush=True)
    print(json.dumps({"bench": "native_encoding", "rows": rows}))


if __name__ == "__main__":
    main()
