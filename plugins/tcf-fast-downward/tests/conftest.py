"""Test set-up of tcf-fast-downward: register the ``fast_downward`` marker."""

from __future__ import annotations

import pytest


def pytest_configure(config: pytest.Config) -> None:
    # The root pyproject does not list the plugins' markers (strict markers).
    config.addinivalue_line("markers", "fast_downward: needs the Fast Downward planner backend (tcf-fast-downward)")
