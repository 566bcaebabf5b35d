"""The run folder of a single run: writable, and one run's only (a Hydra callback).

Hydra creates the run folder (``hydra.run.dir``) and writes ``.hydra/`` into it before the
command's task runs, so a folder that cannot be created ends in a raw ``PermissionError``,
and a second run given the same folder overwrites the first one's trace, summary and config
and mixes its log and pictures into it. :class:`RunDirGuard` checks before Hydra touches the
folder (``on_run_start``, single runs only; a sweep's job folders are reused on purpose, to
rerun failed jobs):

- the folder is created (parents too) and must be writable, else a :class:`tcf.errors.ConfigError`
  naming the folder, the OS reason and ``hydra.run.dir``;
- for the ``tcf`` episode command (``exclusive``): the folder must hold no other run,
  i.e. no ``summary.json``, no ``trace.json`` and no :data:`MARKER`. The marker is created
  atomically (``O_EXCL``), so of two runs started at once into one folder exactly one runs;
  the other is refused with one line naming the folder and the fix.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from tcf.errors import ConfigError

#: Created in the run folder of a ``tcf`` run when it starts: the folder belongs to that run.
MARKER = ".tcf_run.json"
#: Files that show a folder holds an episode's record.
RUN_FILES = ("summary.json", "trace.json", MARKER)

__all__ = ["MARKER", "RUN_FILES", "RunDirGuard", "claim_run_dir"]


def claim_run_dir(folder: Path, *, exclusive: bool, key: str = "hydra.run.dir") -> None:
    """Create ``folder`` and check it is writable; with ``exclusive`` claim it for this run.

    ``key`` is the setting that chose the folder, for the fix (``output_dir`` for tcf-perceive).

    Raises:
        ConfigError: the folder cannot be created or written, or (``exclusive``) it holds
            another run's ``summary.json`` / ``trace.json`` / :data:`MARKER`.
    """
    fix_dir = f"give a writable folder with {key}=DIR (or run from a folder you can write to)"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"cannot create the run folder {folder}: {exc.strerror or exc}", fix_dir) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ConfigError(f"the run folder {folder} is not writable", fix_dir)
    if not exclusive:
        return
    held = [name for name in RUN_FILES if (folder / name).exists()]
    if held:
        raise ConfigError(
            f"the run folder {folder} holds another run ({', '.join(held)}): a second run would overwrite "
            "its trace and summary and mix its log and pictures",
            "give a fresh folder with hydra.run.dir=DIR (the default is a new timestamped one), or delete the old run",
        )
    try:
        fd = os.open(folder / MARKER, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except FileExistsError:  # another run claimed it between the check and here
        raise ConfigError(f"the run folder {folder} is being used by another run that started at the same time",
                          "give each run its own folder with hydra.run.dir=DIR") from None
    except OSError as exc:
        raise ConfigError(f"cannot write to the run folder {folder}: {exc.strerror or exc}", fix_dir) from None
    with os.fdopen(fd, "w") as fh:
        json.dump({"pid": os.getpid(), "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "argv": sys.argv}, fh)
        fh.write("\n")


class RunDirGuard(Callback):  # type: ignore[misc]
    """Hydra callback: :func:`claim_run_dir` on ``hydra.run.dir`` before a single run starts.

    ``exclusive_jobs``: the Hydra job names (``hydra.job.name``) whose folder must hold no
    other run: ``tcf`` (the episode). ``tcf-bench`` and ``tcf-perceive`` compose the same
    config and rerun into their folders on purpose (resumed benchmarks, ``output_dir=``), so
    for them the folder is only checked to be writable.
    """

    def __init__(self, exclusive_jobs: Any = ("tcf",)) -> None:
        self.exclusive_jobs = tuple(str(j) for j in exclusive_jobs)

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Check (and claim) the run folder; a refused folder ends the command before Hydra writes.

        Hydra turns an exception of a callback into a warning and goes on, so the refusal is
        printed here as the command's one error line (``<job name>: error: ... (fix: ...)``)
        and ends the process with :class:`SystemExit` (the error's exit code, 2).
        """
        job = str(config.hydra.job.name)
        try:
            claim_run_dir(Path(str(config.hydra.run.dir)), exclusive=job in self.exclusive_jobs)
        except ConfigError as exc:
            sys.stderr.write(f"{job}: error: {exc.one_line()}\n")
            raise SystemExit(exc.exit_code) from None
