"""One episode in a child process: a crash in it fails the sweep job, not the launcher's worker.

``bench.isolate=true`` (the default of ``bench=clearing``) runs each job's episode with
:func:`run_episode_isolated`: a fresh ``python -m tcf.bench.isolated JOB_DIR`` process (about
2 s of imports) gets the job's resolved config, writes the episode's files into the job folder
as an in-process run would (the same config gives the same results) and logs to the job's log
and stderr. The job's own process (the basic launcher's process, a joblib or Ray worker, a
submitit or SLURM job) only waits for it, so when the episode's process dies (a segfault in
native code, ``os.abort()``, the kernel's out-of-memory kill) the job raises
:class:`EpisodeProcessDied` naming the signal, is recorded as a failed episode and the sweep
goes on. An exception in the child is raised again in the job, with its own type, message and
fix (the child's traceback is added as a note).

Which process ran the job is recorded by :func:`worker_identity` (host, pid, Ray node id,
SLURM job id), for a sweep on a cluster.
"""

from __future__ import annotations

import json
import logging
import logging.config
import os
import pickle
import signal
import socket
import subprocess
import sys
import time
import traceback
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from tcf.errors import TcfError

log = logging.getLogger("tcf.bench")

INPUT_FILE = ".episode_input.pkl"  # in the job folder, while the child runs
ERROR_FILE = ".episode_error.pkl"  # the child's exception, when it raised
ERROR_EXIT = 3  # the child's exit code after it raised (and wrote ERROR_FILE)


class EpisodeProcessDied(TcfError):
    """The episode's process ended without a result: killed by a signal or exited abnormally."""


class EpisodeProcessError(TcfError):
    """The episode's process raised an exception that cannot be rebuilt in the job's process."""


def worker_identity() -> dict[str, Any]:
    """Where this job runs: host name, pid, the Ray node id (in a Ray worker), the SLURM job id."""
    out: dict[str, Any] = {"host": socket.gethostname(), "pid": os.getpid()}
    ray = sys.modules.get("ray")
    if ray is not None and ray.is_initialized():
        out["ray_node_id"] = ray.get_runtime_context().get_node_id()
    for key, env in (("slurm_job_id", "SLURM_JOB_ID"), ("slurm_array_task_id", "SLURM_ARRAY_TASK_ID")):
        if os.environ.get(env):
            out[key] = os.environ[env]
    if os.environ.get("SUBMITIT_EXECUTOR"):  # a submitit job (local or slurm)
        import submitit

        out["submitit_job_id"] = str(submitit.JobEnvironment().job_id)
    return out


def _logging_config() -> dict[str, Any] | None:
    """The running Hydra job's logging config, resolved (its log file is the job's), or None outside Hydra."""
    try:
        from hydra.core.hydra_config import HydraConfig

        if HydraConfig.initialized():
            cfg = HydraConfig.get().job_logging
            return OmegaConf.to_container(cfg, resolve=True) if cfg else None  # type: ignore[return-value]
    except (ImportError, ValueError):
        pass
    return None


def _start_dir() -> str:
    """The folder the run started in (relative paths of the config resolve against it)."""
    from tcf.scenes.resolve import _start_dir as start

    path = start()
    return str(path) if path.is_dir() else os.getcwd()


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _iterations_recorded(run_dir: Path) -> int | None:
    try:
        return len(json.loads((run_dir / "trace.json").read_text()).get("iterations", []))
    except (OSError, ValueError):
        return None


def _rebuild(payload: dict[str, Any]) -> BaseException:
    """The child's exception, rebuilt with its type, args and attributes (``message``, ``fix``, ...)."""
    cls = payload.get("type")
    if isinstance(cls, type) and issubclass(cls, BaseException):
        try:
            exc = cls.__new__(cls, *payload["args"])
            exc.args = payload["args"]
            exc.__dict__.update(payload["state"])
            str(exc)  # a class whose __str__ needs what __init__ would have set fails here
        except Exception:
            exc = EpisodeProcessError(f"{payload['name']}: {payload['message']}",
                                      "see the traceback in the job's error.txt")
    else:
        exc = EpisodeProcessError(f"{payload['name']}: {payload['message']}", "see the traceback in the job's error.txt")
    exc.add_note(f"raised in the episode's process (bench.isolate=true):\n{payload['traceback']}")
    return exc


def run_episode_isolated(cfg: DictConfig, run_dir: Path) -> tuple[dict[str, Any], dict[str, float]]:
    """Run :func:`tcf.cli.run.run_episode_recorded` on ``cfg`` in a child process.

    Returns ``summary.json``'s content and what the process used: ``wall_s``, ``cpu_s`` (user +
    system seconds of the process and its threads: the cost on one core) and ``peak_rss_mb``.

    Raises:
        EpisodeProcessDied: the child was killed by a signal or exited without a result.
        Exception: the child's own exception (same type, message and fix).
    """
    run_dir = Path(run_dir).resolve()
    run_dir.mkdir(parents=True, exist_ok=True)
    episode = cfg.copy()
    OmegaConf.resolve(episode)  # interpolations (a ${hydra:...}) need the job's Hydra config
    error_path, input_path = run_dir / ERROR_FILE, run_dir / INPUT_FILE
    error_path.unlink(missing_ok=True)
    (run_dir / "summary.json").unlink(missing_ok=True)
    with input_path.open("wb") as fh:
        pickle.dump({"cfg": episode, "logging": _logging_config()}, fh)
    cmd = [sys.executable, "-m", "tcf.bench.isolated", str(run_dir)]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, cwd=_start_dir())
    try:
        _, status, usage = os.wait4(proc.pid, 0)  # the child's CPU time and peak memory with its exit status
        code = proc.returncode = os.waitstatus_to_exitcode(status)
    except BaseException:  # Ctrl-C, a time limit, SIGTERM turned into an exception: stop the child too
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
        raise
    finally:
        input_path.unlink(missing_ok=True)
    resources = {"wall_s": round(time.perf_counter() - t0, 3), "cpu_s": round(usage.ru_utime + usage.ru_stime, 3),
                 "peak_rss_mb": round(usage.ru_maxrss / 1024, 1)}
    if code == 0:
        return json.loads((run_dir / "summary.json").read_text()), resources
    if code == ERROR_EXIT and error_path.is_file():
        try:
            with error_path.open("rb") as fh:
                payload = pickle.load(fh)
        except Exception as exc:  # a class the job's process cannot import, a truncated file
            raise EpisodeProcessError(f"the episode's process raised, and its error cannot be read back: {exc}",
                                      "see the job's log for the episode's last lines") from exc
        finally:
            error_path.unlink(missing_ok=True)
        raise _rebuild(payload)
    done = _iterations_recorded(run_dir)
    where = " before its first iteration" if done is None else f" after {done} finished iteration(s) (trace.json)"
    how = f"was killed by {_signal_name(-code)}" if code < 0 else f"exited with code {code} without a result"
    hint = " (SIGKILL: often the out-of-memory killer)" if code == -signal.SIGKILL else ""
    raise EpisodeProcessDied(
        f"the episode's process {how}{where}{hint}",
        "see the job's log for its last lines; a crash in native code or memory: run the job alone "
        "(tcf-bench bench=clearing with its overrides) to reproduce it; the sweep reruns failed jobs when rerun",
    )


def _child(run_dir: Path) -> int:
    """The child's side: load the job's input, run the episode, return the exit code."""
    with (run_dir / INPUT_FILE).open("rb") as fh:
        spec = pickle.load(fh)
    if spec.get("logging"):
        logging.config.dictConfig(spec["logging"])
    from tcf.cli.run import run_episode_recorded

    try:
        run_episode_recorded(spec["cfg"], run_dir)
    except BaseException as exc:  # noqa: BLE001 - every exception goes back to the job's process
        text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        state = {}
        for key, value in vars(exc).items():
            try:
                pickle.dumps(value)
                state[key] = value
            except Exception:
                continue
        payload = {"type": type(exc), "name": type(exc).__name__, "message": str(exc), "args": exc.args,
                   "state": state, "traceback": text}
        try:
            data = pickle.dumps(payload)
        except Exception:
            data = pickle.dumps({**payload, "type": None, "args": (), "state": {}})
        tmp = run_dir / (ERROR_FILE + ".tmp")
        tmp.write_bytes(data)
        tmp.replace(run_dir / ERROR_FILE)
        return ERROR_EXIT
    return 0


if __name__ == "__main__":
    sys.exit(_child(Path(sys.argv[1])))
