"""Stage clocks of perception: the wall-clock and the process CPU seconds of each step, side by side.

Why both: on a shared machine the wall-clock of a step counts the time other processes held the
cores; the process CPU time (``time.process_time``: every thread of this process) counts only
this work, so stage costs stay comparable under load (``tcf-bench bench=perception`` reports both).
"""

from __future__ import annotations

import time


class StageClock:
    """Named laps: ``wall[name]`` and ``cpu[name]`` in seconds, in the order they were recorded.

    ``now()`` gives a mark; ``record(name, mark)`` stores the seconds since it; ``mark()`` records
    ``name`` since the previous ``mark`` (or the clock's start) and starts the next lap.
    """

    def __init__(self) -> None:
        self.wall: dict[str, float] = {}
        self.cpu: dict[str, float] = {}
        self.start = self.now()
        self._last = self.start

    @staticmethod
    def now() -> tuple[float, float]:
        """(wall-clock, process CPU) seconds, both from arbitrary origins."""
        return time.perf_counter(), time.process_time()

    def record(self, name: str, since: tuple[float, float]) -> tuple[float, float]:
        """Store the seconds from the mark ``since`` to now under ``name``; returns now's mark."""
        now = self.now()
        self.wall[name] = now[0] - since[0]
        self.cpu[name] = now[1] - since[1]
        return now

    def mark(self, name: str) -> None:
        """Record ``name`` since the previous lap and start the next one."""
        self._last = self.record(name, self._last)
