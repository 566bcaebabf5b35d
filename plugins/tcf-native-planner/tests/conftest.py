"""Test set-up of tcf-native-planner: register the ``native`` marker."""

from __future__ import annotations

import pytest


def pytest_configure(config: pytest.Config) -> None:
    # The root pyproject does not list the plugins' markers (strict markers).
    config.addinivalue_line("markers", "native: needs the native planner backend (tcf-native-planner)")
