"""Shared helpers for tcf's tests: running the console scripts as a user would; one marker per backend."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


@dataclass
class CommandResult:
    """Exit code, stdout, stderr and the parsed last stdout line (None when it is not JSON)."""

    returncode: int
    stdout: str
    stderr: str

    @property
    def result(self) -> dict | None:
        lines = self.stdout.strip().splitlines()
        try:
            return json.loads(lines[-1]) if lines else None
        except json.JSONDecodeError:
            return None


def run_command(
    prog: str, *args: str, env: dict | None = None, cwd: Path | None = None, timeout: float = 300
) -> CommandResult:
    """Run a tcf console script (from this interpreter's venv) and capture its output."""
    full_env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    full_env.update(env or {})
    proc = subprocess.run(
        [str(BIN / prog), *args], capture_output=True, text=True, env=full_env, cwd=cwd, timeout=timeout
    )
    return CommandResult(proc.returncode, proc.stdout, proc.stderr)


@pytest.fixture
def tcf_cli():
    """``tcf_cli("tcf", "scene=clutter", ...)`` -> CommandResult."""
    return run_command


@pytest.fixture(scope="module")
def tcf_cli_module():
    """``tcf_cli`` for module-scoped fixtures."""
    return run_command


def pytest_configure(config: pytest.Config) -> None:
    """Register a marker for every registered backend that ``pyproject.toml`` does not list.

    The backend matrix (tests/test_backend_matrix.py) marks each row with its backends'
    names (``tcf.testing.pairwise.row_marks``) and markers are strict, so a third party's
    backend, which joins the matrix by being registered, needs its marker registered here.
    """
    from tcf.registry import discover
    from tcf.testing.pairwise import marker_name

    known = {line.split(":", 1)[0].strip() for line in config.getini("markers")}
    for spec in discover().specs():
        marker = marker_name(spec.name)
        if marker not in known:
            known.add(marker)
            config.addinivalue_line(
                "markers", f"{marker}: needs the {spec.kind} backend {spec.name!r} ({spec.distribution or spec.plugin})"
            )
