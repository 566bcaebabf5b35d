"""Shared helpers for tcf's tests: running the console scripts as a user would."""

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
