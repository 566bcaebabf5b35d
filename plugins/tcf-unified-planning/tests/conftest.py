"""Test set-up of tcf-unified-planning: register the ``unified_planning`` marker."""

from __future__ import annotations

import pytest


def pytest_configure(config: pytest.Config) -> None:
    # The root pyproject does not list the plugins' markers (strict markers).
    config.addinivalue_line(
        "markers", "unified_planning: needs the unified-planning planner backend (tcf-unified-planning)"
    )
