"""Progress of long runs on a terminal: k/N finished, the failures so far and an ETA (tqdm, stderr).

Shown only when stderr is a terminal and ``output.progress`` is true (the default): CI logs
and redirected output get none. Two users:

- :class:`SweepProgress`: a sweep's jobs (``tcf-bench -m ...``, ``tcf -m ...``, any launcher).
  A thread in the launching process counts the jobs' reports in the sweep folder
  (``<sweep dir>/.tcf_sweep/<sweep id>/<job>.json``, written by every launcher's jobs; see
  :mod:`tcf.app`), so it works as well for jobs on a Ray cluster or SLURM as for the basic
  launcher. N is the size of the sweep's cartesian product (Hydra's basic sweeper rules);
- :func:`progress`: a loop of one process (the soak's episodes, a benchmark's sizes or files), as
  ``tqdm`` over an iterable; none inside a sweep's job, where the sweep's bar counts the jobs.
"""

from __future__ import annotations

import json
import sys
import threading
from pathlib import Path
from typing import Any, Iterable, Iterator, TypeVar

T = TypeVar("T")


def enabled(cfg: Any = None, stream: Any = None) -> bool:
    """True when progress should be shown: ``stream`` (stderr) is a terminal and ``cfg.output.progress`` is not false."""
    stream = sys.stderr if stream is None else stream
    try:
        tty = bool(stream.isatty())
    except (AttributeError, ValueError):
        tty = False
    if not tty:
        return False
    if cfg is None:
        return True
    try:
        out = cfg.get("output") if hasattr(cfg, "get") else None
        return bool(out.get("progress", True)) if out is not None else True
    except Exception:  # noqa: BLE001 - a config without the key: the default
        return True


def _bar(total: int | None, desc: str, unit: str) -> Any:
    from tqdm import tqdm

    import shutil

    # The terminal's width (a terminal that reports none, e.g. a fresh pseudo-terminal: 100).
    cols = shutil.get_terminal_size((100, 24)).columns or 100
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, ncols=max(cols, 40), leave=True,
                bar_format="{desc}: {n_fmt}/{total_fmt} {unit}s finished{postfix} [{elapsed}<{remaining}]"
                if total else "{desc}: {n_fmt} {unit}s finished{postfix} [{elapsed}]")


def in_sweep_job() -> bool:
    """True inside one job of a Hydra multirun: the sweep's own bar shows the progress, not the job's loops."""
    try:
        from hydra.core.hydra_config import HydraConfig
        from hydra.types import RunMode

        return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN
    except Exception:  # noqa: BLE001 - no Hydra run: not a sweep job
        return False


def progress(items: Iterable[T], total: int | None = None, desc: str = "", unit: str = "episode", cfg: Any = None,
             failed: Any = None, work: bool = False) -> Iterator[T]:
    """``items`` with a progress bar when :func:`enabled` and not inside a sweep's job.

    ``failed(item) -> bool`` counts failures shown beside it. Items are finished results (the
    soak's episodes as they end) unless ``work`` is true: then each item is work the loop's
    body does, counted finished when the loop asks for the next one (a benchmark's sizes).
    """
    if not enabled(cfg) or in_sweep_job():
        yield from items
        return
    bar = _bar(total, desc, unit)
    bad = 0
    try:
        for item in items:
            if work:
                yield item
            if failed is not None and failed(item):
                bad += 1
            bar.set_postfix_str(f"{bad} failed", refresh=False)
            bar.update(1)
            if not work:
                yield item
    finally:
        bar.close()


def sweep_size(config: Any) -> int | None:
    """Number of jobs of the multirun ``config`` (Hydra's basic sweeper: the cartesian product of the
    command line's sweep overrides and ``hydra.sweeper.params``); None when it cannot be told."""
    try:
        from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
        from hydra.core.override_parser.overrides_parser import OverridesParser

        params = config.hydra.sweeper.get("params") or {}
        overrides = [f"{k}={v}" for k, v in params.items()] + [str(o) for o in config.hydra.overrides.task]
        parsed = OverridesParser.create().parse_overrides(overrides)
        batches = BasicSweeper.split_arguments(parsed, None)
        return sum(len(b) for b in batches)
    except Exception:  # noqa: BLE001 - another sweeper's syntax: a bar without a total
        return None


class SweepProgress:
    """A bar of a sweep's finished jobs, read from the jobs' reports in ``folder``, on a thread."""

    def __init__(self, folder: Path, total: int | None, desc: str, poll: float = 0.5) -> None:
        self.folder = Path(folder)
        self.total = total
        self.desc = desc
        self.poll = float(poll)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._bar: Any = None
        self._seen: dict[str, bool] = {}

    def start(self) -> SweepProgress:
        """Open the bar and start watching; returns self."""
        self._bar = _bar(self.total, self.desc, "job")
        self._bar.set_postfix_str("0 failed")
        self._thread = threading.Thread(target=self._run, name="tcf-sweep-progress", daemon=True)
        self._thread.start()
        return self

    def _scan(self) -> None:
        try:
            paths = sorted(self.folder.glob("*.json"))
        except OSError:
            return
        new = 0
        for path in paths:
            if path.name in self._seen:
                continue
            try:
                failed = bool(json.loads(path.read_text(encoding="utf-8")).get("failed"))
            except (OSError, ValueError):
                continue
            self._seen[path.name] = failed
            new += 1
        if new and self._bar is not None:
            self._bar.set_postfix_str(f"{sum(self._seen.values())} failed", refresh=False)
            self._bar.update(new)
            if self.total and len(self._seen) >= self.total:  # all done: the bar ends before the sweep's summary
                self._bar.close()
                self._bar = None

    def _run(self) -> None:
        while not self._stop.wait(self.poll):
            self._scan()

    def stop(self) -> None:
        """Count the last reports and close the bar."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)
        if self._bar is not None:
            self._scan()
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    @property
    def finished(self) -> int:
        """Jobs counted so far."""
        return len(self._seen)
