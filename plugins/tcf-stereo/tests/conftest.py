"""Fixtures of the tcf-stereo tests: the repository's CLI fixtures (tests/conftest.py: run_command,
tcf_cli), loaded by path so that this directory's tests run the console scripts exactly as tcf's
own tests do."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

_REPO_CONFTEST = Path(__file__).resolve().parents[3] / "tests" / "conftest.py"
_spec = importlib.util.spec_from_file_location("tcf_repo_tests_conftest", _REPO_CONFTEST)
assert _spec is not None and _spec.loader is not None, f"cannot load {_REPO_CONFTEST}"
_repo = sys.modules.get(_spec.name)
if _repo is None:
    _repo = importlib.util.module_from_spec(_spec)
    sys.modules[_spec.name] = _repo  # dataclasses look their module up there
    _spec.loader.exec_module(_repo)
run_command = _repo.run_command
tcf_cli = _repo.tcf_cli
tcf_cli_module = _repo.tcf_cli_module
