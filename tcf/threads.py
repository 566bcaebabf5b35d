"""Thread counts of the native libraries, set deliberately (issue 20 item 1).

Two pools run under tcf's numpy code: the BLAS's (OpenBLAS, shipped with numpy and with
SciPy, a pool each) and OpenMP's (open3d's and the engines'). Their defaults take every core,
and on a 2-core machine that made things slower, not faster: OpenBLAS threads a product of
an (N, 3) array by a 3x3 matrix (``Pose.apply`` of the Kinect's 307k points: 127-170 ms with
two threads, 13 ms with one), and next to open3d's spinning OpenMP threads the two pools
oversubscribe the cores. The per-stage measurements (capture, perception, inverse kinematics)
are in docs/results.md, "Start-up and threads"; with one BLAS thread no stage got slower.

:func:`configure` is called by every tcf command before its task runs (``tcf.app.hydra_app``):

- BLAS: :data:`BLAS_THREADS` (1) threads, through ``OPENBLAS_NUM_THREADS`` (and the MKL/BLIS
  variables) for libraries loaded later and for worker processes (sweep jobs, bench workers),
  and through threadpoolctl for the ones already loaded;
- OpenMP: left at the library's default unless the user sets ``OMP_NUM_THREADS``.

A thread count the user gives in the environment (``OPENBLAS_NUM_THREADS=2 tcf ...``, or
``TCF_BLAS_THREADS``) wins. The decisions of an episode do not depend on the thread counts
(tests/test_determinism.py runs a seed with the defaults and with one thread).
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from typing import Iterator

#: BLAS threads of a tcf process unless the environment says otherwise (measured: docs/results.md).
BLAS_THREADS = 1
#: The environment variables the BLAS libraries numpy and SciPy ship with read when they load.
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS")
#: The user's own setting of tcf's BLAS threads (a whole number >= 1).
TCF_VARIABLE = "TCF_BLAS_THREADS"


def blas_threads(environ: os._Environ[str] | dict[str, str] | None = None) -> int | None:
    """The BLAS thread count a tcf process uses: the user's (``TCF_BLAS_THREADS``, else
    ``OPENBLAS_NUM_THREADS``/``MKL_NUM_THREADS``/``BLIS_NUM_THREADS``) or :data:`BLAS_THREADS`.

    None when the user's ``OPENBLAS_NUM_THREADS`` (or MKL/BLIS) is set: the library already
    read it and tcf leaves it alone.

    Raises:
        tcf.errors.ConfigError: ``TCF_BLAS_THREADS`` is not a whole number >= 1.
    """
    env = os.environ if environ is None else environ
    own = env.get(TCF_VARIABLE, "").strip()
    if own:
        try:
            value = int(own)
        except ValueError:
            value = 0
        if value < 1:
            from tcf.errors import ConfigError

            raise ConfigError(f"{TCF_VARIABLE}={own!r} is not a thread count",
                              f"give a whole number >= 1, e.g. {TCF_VARIABLE}=1, or unset it")
        return value
    if any(env.get(v, "").strip() for v in BLAS_VARIABLES):
        return None
    return BLAS_THREADS


def configure() -> int | None:
    """Set this process's BLAS threads (see :func:`blas_threads`) for loaded libraries and children.

    Returns the count set, or None when the user's own BLAS variable is left in force. Cheap:
    threadpoolctl is asked only when a BLAS is already loaded (numpy imported).
    """
    import sys

    threads = blas_threads()
    if threads is None:
        return None
    for var in BLAS_VARIABLES:
        os.environ[var] = str(threads)  # libraries loaded from now on, and every child process
    if "numpy" in sys.modules:
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=threads, user_api="blas")
    return threads


@contextmanager
def blas_limited(threads: int) -> Iterator[None]:
    """Run the block with ``threads`` BLAS threads in every loaded BLAS, then restore the counts."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=threads, user_api="blas"):
        yield
