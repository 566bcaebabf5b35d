"""``tcf-bench bench=NAME``: the benchmarks (``state``, ``perception``, ``planning``, ``sensors``, ``clearing``, ``soak``, ``segmentation``,
``throughput``, ``decision``).

Each prints a readable table, writes ``bench.json`` and ``bench.md`` to the run directory,
and prints one JSON object with its figures as the last line of stdout. Every benchmark's
parameters are a config group option (``bench.sizes=[4,8]``, ``bench.repetitions=3``).
"""

from __future__ import annotations

import importlib
import json
import logging
import sys
import time

from omegaconf import DictConfig

from tcf.app import emit_result, hydra_app, run_dir_of_job
from tcf.errors import ConfigError
from tcf.registry import to_dataclass

log = logging.getLogger("tcf")
BENCHES = {
    "state": "tcf.bench.state:StateBenchConfig",
    "perception": "tcf.bench.perception:PerceptionBenchConfig",
    "planning": "tcf.bench.planning:PlanningBenchConfig",
    "sensors": "tcf.bench.sensors:SensorsBenchConfig",
    "clearing": "tcf.bench.clearing:ClearingBenchConfig",
    "soak": "tcf.bench.soak:SoakBenchConfig",
    "segmentation": "tcf.bench.segmentation:SegmentationBenchConfig",
    "throughput": "tcf.bench.throughput:ThroughputBenchConfig",
    "decision": "tcf.bench.decision:DecisionBenchConfig",
}


def _schema(name: str) -> type:
    module, _, attr = BENCHES[name].partition(":")
    return getattr(importlib.import_module(module), attr)


def register_bench_configs() -> None:
    """Store every benchmark's config dataclass in Hydra's ``bench`` group."""
    from hydra.core.config_store import ConfigStore

    for name in BENCHES:
        ConfigStore.instance().store(group="bench", name=name, node=_schema(name))


def bench_task(cfg: DictConfig) -> dict:
    """Run the selected benchmark and report it."""
    name = cfg.bench.name
    if name not in BENCHES:
        raise ConfigError(f"unknown benchmark {name!r}", f"use bench=one of {', '.join(BENCHES)}")
    run_dir = run_dir_of_job()
    module = importlib.import_module(BENCHES[name].split(":")[0])
    t0 = time.perf_counter()
    out = module.run(cfg, to_dataclass(cfg.bench, _schema(name)))
    seconds = time.perf_counter() - t0
    sys.stdout.write(out["table"] + "\n")
    (run_dir / "bench.md").write_text(f"# tcf-bench bench={name}\n\n```\n{out['table']}\n```\n")
    result = {"command": "tcf-bench", "bench": name, **out["figures"], "seconds": round(seconds, 2),
              "run_dir": str(run_dir.resolve())}
    (run_dir / "bench.json").write_text(json.dumps(result, indent=2, default=str) + "\n")
    emit_result(result)
    return result


_app = hydra_app(bench_task, config_name="bench", prog="tcf-bench")


def main() -> None:
    """Console entry point of ``tcf-bench``."""
    from tcf.cli.help import answer

    if answer("tcf-bench", "bench", options={"bench": BENCHES}):  # before the benchmarks are imported
        return
    register_bench_configs()
    # `dataset=DIR` is shorthand for `bench.dataset=DIR` (bench=segmentation)
    sys.argv = [sys.argv[0], *(("bench.dataset=" + a[len("dataset="):]) if a.startswith("dataset=") else a
                               for a in sys.argv[1:])]
    _app()


if __name__ == "__main__":
    main()
