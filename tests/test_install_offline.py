"""Installing one plugin from its folder gets *our* core (``tcf-clearing``), with no index at all.

The core's distribution was once called ``tcf``, a name an unrelated project holds on the
public index: ``pip install plugins/tcf-native-planner`` in a fresh venv then resolved the
plugin's ``tcf`` dependency to that project (Flask 1.1.4, docker, a cloud SDK). The core is
``tcf-clearing`` now (the import name ``tcf`` and the commands stay).

The install test makes a fresh venv (``--without-pip``: the test venv's pip installs into it
with ``--python``), lets it see the third-party dependencies (numpy, open3d, hydra-core, ...)
of the test venv through one ``site.addsitedir`` line over a folder of links that leaves out
every ``tcf*`` distribution, then installs the core and the native planner from their folders
with ``--no-index --no-build-isolation``: pip must find ``tcf-clearing`` among the given
folders, or fail (no index to fall back on). The fresh venv's ``tcf-plugins`` and ``tcf-plan``
then run from the installed wheels, outside the checkout.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CORE = "tcf-clearing"
PLUGIN = REPO / "plugins" / "tcf-native-planner"


def _project(pyproject: Path) -> dict:
    return tomllib.loads(pyproject.read_text())["project"]


def _requirement_names(requirements: list[str]) -> list[str]:
    return [re.split(r"[\s<>=!~;\[(]", r, maxsplit=1)[0].lower().replace("_", "-") for r in requirements]


def test_core_distribution_name_is_ours() -> None:
    """The core is ``tcf-clearing``; no plugin or example asks for the bare ``tcf`` (someone else's)."""
    assert _project(REPO / "pyproject.toml")["name"] == CORE
    pyprojects = sorted([*REPO.glob("plugins/*/pyproject.toml"), *REPO.glob("examples/*/pyproject.toml")])
    assert pyprojects
    for pyproject in pyprojects:
        project = _project(pyproject)
        names = _requirement_names(project.get("dependencies", []))
        extras = [n for reqs in project.get("optional-dependencies", {}).values() for n in _requirement_names(reqs)]
        assert CORE in names, f"{pyproject}: depends on {names}, not on {CORE}"
        assert "tcf" not in names + extras, f"{pyproject}: depends on 'tcf', an unrelated project on the index"


def _deps_folder(tmp_path: Path) -> Path:
    """Links to every entry of this venv's site-packages but the tcf distributions and their finders."""
    site = Path(sysconfig.get_paths()["purelib"])
    deps = tmp_path / "deps"
    deps.mkdir()
    for entry in site.iterdir():
        name = entry.name.lower()
        if name.startswith(("tcf", "__editable__", "__editable___")) or name == "__pycache__":
            continue
        (deps / entry.name).symlink_to(entry)
    return deps


@pytest.mark.slow
def test_one_plugin_installs_offline_with_our_core(tmp_path: Path) -> None:
    """A fresh venv gets tcf-clearing and tcf-native-planner from their folders, no index, and they work."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    py = venv / "bin" / "python"
    fresh_site = Path(subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                                     capture_output=True, text=True, check=True).stdout.strip())
    (fresh_site / "tcf_offline_deps.pth").write_text(f"import site; site.addsitedir({str(_deps_folder(tmp_path))!r})\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PIP_", "PYTHONPATH", "VIRTUAL_ENV"))}
    env["PIP_NO_INDEX"] = "1"
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    install = subprocess.run(
        [sys.executable, "-m", "pip", "--isolated", "--python", str(py), "install", "--no-index", "--no-build-isolation",
         "--no-cache-dir", str(REPO), str(PLUGIN)],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600,
    )
    assert install.returncode == 0, install.stdout[-3000:] + install.stderr[-3000:]

    show = subprocess.run(
        [str(py), "-c",
         "import importlib.metadata as m, json, tcf; "
         "print(json.dumps({'core': m.version('tcf-clearing'), 'plugin': m.requires('tcf-native-planner'), "
         "'tcf_file': tcf.__file__, 'dists': sorted(d.metadata['Name'] for d in m.distributions() "
         "if d.metadata['Name'].lower().startswith('tcf'))}))"],
        capture_output=True, text=True, env=env, cwd=tmp_path, check=True,
    )
    info = json.loads(show.stdout)
    assert info["dists"] == ["tcf-clearing", "tcf-native-planner"]  # no 'tcf' from elsewhere
    assert CORE in info["plugin"] and "tcf" not in info["plugin"]
    assert Path(info["tcf_file"]).is_relative_to(fresh_site)  # the installed wheel, not the checkout
    assert (fresh_site / "tcf" / "py.typed").is_file()  # typed (PEP 561) as installed

    plugins = subprocess.run([str(venv / "bin" / "tcf-plugins"), "--kind", "planner"], capture_output=True,
                             text=True, env=env, cwd=tmp_path, timeout=300)
    assert plugins.returncode == 0, plugins.stderr[-2000:]
    rows = json.loads(plugins.stdout.strip().splitlines()[-1])["plugins"]
    assert [(r["name"], r["distribution"], r["available"]) for r in rows] == [("native", "tcf-native-planner", True)]
