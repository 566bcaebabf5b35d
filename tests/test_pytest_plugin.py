"""tcf's pytest plugin (``tcf.testing``, entry point ``pytest11``) as a plugin author meets it.

The example plugin's own tests (examples/third_party_plugin/tests) run against the plugin
installed with pip into a folder of its own; small test files written here check what a
suite given only a backend's name does, the autoload switch and the usage error.
"""

from __future__ import annotations

import inspect
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "third_party_plugin"
pytest_plugins = ["pytester"]


def _run(pytester: pytest.Pytester, *args: str) -> pytest.RunResult:
    return pytester.runpytest_subprocess("-p", "no:cacheprovider", "--strict-markers", *args, timeout=600)


@pytest.mark.slow
@pytest.mark.pybullet
def test_example_plugin_ships_tests_that_use_it(pytester: pytest.Pytester, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
                    "--target", str(site), str(EXAMPLE)], check=True, capture_output=True, text=True)
    monkeypatch.setenv("PYTHONPATH", str(site))
    result = _run(pytester, str(EXAMPLE / "tests"), "-m", "ideal_depth")  # the plugin's marker
    from tcf.testing.sensor_contract import SensorContract

    contract_tests = [n for n, _ in inspect.getmembers(SensorContract, inspect.isfunction) if n.startswith("test_")]
    result.assert_outcomes(passed=len(contract_tests) + 3)


def test_a_suite_needs_only_the_backend_name(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_native="""
        from tcf.testing import PlannerContract

        class TestNative(PlannerContract):
            backend = "native"
            backend_config = {"heuristic": "grasps"}

        def test_fixtures(tcf_registry, tcf_backend):
            planner = tcf_backend("planner", "native", heuristic="zero")
            assert planner.cfg.heuristic == "zero"
            assert "native" in tcf_registry.names("planner")
    """)
    from tcf.testing.planner_contract import PlannerContract

    n = len([m for m, _ in inspect.getmembers(PlannerContract, inspect.isfunction) if m.startswith("test_")])
    _run(pytester, "-m", "native or not native").assert_outcomes(passed=n + 1)


def test_a_suite_without_backend_says_what_to_set(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_nothing="""
        from tcf.testing import CollisionContract

        class TestMine(CollisionContract):
            pass
    """)
    result = _run(pytester, "-x")
    assert result.ret != 0
    result.stdout.fnmatch_lines(['*TestMine: set `backend = "NAME"` (a registered collision*or provide the `checker` fixture*'])


def test_without_autoload_name_the_plugin(pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> None:
    pytester.makepyfile(test_registry="""
        def test_registry(tcf_registry):
            assert tcf_registry.names("strategy")
    """)
    monkeypatch.setenv("PYTEST_DISABLE_PLUGIN_AUTOLOAD", "1")
    _run(pytester).assert_outcomes(errors=1)  # fixture 'tcf_registry' not found
    _run(pytester, "-p", "tcf.testing").assert_outcomes(passed=1)
    monkeypatch.delenv("PYTEST_DISABLE_PLUGIN_AUTOLOAD")
    _run(pytester, "-p", "tcf.testing").assert_outcomes(passed=1)  # named and autoloaded: loaded once
