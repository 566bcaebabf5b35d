"""Fixtures of the tcf-sapien tests (helpers live in ``sapien_helpers``, a unique module name)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from typing import Iterator

import pytest

pytest.importorskip("sapien")  # skip only when the package is absent; a broken install fails

from tcf_sapien.backend import SapienRobot, create  # noqa: E402
from tcf_sapien.config import SapienConfig  # noqa: E402

# The repository's CLI fixtures (tests/conftest.py: run_command, tcf_cli), loaded by path so
# that this directory's tests run the console scripts exactly as tcf's own tests do.
_REPO_CONFTEST = Path(__file__).resolve().parents[3] / "tests" / "conftest.py"
_spec = importlib.util.spec_from_file_location("tcf_repo_tests_conftest", _REPO_CONFTEST)
assert _spec is not None and _spec.loader is not None, f"cannot load {_REPO_CONFTEST}"
_repo = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = _repo  # dataclasses look their module up there
_spec.loader.exec_module(_repo)
run_command = _repo.run_command
tcf_cli = _repo.tcf_cli


@pytest.fixture
def robot() -> Iterator[SapienRobot]:
    """A fresh SAPIEN backend with the default config (renderer on), closed afterwards."""
    backend = create(SapienConfig())
    yield backend
    backend.close()
