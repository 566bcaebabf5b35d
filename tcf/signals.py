"""Stop signals (SIGTERM, SIGHUP) ending an episode the way Ctrl-C does: with its record.

``timeout``, SLURM's ``scancel``, ``docker stop`` and systemd send SIGTERM; a closed
terminal sends SIGHUP. Python's default for both is to die on the spot, leaving no
``summary.json`` and no record of the running iteration. Inside :func:`stop_signals` the
first of them raises :class:`Terminated` in the main thread (like ``KeyboardInterrupt`` for
SIGINT): the loop's ``finally`` clauses record the running iteration and write the trace and
``summary.json`` (``stop_reason`` ``terminated``, ``stop_detail`` the signal's name), and the
``tcf`` command exits with 128 + the signal number (143 for SIGTERM, 129 for SIGHUP), as a
shell reports a process killed by it. A second signal while the record is being written is
noted, not raised, so it cannot cut the record short (SIGKILL still can).

A signal that arrives while a C extension initialises (open3d's first import) surfaces as
that import's ``ImportError``; :func:`received` tells the loop a stop signal came, so the
episode still ends ``terminated``, not with the import error.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["STOP_SIGNALS", "Terminated", "received", "stop_signals"]

#: The signals handled like Ctrl-C (where the platform has them).
STOP_SIGNALS: tuple[signal.Signals, ...] = tuple(
    getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name)
)

_received: list[int] = []  # the stop signals received inside the active stop_signals() block


class Terminated(BaseException):
    """Raised in the main thread by the first stop signal inside :func:`stop_signals`.

    A ``BaseException`` (as ``KeyboardInterrupt``) so a library's ``except Exception`` does
    not swallow it. ``signum`` is the signal's number, ``name`` its name (``"SIGTERM"``),
    ``exit_code`` 128 + ``signum``.
    """

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        self.name = signal.Signals(self.signum).name
        self.exit_code = 128 + self.signum
        super().__init__(f"terminated by {self.name}")

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (type(self), (self.signum,))


def received() -> Terminated | None:
    """The first stop signal received inside the active :func:`stop_signals` block, as a
    :class:`Terminated` (None when none came)."""
    return Terminated(_received[0]) if _received else None


def _handler(signum: int, frame: FrameType | None) -> None:
    first = not _received
    _received.append(signum)
    if first:
        raise Terminated(signum)


@contextmanager
def stop_signals() -> Iterator[None]:
    """Handle SIGTERM and SIGHUP like SIGINT inside the block (main thread only; elsewhere a no-op).

    The previous handlers are restored on exit; :func:`received` is reset on entry.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _received.clear()
    previous = {}
    for sig in STOP_SIGNALS:
        previous[sig] = signal.signal(sig, _handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
