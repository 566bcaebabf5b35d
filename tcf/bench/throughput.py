"""``tcf-bench bench=throughput bench.sweep=DIR``: what a clearing sweep costs per episode, to size a cluster.

It reads the finished episodes of a ``bench=clearing`` sweep folder (their ``clearing_job.json``
``resources``, measured on the episode's own process, ``bench.isolate=true``) and reports per
scene size: episodes, median and mean CPU seconds (user + system of the episode's process, the
cost on one core, start-up included), median wall-clock seconds, peak memory, and **episodes
per hour per core** (3600 / median CPU seconds). Episodes that raised are left out (their cost
says nothing about a normal one); episodes cut by a time limit are counted (they cost it).

Then the plan for a sweep of ``bench.plan_episodes_per_size`` episodes at each of
``bench.plan_sizes`` (default: the density experiment, 5 sizes x 120 = 600 episodes): each
planned episode costs what a measured episode of its size cost, in turn (so the plan has the
measured spread and its long episodes); a size that was not measured takes the nearest measured
size's episodes scaled by a power law in the object count fitted to the measured means
(extrapolated beyond them, and said so). Then the total core-hours and the wall-clock on
each of ``bench.cores`` cores, one episode per core at a time, longest first (list scheduling:
the last episodes keep a few cores busy while the others are done).

Measure on the machines the sweep will run on: CPU seconds are per core of *this* machine.
"""

from __future__ import annotations

import heapq
import math
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from omegaconf import DictConfig

from tcf.bench.clearing import job_records
from tcf.bench.common import format_table
from tcf.errors import ConfigError


@dataclass
class ThroughputBenchConfig:
    """The sweep folder to measure, and the sweep to plan."""

    name: str = "throughput"
    sweep: Optional[str] = None  # a bench=clearing sweep folder (hydra.sweep.dir of a tcf-bench -m run)
    plan_sizes: list[int] = field(default_factory=lambda: [3, 5, 7, 9, 12])  # experiment=density's sizes
    plan_episodes_per_size: int = 120  # density: 2 scene sets x 2 strategies x 30 seeds
    cores: list[int] = field(default_factory=lambda: [2, 16, 128])


def episode_costs(sweep_dir: Path) -> dict[int, list[dict[str, float]]]:
    """Per object count, the ``resources`` of every episode of the sweep that did not raise."""
    out: dict[int, list[dict[str, float]]] = {}
    for _, rec in job_records(sweep_dir):
        res = rec.get("resources") or {}
        if rec.get("error") or "cpu_s" not in res:
            continue
        out.setdefault(int(rec["summary"]["objects_initial"]), []).append(res)
    return dict(sorted(out.items()))


def power_model(points: dict[int, float]) -> tuple[float, float]:
    """(c, k) of mean CPU seconds = c * objects ** k, least squares in log-log over the measured sizes.

    A power law, not a line: the cost is iterations (about proportional to the objects) times the
    cost of one (perception and state generation grow with the objects), it stays positive below
    the measured sizes, and one measured size gives k = 1.
    """
    if len(points) == 1:
        (n, cost), = points.items()
        return cost / n, 1.0
    xs, ys = [math.log(n) for n in points], [math.log(c) for c in points.values()]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return math.exp(my - k * mx), k


def planned_costs(costs: dict[int, list[dict[str, float]]], n: int, count: int, k: float) -> list[float]:
    """CPU seconds of ``count`` planned episodes of ``n`` objects: the measured episodes of the nearest
    measured size in turn (their spread, the long tail included), scaled by ``(n / size) ** k``."""
    size = min(costs, key=lambda m: (abs(m - n), -m))
    measured = [r["cpu_s"] for r in costs[size]]
    scale = (n / size) ** k
    return [measured[i % len(measured)] * scale for i in range(count)]


def makespan(costs: list[float], cores: int) -> float:
    """Seconds until ``costs`` (one job per core at a time) are done on ``cores`` cores, longest first."""
    loads = [0.0] * max(1, min(cores, len(costs)))
    heapq.heapify(loads)
    for c in sorted(costs, reverse=True):
        heapq.heappush(loads, heapq.heappop(loads) + c)
    return max(loads) if costs else 0.0


def run(cfg: DictConfig, bcfg: ThroughputBenchConfig) -> dict[str, Any]:
    """Measure the sweep folder and plan the configured sweep."""
    if not bcfg.sweep:
        raise ConfigError("bench=throughput needs the sweep folder to measure",
                          "run a clearing sweep first (tcf-bench -m bench=clearing ... hydra.sweep.dir=DIR), "
                          "then give bench.sweep=DIR")
    sweep_dir = Path(bcfg.sweep).expanduser()
    if not sweep_dir.is_dir():
        raise ConfigError(f"sweep folder {sweep_dir} does not exist", "give bench.sweep=the hydra.sweep.dir of a clearing sweep")
    costs = episode_costs(sweep_dir)
    if not costs:
        raise ConfigError(f"no measured episode under {sweep_dir} (clearing_job.json with resources.cpu_s)",
                          "rerun the sweep with bench.isolate=true (the default), which measures each episode")
    sizes = []
    for n, res in costs.items():
        cpu = [r["cpu_s"] for r in res]
        sizes.append({"objects": n, "episodes": len(res), "cpu_s_median": round(statistics.median(cpu), 1),
                      "cpu_s_mean": round(statistics.fmean(cpu), 1),
                      "wall_s_median": round(statistics.median(r["wall_s"] for r in res), 1),
                      "peak_rss_mb_max": round(max(r.get("peak_rss_mb", 0.0) for r in res), 0),
                      "episodes_per_hour_per_core": round(3600.0 / statistics.median(cpu), 1)})
    c, k = power_model({s["objects"]: s["cpu_s_mean"] for s in sizes})
    measured = {s["objects"]: s["cpu_s_mean"] for s in sizes}
    jobs = [cost for n in bcfg.plan_sizes for cost in planned_costs(costs, n, bcfg.plan_episodes_per_size, k)]
    plan_costs = {n: statistics.fmean(planned_costs(costs, n, bcfg.plan_episodes_per_size, k)) for n in bcfg.plan_sizes}
    plan = {"episodes": len(jobs), "sizes": bcfg.plan_sizes, "episodes_per_size": bcfg.plan_episodes_per_size,
            "model": {"c": round(c, 3), "k": round(k, 3),
                      "cpu_s_per_episode": {n: round(cost, 1) for n, cost in plan_costs.items()},
                      "extrapolated": sorted(n for n in bcfg.plan_sizes if n < min(measured) or n > max(measured))},
            "core_hours": round(sum(jobs) / 3600.0, 2),
            "wall_hours": {c: round(makespan(jobs, c) / 3600.0, 3) for c in bcfg.cores}}
    table = format_table(["objects", "episodes", "cpu s (median)", "cpu s (mean)", "wall s (median)", "peak MB",
                          "episodes/h/core"],
                         [[s["objects"], s["episodes"], s["cpu_s_median"], s["cpu_s_mean"], s["wall_s_median"],
                           s["peak_rss_mb_max"], s["episodes_per_hour_per_core"]] for s in sizes])
    table += (f"\n\nplan: {len(jobs)} episodes ({bcfg.plan_episodes_per_size} at each of {bcfg.plan_sizes} objects; "
              f"mean cpu s per episode {', '.join(f'{n}: {cost:.1f}' for n, cost in plan_costs.items())}; "
              f"sizes not measured scaled by objects^{k:.2f}"
              + (f", extrapolated at {plan['model']['extrapolated']}" if plan["model"]["extrapolated"] else "")
              + f"): {plan['core_hours']} core-hours; wall-clock "
              + ", ".join(f"{h} h on {c} cores" for c, h in plan["wall_hours"].items()))
    return {"table": table, "figures": {"sweep": str(sweep_dir), "sizes": sizes, "plan": plan}}
