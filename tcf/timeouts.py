"""Time limits around calls that do not bound themselves: :func:`deadline` and :func:`call_with_deadline`.

Usage (the episode's wall-clock limit inside an iteration)::

    from tcf.timeouts import deadline

    with deadline(limit - spent, what="episode", key="loop.episode_time_limit"):
        ...  # raises tcf.errors.TimeLimitError once limit - spent seconds have passed

The error names ``what``, the limit (s) and the config ``key`` to raise. Deadlines nest (an
episode limit around a render limit): the one that ends first is raised, and an outer one
passes unchanged through the inner ``with``. ``seconds=None`` (or ``inf``) disables the limit;
``seconds <= 0`` raises on entry (the time is already used up). :func:`time_left` tells code
inside a block how long it has (e.g. to cap a planner's own limit).

How a block is interrupted
--------------------------
- In the main thread, where ``signal.setitimer`` exists (Linux, macOS), a real-time interval
  timer (``ITIMER_REAL``) delivers SIGALRM at the earliest active deadline and the handler
  raises in the block. Blocking system calls (sleep, ``select``, waiting on a subprocess) are
  interrupted and raise on time.
- Elsewhere (another thread, Windows, or SIGALRM already in use by other code), a watchdog
  thread injects the exception into the block's thread (``PyThreadState_SetAsyncExc``).
- :func:`call_with_deadline` with ``abandon=True`` runs the callable in a daemon worker thread
  and stops waiting at the deadline: the worker is abandoned with the error.

Limits (what this cannot do)
----------------------------
- Python raises only between bytecodes. A native call that does not return (a renderer, a
  pinocchio or OMPL routine, a BLAS kernel holding the interpreter lock) is not stopped by
  either mechanism: the error is raised the moment it returns. The watchdog cannot interrupt
  a blocking system call either (the thread notices when the call returns).
- Hence the contract is on the block, not on prompt interruption: a block never *ends
  normally* past its deadline. If the work finishes late (native code) or the interrupt was
  swallowed (``except BaseException: pass``), :class:`~tcf.errors.TimeLimitError` is raised
  when the block exits.
- The interrupt travels as a private ``BaseException`` subclass, so a library's broad
  ``except Exception:`` does not swallow it; ``finally`` clauses and ``with`` exits run as usual
  (the Fast Downward backend kills its planner's process group there). It becomes
  ``TimeLimitError`` when it leaves the ``with`` block that set the deadline.
- An exception raised inside a native library's Python callback (OMPL's state validity
  checker) unwinds through the library's C++ frames; the objects of that call (a fresh
  ``SimpleSetup`` per check) should be thrown away afterwards.
- ``abandon=True`` leaves the worker running with its objects: use it only for calls whose
  objects are discarded after the error, and that release the interpreter lock (otherwise the
  wait cannot wake up before the call returns). Never for a non-thread-safe engine that the
  caller keeps using (pybullet's client).
- One SIGALRM user per process: while a deadline is active, SIGALRM belongs to this module
  (with another handler or timer installed, the watchdog is used). The kernel may deliver the
  signal to any thread, interrupting a system call there with EINTR (which Python and most
  libraries retry); the exception itself is raised in the main thread only.
- Interrupting a library leaves it wherever it was: code in the block should hold nothing it
  needs afterwards except through ``finally``/``with`` (the episode ends on the error anyway).
  Verified here: an OMPL ``solve()`` cut through its Python validity checker and the checker
  used again; the Fast Downward and unified-planning backends killing their planner process.
- A hard bound on native code needs a process boundary: the Fast Downward planners run in a
  subprocess killed at their limit; a launcher-level timeout bounds a whole sweep job.

Times are wall-clock seconds (``time.monotonic``).
"""

from __future__ import annotations

import ctypes
import math
import signal
import threading
import time
from typing import Any, Callable, TypeVar

from tcf.errors import TimeLimitError

T = TypeVar("T")

__all__ = ["Deadline", "call_with_deadline", "deadline", "time_left"]

# setitimer rounds to the clock's resolution: a handler running this early counts as on time.
_EARLY = 1e-4


class _Expired(BaseException):
    """The private interrupt raised inside a block whose deadline passed.

    A BaseException so that a library's ``except Exception`` does not swallow it; the ``with``
    exit of its :class:`Deadline` turns it into :class:`TimeLimitError`. The watchdog injects a
    per-deadline subclass (an async exception is a class, instantiated without arguments), so
    ``deadline`` is a class attribute there and an instance attribute from the signal handler.
    """

    deadline: "Deadline | None" = None

    def __init__(self, limit: "Deadline | None" = None) -> None:
        super().__init__()
        if limit is not None:
            self.deadline = limit


class Deadline:
    """One time limit on a ``with`` block (made by :func:`deadline`).

    Attributes:
        seconds: the limit (s); ``inf`` when disabled.
        what: the call or phase it bounds, for the message (e.g. ``"episode"``).
        key: the config key that sets the limit (e.g. ``"loop.episode_time_limit"``).
        start, end: ``time.monotonic()`` at entry and at the deadline.
        mechanism: ``"signal"``, ``"watchdog"`` or ``"none"`` (disabled), chosen on entry.
        expired: the deadline passed while the block ran.
    """

    def __init__(self, seconds: float | None, what: str, key: str) -> None:
        if seconds is None:
            seconds = math.inf
        seconds = float(seconds)
        if math.isnan(seconds):
            raise ValueError(f"deadline for {what}: seconds must be a number, got NaN ({key})")
        self.seconds = seconds
        self.what = what
        self.key = key
        self.start = 0.0
        self.end = math.inf
        self.mechanism = "none"
        self.expired = False
        self._active = False
        self._thread = 0
        self._timer: threading.Timer | None = None
        self._lock = threading.Lock()
        self._injected = False

    # --- public helpers -----------------------------------------------------------------
    def remaining(self) -> float:
        """Seconds left before the deadline (negative once passed; ``inf`` when disabled)."""
        return self.end - time.monotonic()

    def error(self) -> TimeLimitError:
        """The :class:`TimeLimitError` of this deadline, with the time elapsed so far."""
        return TimeLimitError(self.what, self.seconds, self.key, time.monotonic() - self.start)

    # --- context manager ----------------------------------------------------------------
    def __enter__(self) -> "Deadline":
        self.start = time.monotonic()
        if math.isinf(self.seconds):
            return self
        if self.seconds <= 0:  # the budget is already used up (e.g. limit - time spent)
            raise TimeLimitError(self.what, self.seconds, self.key, 0.0)
        self.end = self.start + self.seconds
        self._thread = threading.get_ident()
        try:
            _local_stack().append(self)
            self._active = True
            if _signal_usable():
                self.mechanism = "signal"
                _signal_push(self)
            else:
                self.mechanism = "watchdog"
                self._timer = threading.Timer(self.seconds, self._fire)
                self._timer.daemon = True
                self._timer.name = f"tcf-deadline {self.what}"
                self._timer.start()
        except _Expired as exc:  # a tiny limit passed before the block began: no __exit__ follows
            self._release_safely()
            if exc.deadline is self:
                raise self.error() from None
            raise  # an outer deadline's: its own `with` converts it
        return self

    def __exit__(self, exc_type: Any, exc: BaseException | None, tb: Any) -> bool:
        if self.mechanism == "none":
            return False
        late = self._release_safely()
        if late is not None and not isinstance(exc, _Expired):
            exc = late  # the interrupt landed during the cleanup
        if isinstance(exc, _Expired):
            if exc.deadline is self:
                raise self.error() from None
            if exc_type is None or not isinstance(exc, exc_type):  # an outer deadline's, raised during cleanup
                raise exc
            return False  # an outer deadline's interrupt: its own `with` converts it
        if exc is None and (self.expired or time.monotonic() >= self.end):
            # Finished late (native code held the interpreter) or the interrupt was swallowed.
            raise self.error()
        return False

    # --- mechanics ----------------------------------------------------------------------
    def _release_safely(self) -> "_Expired | None":
        """:meth:`_release`, finished even if an interrupt lands meanwhile (returned, first one)."""
        late: _Expired | None = None
        while True:
            try:
                self._release()
                return late
            except _Expired as exc:  # a signal between two bytecodes, or an injection not yet delivered
                late = late or exc

    def _release(self) -> None:
        """Stop the timer or watchdog; idempotent."""
        if not self._active:
            return
        if self.mechanism == "signal":
            self._active = False
            _signal_pop(self)
        else:
            with self._lock:
                self._active = False
                if self._injected:  # fired but maybe not delivered yet: do not let it escape later
                    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self._thread), None)
            if self._timer is not None:
                self._timer.cancel()
        stack = _local_stack()
        if self in stack:
            stack.remove(self)

    def _fire(self) -> None:
        """Watchdog thread: inject the interrupt into the block's thread."""
        with self._lock:
            if not self._active:
                return
            self.expired = True
            self._injected = True
            interrupt = type("DeadlineExpired", (_Expired,), {"deadline": self})
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self._thread), ctypes.py_object(interrupt))


def deadline(seconds: float | None, what: str, key: str) -> Deadline:
    """A ``with`` block limited to ``seconds`` of wall clock; past it, :class:`TimeLimitError`.

    Args:
        seconds: the limit (s); None or ``inf``: no limit; ``<= 0``: raises on entry.
        what: the call or phase, as the message names it (``"episode"``, ``"kinect render"``).
        key: the config key of the limit, named in the message and the fix.

    Returns:
        The :class:`Deadline` (its ``remaining()`` says how long the block has left).

    Raises:
        TimeLimitError: in the block when the deadline passes (see the module docstring for
            when native code delays it), or at the block's end if it finished late.
        ValueError: ``seconds`` is NaN.
    """
    return Deadline(seconds, what, key)


def time_left() -> float:
    """Seconds until the earliest active deadline of this thread (``inf`` when there is none)."""
    stack = _local_stack()
    return min((d.remaining() for d in stack), default=math.inf)


def call_with_deadline(
    fn: Callable[..., T], *args: Any, seconds: float | None, what: str, key: str, abandon: bool = False,
    **kwargs: Any,
) -> T:
    """``fn(*args, **kwargs)`` within ``seconds``; past it, :class:`TimeLimitError`.

    Args:
        fn: the callable; ``args`` and ``kwargs`` are passed to it.
        seconds, what, key: as for :func:`deadline`.
        abandon: False runs ``fn`` in this thread inside :func:`deadline`. True runs it in a
            daemon worker thread and stops waiting at the deadline, abandoning the worker: the
            only in-process way to get control back on time from native code that releases the
            interpreter lock but does not return. See the module docstring for its costs.

    Returns:
        ``fn``'s result. Its exceptions propagate unchanged.
    """
    if not abandon:
        with deadline(seconds, what, key):
            return fn(*args, **kwargs)
    limit = Deadline(seconds, what, key)  # validates seconds
    if limit.seconds <= 0:
        raise TimeLimitError(what, limit.seconds, key, 0.0)
    box: dict[str, Any] = {}

    def work() -> None:
        try:
            box["value"] = fn(*args, **kwargs)
        except BaseException as exc:  # handed to the caller (dropped when abandoned)
            box["error"] = exc

    t0 = time.monotonic()
    worker = threading.Thread(target=work, name=f"tcf-deadline worker {what}", daemon=True)
    worker.start()
    worker.join(None if math.isinf(limit.seconds) else limit.seconds)
    if worker.is_alive():
        raise TimeLimitError(what, limit.seconds, key, time.monotonic() - t0)
    if "error" in box:
        raise box["error"]
    return box["value"]


# --- the SIGALRM timer, shared by the main thread's nested deadlines --------------------------

_signal_stack: list[Deadline] = []  # active signal deadlines, outermost first
_previous_handler: Any = None
_thread_local = threading.local()


def _local_stack() -> list[Deadline]:
    stack = getattr(_thread_local, "stack", None)
    if stack is None:
        stack = _thread_local.stack = []
    return stack


def _signal_usable() -> bool:
    """SIGALRM can be ours: main thread, setitimer exists, no other handler or timer in use."""
    if not hasattr(signal, "setitimer") or threading.current_thread() is not threading.main_thread():
        return False
    if _signal_stack:
        return True  # ours already
    if signal.getsignal(signal.SIGALRM) not in (signal.SIG_DFL, signal.SIG_IGN):
        return False  # someone else's handler (or one installed from C: None)
    return signal.getitimer(signal.ITIMER_REAL)[0] == 0.0  # someone else's timer running


def _arm() -> None:
    """Set ITIMER_REAL for the earliest live deadline (or stop it)."""
    live = [d.end for d in _signal_stack if not d.expired]
    if not live:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        return
    signal.setitimer(signal.ITIMER_REAL, max(min(live) - time.monotonic(), 1e-6))


def _on_alarm(signum: int, frame: Any) -> None:
    """SIGALRM: raise the interrupt of the earliest passed deadline (ties: the outermost)."""
    now = time.monotonic()
    due = [d for d in _signal_stack if not d.expired and now >= d.end - _EARLY]
    if not due:
        _arm()  # woke up early: wait for the rest
        return
    first = min(due, key=lambda d: d.end)
    first.expired = True
    _arm()  # the outer deadlines keep their timer even if this interrupt is swallowed
    raise _Expired(first)


def _signal_push(limit: Deadline) -> None:
    global _previous_handler
    if not _signal_stack:
        _previous_handler = signal.signal(signal.SIGALRM, _on_alarm)
    _signal_stack.append(limit)
    _arm()


def _signal_pop(limit: Deadline) -> None:
    if limit in _signal_stack:
        _signal_stack.remove(limit)
    if _signal_stack:
        _arm()
        return
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    signal.signal(signal.SIGALRM, _previous_handler if _previous_handler is not None else signal.SIG_DFL)
