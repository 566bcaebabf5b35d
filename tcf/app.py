"""Writing a Hydra app the tcf way: the public helpers every tcf command and plugin command uses.

The public API (stable; plugins import it from here, never from ``tcf.cli``):

:func:`hydra_app`       ``main = hydra_app(task, config_name, prog)``: a console-script entry
                        point running ``task(cfg)`` as a Hydra app on tcf's ``conf/`` (plus the
                        registered backends' schemas and whatever the app stored in Hydra's
                        ConfigStore under ``config_name``), with tcf's error handling below;
:func:`emit_result`     print the command's results as one JSON object, the last line of stdout;
:func:`run_dir_of_job`  the Hydra run (or sweep job) directory of the running job, for outputs;
:func:`describe_error`  the one-line ``problem (fix: ...)`` text of any exception a command raises.

A plugin's command, e.g. ``tcf-calibrate`` of tcf-stereo::

    from tcf.app import emit_result, hydra_app, run_dir_of_job

    def calibrate_task(cfg):
        run_dir = run_dir_of_job()
        ...  # write into run_dir
        emit_result({"command": "tcf-calibrate", ..., "run_dir": str(run_dir)})

    main = hydra_app(calibrate_task, config_name="tcf_calibrate", prog="tcf-calibrate")

Every tcf command is a Hydra app built with :func:`hydra_app`. Errors a user can cause
(unknown plugin, bad override, missing file, typed :class:`tcf.errors.TcfError`) are
printed as one line ``<prog>: error: <problem> (fix: <what to do>)`` with a non-zero exit;
``HYDRA_FULL_ERROR=1`` shows the full traceback instead. :func:`emit_result` prints the
command's results as the last line of stdout.

Sweeps (``-m``, any launcher): a job that raises does not stop the sweep. It is reported as
one line ``<prog>: error: job #N (overrides) failed: <problem>``, its traceback is kept in
``<job dir>/error.txt`` and its last stdout line is ``{"failed": true, "error": ...}``; the
other jobs run and the sweep's end callbacks (``tcf-bench``'s aggregation) still run. After
the sweep, if any job failed, one line ``<prog>: error: K of N sweep jobs failed: ...`` and
exit code 1. Every launcher (basic, joblib, Ray, also a Ray cluster, submitit, SLURM): each job
writes how it ended into ``<sweep dir>/.tcf_sweep/<sweep id>/<job>.json`` (the sweep folder is
the one place every launcher's jobs share), and the launching process reads them when the sweep
ends (:class:`SweepReport`, a Hydra callback every tcf app adds to its sweeps) and removes them.
"""

from __future__ import annotations

import json
import logging
import os
import re
import sys
import warnings
from pathlib import Path
from typing import Any, Callable

from hydra.experimental.callback import Callback as HydraCallback
from omegaconf import DictConfig
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException, ValidationError

from tcf.errors import TcfError
from tcf.registry import KIND_NAMES, Registry, get_registry

log = logging.getLogger("tcf")

__all__ = ["describe_error", "emit_result", "hydra_app", "run_dir_of_job"]


def run_dir_of_job() -> Path:
    """The Hydra run (or sweep job) directory of the running job.

    Raises:
        ValueError: not inside a Hydra job (Hydra's own error: ``HydraConfig was not set``).
    """
    from hydra.core.hydra_config import HydraConfig

    return Path(HydraConfig.get().runtime.output_dir)


def emit_result(result: dict[str, Any]) -> None:
    """Print ``result`` as one JSON object: the last line of stdout, for scripts and sweeps."""
    sys.stdout.write(json.dumps(result, default=_plain) + "\n")
    sys.stdout.flush()


def _plain(value: Any) -> Any:
    if hasattr(value, "tolist"):
        return value.tolist()
    return str(value)


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _schema_keys(registry: Registry, object_type: str | None) -> tuple[str, list[str]] | None:
    """(``kind/name``, its keys) of the backend whose config class is called ``object_type``."""
    if not object_type:
        return None
    import dataclasses

    for spec in registry.specs():
        if spec.config.__name__ == object_type:
            return f"{spec.kind}/{spec.name}", [f.name for f in dataclasses.fields(spec.config)]
    return None


def describe_error(exc: BaseException, registry: Registry) -> str:
    """One line naming the problem and the fix, for any exception a tcf command can raise."""
    from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException

    if isinstance(exc, TcfError):
        return exc.one_line()
    if isinstance(exc, MissingConfigException):
        missing = exc.missing_cfg_file or ""
        match = re.search(r"Could not find '([^']+)'", str(exc))
        missing = match.group(1) if match else missing
        group, _, name = missing.rpartition("/")
        if group in KIND_NAMES:
            return registry.not_found(group, name).one_line()
        options = ", ".join(exc.options or [])
        if group:
            return _one_line(f"unknown {group} option {name!r}; available: {options or 'none'} (fix: choose one with {group}=NAME)")
        return _one_line(f"config {missing!r} not found (fix: check the name; available: {options or 'none'})")
    if isinstance(exc, OverrideParseException):
        return _one_line(f"cannot parse override {exc.override!r}: {exc.message} (fix: write KEY=VALUE; quote values with spaces or parentheses, e.g. 'planner.search=\"astar(hmax())\"')")
    if isinstance(exc, ConfigCompositionException):
        cause = exc.__cause__
        override = re.search(r"override '?([^'\s]+?)'?\.?(\s|$)", str(exc))
        where = f"override {override.group(1)!r}" if override else "config"
        if isinstance(cause, OmegaConfBaseException):
            first = str(cause).splitlines()[0]
            key = getattr(cause, "full_key", None) or ""
            owner = _schema_keys(registry, getattr(cause, "object_type_str", None) or _object_type(cause))
            if isinstance(cause, (ConfigKeyError, ConfigAttributeError)) and owner:
                return _one_line(
                    f"bad {where}: {first} of plugin {owner[0]} (fix: valid keys are {', '.join(owner[1])})"
                )
            schema = None if owner else _node_schema(cause)
            if isinstance(cause, (ConfigKeyError, ConfigAttributeError)) and schema:
                import difflib

                section = key.rpartition(".")[0]
                close = difflib.get_close_matches(str(getattr(cause, "key", "") or key.rpartition(".")[2]), schema, n=1)
                hint = f"did you mean {(section + '.' if section else '') + close[0]}? " if close else ""
                return _one_line(
                    f"bad {where}: {first} (fix: {hint}valid keys of {section or 'the top level'} are {', '.join(schema)})"
                )
            if isinstance(cause, ValidationError):
                plugin = f" of plugin {owner[0]}" if owner else ""
                example = _default_of(registry, owner[0], key) if owner else (schema or {}).get(key.rpartition(".")[2])
                fix = f"give a value of the key's type, e.g. {key}={example}" if example else "give a value of the key's type"
                return _one_line(f"bad {where}: {first} (key {key}{plugin}) (fix: {fix})")
            return _one_line(f"bad {where}: {first}")
        return _one_line(str(exc).split("\n\n")[0]) + (" (fix: to add a new key use +KEY=VALUE)" if "append" in str(exc) else "")
    if isinstance(exc, OmegaConfBaseException):
        return _one_line(f"config error: {str(exc).splitlines()[0]}")
    return _one_line(f"{type(exc).__name__}: {exc} (set HYDRA_FULL_ERROR=1 for the traceback)")


def _default_of(registry: Registry, owner: str, key: str) -> str | None:
    """The default value of ``key``'s last part in the config of backend ``owner`` (``kind/name``)."""
    import dataclasses

    kind, _, name = owner.partition("/")
    field_name = key.rsplit(".", 1)[-1]
    for f in dataclasses.fields(registry.get(kind, name).config):
        if f.name == field_name:
            value = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
            return str(value).replace(" ", "")
    return None


def _node_schema(exc: OmegaConfBaseException) -> dict[str, str | None] | None:
    """Keys of the (non-plugin) dataclass node an override error is about, with printable defaults."""
    import dataclasses

    schema = getattr(exc, "object_type", None)
    if not (isinstance(schema, type) and dataclasses.is_dataclass(schema)):
        return None
    keys: dict[str, str | None] = {}
    for f in dataclasses.fields(schema):
        value = f.default if f.default is not dataclasses.MISSING else None
        # Only scalar defaults make a useful example (KEY=VALUE); nested nodes and None do not.
        keys[f.name] = str(value).replace(" ", "") if isinstance(value, (bool, int, float, str)) else None
    return keys


def _object_type(exc: OmegaConfBaseException) -> str | None:
    obj = getattr(exc, "object_type", None)
    return getattr(obj, "__name__", None)


def _is_multirun() -> bool:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


#: Folder (in the sweep folder) where a sweep's jobs report how they ended, one file per job.
SWEEP_REPORT_DIR = ".tcf_sweep"
#: The Hydra callback every tcf app adds to a sweep's command line: it tells the launching process the sweep folder.
SWEEP_CALLBACK_OVERRIDE = "++hydra.callbacks.tcf_sweep_report._target_=tcf.app.SweepReport"

class SweepReport(HydraCallback):  # type: ignore[misc]
    """Hydra callback in the launching process: remembers the sweep folder, where the jobs report.

    The launching process of a remote launcher (a Ray cluster, SLURM) shares no memory, file in
    ``/tmp`` or environment with its jobs; it shares the sweep folder.
    """

    #: The sweep folder of the multirun that started last in this process.
    sweep_dir: Path | None = None
    #: The running command's sweep id (set by :func:`hydra_app`): where its jobs report.
    sweep_id: str | None = None
    _progress: Any = None

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Record ``hydra.sweep.dir`` (resolved as the launcher resolves it); start the progress bar
        (:mod:`tcf.progress`: on a terminal, unless ``output.progress=false``)."""
        SweepReport.sweep_dir = Path(str(config.hydra.sweep.dir))
        from tcf import progress

        if SweepReport.sweep_id and progress.enabled(config):
            folder = SweepReport.sweep_dir / SWEEP_REPORT_DIR / SweepReport.sweep_id
            SweepReport._progress = progress.SweepProgress(folder, progress.sweep_size(config),
                                                           str(config.hydra.job.get("name") or "sweep")).start()

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        """Close the progress bar; a sweep of episodes that no other callback aggregates (``tcf -m``)
        gets ``results.html`` and one aggregate result line (:mod:`tcf.report.sweep`)."""
        if SweepReport._progress is not None:
            SweepReport._progress.stop()
            SweepReport._progress = None
        if SweepReport.sweep_dir is None or not SweepReport.sweep_id:
            return
        from tcf.report.sweep import sweep_line, write_sweep_results

        entries = _sweep_entries(SweepReport.sweep_dir / SWEEP_REPORT_DIR / SweepReport.sweep_id)
        dirs = [Path(str(e["job_dir"])) for e in entries if e.get("job_dir")]
        if not dirs or not any((d / "summary.json").is_file() for d in dirs) or any((d / "clearing_job.json").is_file() for d in dirs):
            return
        try:
            page = write_sweep_results(SweepReport.sweep_dir, dirs)
        except OSError as exc:
            log.warning("could not write results.html: %s", exc)
            page = None
        emit_result(sweep_line(str(config.hydra.job.get("name") or "tcf"), SweepReport.sweep_dir, dirs, page))


def _with_sweep_callback(argv: list[str]) -> list[str]:
    """``argv`` with :data:`SWEEP_CALLBACK_OVERRIDE` among its overrides (Hydra takes them as one run of words)."""
    from hydra._internal.utils import get_args_parser

    if SWEEP_CALLBACK_OVERRIDE in argv:
        return list(argv)
    import contextlib
    import io

    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            overrides = list(get_args_parser().parse_args(argv[1:]).overrides)
    except SystemExit:  # --version, or not parsable: Hydra answers it as it would without us
        return list(argv)
    at = 1
    for i in range(1, len(argv) - len(overrides) + 1):
        if overrides and argv[i:i + len(overrides)] == overrides:
            at = i + len(overrides)
            break
    return [*argv[:at], SWEEP_CALLBACK_OVERRIDE, *argv[at:]]


def _job_identity() -> tuple[Any, list[str], str, str]:
    """(job number, task overrides, job folder, sweep folder) of the running Hydra job."""
    from hydra.core.hydra_config import HydraConfig

    hc = HydraConfig.get()
    return hc.job.get("num"), [str(o) for o in hc.overrides.task], str(hc.runtime.output_dir), str(hc.sweep.dir)


def _report_job(sweep_id: str, entry: dict[str, Any], sweep_dir: str) -> None:
    """Write one job's outcome into ``<sweep_dir>/.tcf_sweep/<sweep_id>/<job>.json``."""
    folder = Path(sweep_dir) / SWEEP_REPORT_DIR / sweep_id
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tmp = folder / f".{entry.get('job')}.json.tmp"
        tmp.write_text(json.dumps(entry, default=str) + "\n", encoding="utf-8")
        tmp.replace(folder / f"{entry.get('job')}.json")  # atomic: the launching process never reads half a file
    except OSError as exc:  # the sweep's summary line is a convenience, never a reason to fail a job
        log.warning("could not report the job to %s: %s", folder, exc)


def _sweep_job_failed(prog: str, exc: Exception, registry: Registry, full_error: bool, sweep_id: str) -> dict[str, Any]:
    """Report a failed sweep job (one stderr line, ``error.txt``, the sweep report) and return its result."""
    import traceback

    num, overrides, job_dir, sweep_dir = _job_identity()
    line = describe_error(exc, registry)
    text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    try:
        with open(os.path.join(job_dir, "error.txt"), "w", encoding="utf-8") as fh:
            fh.write(f"{prog}: error: {line}\n\n{text}")
    except OSError:
        pass
    if full_error:
        sys.stderr.write(text)
    sys.stderr.write(f"{prog}: error: job #{num} ({' '.join(overrides)}) failed: {line}\n")
    entry = {"job": num, "overrides": overrides, "job_dir": job_dir, "failed": True,
             "error_type": type(exc).__name__, "error": line}
    _report_job(sweep_id, entry, sweep_dir)
    result = {"command": prog, **entry, "run_dir": job_dir}
    emit_result(result)
    return result


def _sweep_entries(folder: Path) -> list[dict[str, Any]]:
    """The jobs' reports in ``folder`` (``.tcf_sweep/<sweep id>``), by job number."""
    entries = []
    for path in sorted(folder.glob("*.json")):
        try:
            entries.append(json.loads(path.read_text(encoding="utf-8")))
        except (OSError, ValueError):
            continue
    entries.sort(key=lambda e: (not isinstance(e.get("job"), int), e.get("job") if isinstance(e.get("job"), int) else 0))
    return entries


def _sweep_outcome(sweep_id: str) -> tuple[int, list[dict[str, Any]]]:
    """(jobs reported, the failed ones) of this process's last sweep; its report folder is removed."""
    import shutil

    if SweepReport.sweep_dir is None:
        return 0, []
    folder = SweepReport.sweep_dir / SWEEP_REPORT_DIR / sweep_id
    entries = _sweep_entries(folder)
    shutil.rmtree(folder, ignore_errors=True)
    try:
        folder.parent.rmdir()  # only when no other sweep into this folder is running
    except OSError:
        pass
    return len(entries), [e for e in entries if e.get("failed")]


def _sweep_failure_line(prog: str, jobs: int, failed: list[dict[str, Any]]) -> str:
    """The one line printed after a sweep with failed jobs."""
    shown = "; ".join(f"job #{e.get('job')} ({' '.join(e.get('overrides', []))}): {e.get('error')}" for e in failed[:3])
    more = f"; and {len(failed) - 3} more" if len(failed) > 3 else ""
    # Each job's error already carries its own fix: the line ends with where to look.
    return _one_line(
        f"{prog}: error: {len(failed)} of {jobs} sweep jobs failed: {shown}{more}; the other jobs finished and "
        f"were recorded; each failed job's folder holds error.txt and summary.json (first: {failed[0].get('job_dir')})"
    )


def _unless(condition: Any, value: Any) -> Any:
    """``${tcf.unless:COND,VALUE}``: ``VALUE``, or None when ``COND`` is set (conf/hydra/launcher/ray.yaml)."""
    return None if condition not in (None, "", False) else value


def _mode_from_the_command_line() -> None:
    """Let Hydra take the run mode from ``-m`` (or a ``hydra.mode=`` override) without composing for it.

    Hydra 1.3 composes the whole config once only to read ``hydra.mode`` (``Hydra.get_mode``)
    and then again to run: a sixth of ``tcf-plan``'s start-up. tcf's ``conf/`` never sets
    ``hydra.mode``, so the answer is None (Hydra's own default: the ``-m`` flag decides) unless an
    override names it, in which case Hydra composes as before.
    """
    from hydra._internal.hydra import Hydra

    original = Hydra.get_mode
    if getattr(original, "tcf_cheap", False):
        return

    def get_mode(self: Any, config_name: str | None, overrides: list[str]) -> Any:
        if any("hydra.mode" in o for o in overrides):
            return original(self, config_name=config_name, overrides=overrides)
        return None

    get_mode.tcf_cheap = True  # type: ignore[attr-defined]
    Hydra.get_mode = get_mode  # type: ignore[method-assign]


#: Command-line words after which Hydra's third-party plugins (``hydra_plugins.*``: the joblib, Ray and
#: submitit launchers, sweepers, search-path plugins) are scanned before composing: a sweep, Hydra's
#: own help and plugin listing, shell completion, and any override of a launcher, sweeper or run mode.
_HYDRA_PLUGIN_WORDS = ("hydra/launcher", "hydra/sweeper", "hydra.launcher", "hydra.sweeper", "hydra.mode")
_HYDRA_PLUGIN_FLAGS = ("-m", "--multirun", "--info", "-i", "--hydra-help", "-sc", "--shell-completion")
_PLUGIN_SCAN: dict[str, Any] = {"narrowed": False}


def _may_sweep(argv: list[str]) -> bool:
    """Whether ``argv`` asks for a sweep: ``-m``/``--multirun`` or a ``hydra.mode`` override
    (the only ways a tcf command sweeps: :func:`_mode_from_the_command_line`)."""
    return any(word in ("-m", "--multirun") or "hydra.mode" in word for word in argv[1:])


def _wants_hydra_plugins(argv: list[str]) -> bool:
    """Whether the command line ``argv`` may need Hydra's third-party plugins before composing."""
    for word in argv[1:]:
        if word in _HYDRA_PLUGIN_FLAGS or word.startswith(("--info=", "--shell-completion=")):
            return True
        if any(name in word for name in _HYDRA_PLUGIN_WORDS):
            return True
    return False


def _scan_hydra_plugins(full: bool) -> None:
    """Let Hydra scan all its plugins (``full``) or only its own (``hydra._internal.core_plugins``).

    Hydra imports every module of every installed ``hydra_plugins`` package when it starts (the
    Ray launcher's config alone is 20-35 ms of ``tcf-plan``'s start-up), only to know the
    launchers and sweepers a sweep may name. A single run that names none uses Hydra's basic
    ones; when its composition fails all the same (a config file of its own selects a launcher,
    a search-path plugin adds a config folder) :func:`hydra_app` scans everything and composes
    again, so the run behaves exactly as with the full scan. A scan already done narrowly is
    redone when ``full`` is asked for (a test process, or an in-process sweep after a run).
    """
    from hydra.core.plugins import Plugins
    from hydra.core.singleton import Singleton

    original = getattr(Plugins._scan_all_plugins, "tcf_original", Plugins._scan_all_plugins)
    if full:
        if _PLUGIN_SCAN["narrowed"]:
            Singleton._instances.pop(Plugins, None)  # the next Plugins.instance() scans everything
            _PLUGIN_SCAN["narrowed"] = False
        Plugins._scan_all_plugins = staticmethod(original)  # type: ignore[method-assign]
        return
    if Plugins in Singleton._instances:  # scanned already (fully or not): nothing to save
        return

    def core_only(modules: list[Any]) -> Any:
        _PLUGIN_SCAN["narrowed"] = True
        return original([m for m in modules if m.__name__ != "hydra_plugins"])

    core_only.tcf_original = original  # type: ignore[attr-defined]
    Plugins._scan_all_plugins = staticmethod(core_only)  # type: ignore[method-assign]


def _run_app(app: Callable[[], Any]) -> None:
    """``app()``; a composition that fails after a narrowed plugin scan is retried after the full scan."""
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import ConfigCompositionException, MissingConfigException

    try:
        app()
    except (MissingConfigException, ConfigCompositionException):
        if not _PLUGIN_SCAN["narrowed"]:
            raise
        _scan_hydra_plugins(full=True)
        GlobalHydra.instance().clear()
        app()


def _exit_without_teardown(prog: str, code: Any) -> None:
    """End the console script ``prog`` now with ``code``, skipping only the interpreter's teardown.

    After a command's last line Python frees every module and object it loaded (numpy, Hydra,
    OmegaConf, the registry): 0.1-0.15 s of CPU, a fifth of ``tcf-plan``'s start-up on a small
    state, that nobody waits for. The atexit handlers (logging's flush and close, temporary
    folders, multiprocessing) run as usual, and stdout/stderr are flushed; then ``os._exit``.
    Done only in the console script's own process (never when ``main()`` is called in-process,
    e.g. by a test) with no other thread alive and an integer (or no) exit code; otherwise it
    returns and Python exits as usual.
    """
    import threading

    main_file = getattr(sys.modules.get("__main__"), "__file__", None) or ""
    if os.path.basename(main_file) != prog or threading.active_count() > 1:
        return
    if code is None:
        code = 0
    if not isinstance(code, int):
        return
    import atexit

    atexit._run_exitfuncs()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):  # a closed pipe (`| head`): let Python report it as it would
        return
    os._exit(code)


def hydra_app(task: Callable[[DictConfig], Any], config_name: str, prog: str) -> Callable[[], None]:
    """A console-script entry point running ``task`` as a Hydra app on tcf's ``conf/``.

    A single run turns an error into one line and a non-zero exit. A sweep (``-m``) keeps
    going past a failed job (see the module docstring) and exits 1 when any job failed.
    """

    def main() -> None:
        try:
            run()
        except SystemExit as exc:
            _exit_without_teardown(prog, exc.code)
            raise
        _exit_without_teardown(prog, 0)

    def run() -> None:
        from tcf.cli.help import answer, register_help_resolvers

        if answer(prog, config_name):  # --help, --version: printed before any config is composed
            return
        import uuid

        import hydra

        from tcf.config import CONF_DIR, register_configs

        from omegaconf import OmegaConf

        from tcf.lazy import defer_open3d_plotly
        from tcf.threads import configure

        defer_open3d_plotly()  # `import open3d` without plotly and dash (0.3 s), for every command and its workers
        try:
            configure()  # BLAS threads (tcf.threads): before any engine loads, inherited by sweep and bench workers
        except TcfError as exc:
            sys.stderr.write(f"{prog}: error: {exc.one_line()}\n")
            sys.exit(2)
        registry = get_registry()
        register_configs(registry)
        _mode_from_the_command_line()
        OmegaConf.register_new_resolver("tcf.unless", _unless, replace=True)
        register_help_resolvers()  # hydra.help.template's ${tcf.help_groups:...} (tcf/cli/help.py)
        # conf/hydra/launcher/ray.yaml completes the plugin's `ray` schema of the same name on purpose.
        warnings.filterwarnings("ignore", message="\n'hydra/launcher/ray' is validated against ConfigStore schema",
                                category=UserWarning)
        full_error = os.environ.get("HYDRA_FULL_ERROR", "") == "1"
        # Hydra re-raises (instead of printing its own multi-line report) when this is set.
        os.environ["HYDRA_FULL_ERROR"] = "1"
        # This command's sweep id: its jobs report under it (never a parent's or an earlier sweep's).
        # The jobs get it in the task function's closure, which every launcher ships to them.
        sweep_id = f"{os.getpid()}-{uuid.uuid4().hex[:12]}"
        SweepReport.sweep_id = sweep_id
        if _may_sweep(sys.argv):  # a single run has no use for the sweep's callback (nor for parsing it)
            sys.argv[:] = _with_sweep_callback(sys.argv)
        _scan_hydra_plugins(full=_wants_hydra_plugins(sys.argv))

        def job(cfg: DictConfig) -> Any:
            configure()  # a launcher's worker process (joblib, Ray, SLURM) did not run main()
            multirun = _is_multirun()
            try:
                result = task(cfg)
            except Exception as exc:
                if multirun:
                    # Return instead of raising: Hydra would stop at the end of the batch without its
                    # on_multirun_end callbacks (the aggregation), and the basic launcher's first
                    # error would hide the others.
                    return _sweep_job_failed(prog, exc, registry, full_error, sweep_id)
                if full_error:
                    raise
                # Report here: past this point Hydra adds its own "Error executing job" line.
                sys.stderr.write(f"{prog}: error: {describe_error(exc, registry)}\n")
                raise SystemExit(getattr(exc, "exit_code", 1) or 1) from exc
            if multirun:
                num, overrides, job_dir, sweep_dir = _job_identity()
                _report_job(sweep_id, {"job": num, "overrides": overrides, "job_dir": job_dir, "failed": False}, sweep_dir)
            return result

        job.__name__ = task.__name__  # Hydra names the job (and its log file) after the function
        job.__module__ = task.__module__
        app = hydra.main(version_base=None, config_path=str(CONF_DIR), config_name=config_name)(job)
        try:
            _run_app(app)
            jobs, failed = _sweep_outcome(sweep_id)
            if failed:
                sys.stderr.write(_sweep_failure_line(prog, jobs, failed) + "\n")
                sys.exit(1)
        except KeyboardInterrupt:
            _sweep_outcome(sweep_id)  # removes the jobs' reports
            sys.stderr.write(f"{prog}: interrupted\n")
            sys.exit(130)
        except Exception as exc:
            # The launcher itself raised (the sweep did not end): say how far the jobs got.
            jobs, failed = _sweep_outcome(sweep_id)
            if full_error:
                raise
            sys.stderr.write(f"{prog}: error: {describe_error(exc, registry)}\n")
            if jobs:
                sys.stderr.write(f"{prog}: the sweep stopped after {jobs} job(s) had ended ({len(failed)} failed)\n")
            sys.exit(getattr(exc, "exit_code", 1) or 1)

    return main
