"""tcf's pytest plugin: the contract suites and fixtures for a backend's tests.

It is loaded in every pytest run of an environment where tcf is installed (the ``pytest11``
entry point ``tcf.testing``); with ``PYTEST_DISABLE_PLUGIN_AUTOLOAD=1`` name it: ``pytest -p
tcf.testing``. A backend's test module then needs no fixtures of its own: name the registered
backend and the suite builds it through the registry, the way ``tcf`` would::

    from tcf.testing import SensorContract

    class TestIdealDepthContract(SensorContract):
        backend = "ideal_depth"      # sensor/ideal_depth, as `tcf-plugins` lists it
        sensor_is_noisy = False      # the suite's knobs: see each contract's docstring

The suites (classes to subclass; each module's docstring says what it checks, in which frame
and units): :class:`SensorContract`, :class:`RobotContract`, :class:`RenderContract`,
:class:`CollisionContract`, :class:`PlannerContract`, and for simulated Panda arms
:class:`PandaGraspContract` and :class:`PandaErrorContract`. With ``backend = "NAME"`` a suite
builds the backend of its kind with the registered config (``backend_config = {...}``
overrides keys); a sensor suite renders through the robot ``robot_backend`` (default
``pybullet``). Providing the fixture instead (``robot``, ``sensor_factory``, ``checker``,
``planner``) still works, e.g. for a configuration the registry cannot express.

Fixtures for any test:

- ``tcf_registry``: the plugin registry of this environment (session-wide; read-only use);
- ``tcf_backend``: ``tcf_backend(kind, name, seed=0, **config)`` builds a registered backend
  (robots are closed after the test);
- ``tcf_cli``: ``tcf_cli("tcf", "scene=clutter", ...)`` runs a tcf command of this environment
  and returns its exit code, stdout, stderr and ``.result`` (the last stdout line's JSON).

It also registers one marker per registered backend name (``-m ideal_depth``), so
``--strict-markers`` accepts them; that discovers the registry when pytest starts (about 1 s
here). ``pytest -p no:tcf.testing`` leaves the plugin out of a run that does not need it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

import pytest

__all__ = ["CollisionContract", "CommandResult", "PandaErrorContract", "PandaGraspContract", "PlannerContract",
           "RenderContract", "RobotContract", "SensorContract", "build_backend", "run_command"]

_SUITES = {
    "CollisionContract": "tcf.testing.collision_contract",
    "PlannerContract": "tcf.testing.planner_contract",
    "RobotContract": "tcf.testing.robot_contract",
    "RenderContract": "tcf.testing.render_contract",
    "SensorContract": "tcf.testing.sensor_contract",
    "PandaGraspContract": "tcf.testing.panda_contract",
    "PandaErrorContract": "tcf.testing.panda_contract",
}


def __getattr__(name: str) -> Any:
    """The suites, imported on first use (the plugin itself loads in every pytest run: kept light)."""
    if name in _SUITES:
        import importlib

        return getattr(importlib.import_module(_SUITES[name]), name)
    raise AttributeError(f"module 'tcf.testing' has no attribute {name!r}")


def build_backend(kind: str, name: str, seed: int = 0, **config: Any) -> Any:
    """The registered backend ``kind/name`` built with its registered config, ``config`` keys overriding.

    Raises:
        tcf.errors.PluginNotFoundError: no such backend (the message lists the registered ones).
        tcf.errors.ConfigError: a key the backend's config does not have.
    """
    from tcf.registry import BuildContext, get_registry

    return get_registry().create(kind, {"name": name, **config}, BuildContext(seed=seed))


def contract_backend(suite: Any, kind: str, seed: int = 0) -> Any:
    """The backend a suite names with ``backend = "NAME"`` (``backend_config`` overriding keys).

    Raises:
        pytest.UsageError: the suite names no backend and does not provide the fixture itself.
    """
    name = getattr(suite, "backend", None)
    if not name:
        fixture = {"sensor": "sensor_factory", "collision": "checker"}.get(kind, kind)
        raise pytest.UsageError(
            f"{type(suite).__name__}: set `backend = \"NAME\"` (a registered {kind}, see `tcf-plugins --kind {kind}`) "
            f"or provide the `{fixture}` fixture")
    return build_backend(kind, name, seed, **dict(getattr(suite, "backend_config", {}) or {}))


@dataclass
class CommandResult:
    """A tcf command's exit code, stdout and stderr; ``result``: its last stdout line's JSON (or None)."""

    returncode: int
    stdout: str
    stderr: str

    @property
    def result(self) -> dict | None:
        """The command's result object (every tcf command prints it as its last stdout line)."""
        lines = self.stdout.strip().splitlines()
        try:
            return json.loads(lines[-1]) if lines else None
        except json.JSONDecodeError:
            return None


def run_command(prog: str, *args: str, env: dict[str, str] | None = None, cwd: Path | None = None,
                timeout: float = 300) -> CommandResult:
    """Run the tcf console script ``prog`` of this interpreter's environment with ``args``."""
    full_env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    full_env.update(env or {})
    proc = subprocess.run([str(Path(sys.executable).parent / prog), *args], capture_output=True, text=True,
                          env=full_env, cwd=cwd, timeout=timeout)
    return CommandResult(proc.returncode, proc.stdout, proc.stderr)


# --- the pytest plugin ----------------------------------------------------------------------
def pytest_configure(config: pytest.Config) -> None:
    """Register a marker per registered backend name (a broken registry leaves them out, not pytest)."""
    try:
        from tcf.registry import discover
        from tcf.testing.pairwise import marker_name

        # A registry of its own: the process-wide one (get_registry) is left for the tests to discover.
        specs = discover().specs()
    except Exception:  # pragma: no cover - the backend's own tests will show the problem
        return
    for spec in specs:
        config.addinivalue_line("markers", f"{marker_name(spec.name)}: needs the {spec.kind} backend {spec.name!r}")


@pytest.fixture(scope="session")
def tcf_registry() -> Any:
    """The plugin registry of this environment (:class:`tcf.registry.Registry`)."""
    from tcf.registry import get_registry

    return get_registry()


@pytest.fixture
def tcf_backend() -> Iterator[Callable[..., Any]]:
    """``tcf_backend(kind, name, seed=0, **config)``: a registered backend; robots are closed after the test."""
    built: list[Any] = []

    def make(kind: str, name: str, seed: int = 0, **config: Any) -> Any:
        backend = build_backend(kind, name, seed, **config)
        built.append(backend)
        return backend

    yield make
    for backend in built:
        close = getattr(backend, "close", None)
        if callable(close):
            close()


@pytest.fixture
def tcf_cli() -> Callable[..., CommandResult]:
    """``tcf_cli("tcf", "scene=clutter", ...)`` -> :class:`CommandResult` (see :func:`run_command`)."""
    return run_command
