"""Shared pieces of the benchmarks: seeded scenes perceived once, medians, tables."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from omegaconf import DictConfig, OmegaConf

from tcf.interfaces.sensor import Capture
from tcf.pipeline import make_world


@dataclass
class CapturedScene:
    """A seeded clutter scene and one sensor capture of it."""

    num_objects: int
    seed: int
    capture: Capture


def clutter_config(cfg: DictConfig, num_objects: int, seed: int, generator: str = "clutter") -> DictConfig:
    """``cfg`` with ``scene`` set to a seeded ``generator`` scene (clutter or packed) of ``num_objects`` objects."""
    copy = OmegaConf.create(OmegaConf.to_container(cfg, resolve=False))
    OmegaConf.set_struct(copy, False)
    copy.scene.generator = generator
    copy.scene.file = None
    copy.scene.objects = []
    copy.scene.name = f"{generator}_{num_objects}_{seed}"
    copy.scene.num_objects = num_objects
    copy.scene.seed = seed
    copy.seed = seed
    return copy


def capture_clutter(cfg: DictConfig, num_objects: int, seed: int) -> CapturedScene:
    """Build the clutter scene in the configured robot backend and capture it once."""
    world = make_world(clutter_config(cfg, num_objects, seed))
    try:
        return CapturedScene(num_objects, seed, world.sensor.capture(world.robot))
    finally:
        world.close()


def median_time(fn: Callable[[], Any], repetitions: int) -> tuple[float, Any]:
    """Median wall-clock seconds of ``fn()`` over ``repetitions`` calls, and the last result."""
    times, result = [], None
    for _ in range(max(1, repetitions)):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def format_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A plain-text table (tabulate's ``simple``): right-aligned columns, a dashed rule under the
    header, floats with 3 decimals, ``None`` as ``None``."""
    from tabulate import tabulate

    cells = [[f"{v:.3f}" if isinstance(v, float) else str(v) for v in r] for r in rows]
    return tabulate(cells, headers=[str(h) for h in header], tablefmt="simple", stralign="right", numalign="right",
                    disable_numparse=True)
