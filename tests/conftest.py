"""Shared helpers for tcf's tests: running the console scripts as a user would; one marker per backend;
the work units of a parallel run (``make test``: pytest-xdist, ``--dist loadgroup``), longest first.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from tcf.testing import run_command

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
#: Measured seconds per test id (setup + call + teardown), to start the longest work units first;
#: refresh it with ``python tests/durations.py`` (it says how).
DURATIONS = Path(__file__).with_name("durations.json")
#: Estimates for a test the file does not know (seconds): marked slow, or not.
UNKNOWN_SLOW_S, UNKNOWN_S = 20.0, 0.5
#: Tests that start Ray (a two-node cluster, a local instance), by test id prefix: one worker runs
#: them, one after the other.
RAY_TESTS = ("tests/test_sweep_launchers.py::", "tests/test_clearing_sweeps.py::test_ray_sweep_on_a_local_ray")
#: Module-scoped fixtures that cost nothing: no reason to keep their modules on one worker.
FREE_SHARED_FIXTURES = {"tcf_cli_module"}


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


def _shares_a_fixture(item: pytest.Item) -> bool:
    """Whether ``item`` uses a module-, class- or package-scoped fixture that costs something to build."""
    info = getattr(item, "_fixtureinfo", None)
    for name, defs in (info.name2fixturedefs.items() if info is not None else ()):
        if defs and name not in FREE_SHARED_FIXTURES and defs[-1].scope in ("module", "class", "package"):
            return True
    return False


def work_group(item: pytest.Item) -> str | None:
    """The xdist group of a test: ``ray`` for the Ray tests, its module for a test that shares a
    fixture with its neighbours (one worker builds it once), else None (a work unit of its own)."""
    if item.nodeid.startswith(RAY_TESTS):
        return "ray"
    return item.nodeid.split("::", 1)[0] if _shares_a_fixture(item) else None


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """On an xdist worker: group the tests that must share a worker (:func:`work_group`), then order
    the work units longest first by their measured (``tests/durations.json``) or estimated seconds.

    With ``--dist loadgroup --no-loadscope-reorder`` (``make test``) the controller hands the units
    out in this order as the workers free up, so the short ones at the end even out the finish.
    Every worker sorts the same collection the same way, as xdist requires.
    """
    if not hasattr(config, "workerinput"):  # a serial run keeps pytest's order
        return
    try:
        measured: dict[str, float] = json.loads(DURATIONS.read_text())
    except (OSError, ValueError):
        measured = {}
    unit_of, cost, first = {}, {}, {}
    for index, item in enumerate(items):
        group = work_group(item)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
        unit = unit_of[item.nodeid] = group or item.nodeid
        guess = UNKNOWN_SLOW_S if item.get_closest_marker("slow") else UNKNOWN_S
        cost[unit] = cost.get(unit, 0.0) + float(measured.get(item.nodeid, guess))
        first.setdefault(unit, index)
    order = {item.nodeid: i for i, item in enumerate(items)}
    items.sort(key=lambda it: (-cost[unit_of[it.nodeid]], first[unit_of[it.nodeid]], order[it.nodeid]))
