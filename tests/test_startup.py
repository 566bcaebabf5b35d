"""Start-up and thread hygiene (issue 20 items 1 and 5): what a command imports, and its BLAS threads.

The wall-clock figures are in docs/results.md ("Start-up and threads"); here the causes are
kept away: ``tcf-plan`` must not import SciPy, open3d or an engine it never calls, and every
command sets its BLAS threads as :mod:`tcf.threads` says, the user's environment winning.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
STATE = REPO / "tests" / "data" / "thesis_fig_4_32_state.json"
#: What a command that plans from a state file must not pay for at start-up.
HEAVY = ("scipy", "open3d", "pybullet", "cv2", "matplotlib", "pinocchio", "sapien", "coal", "fcl", "ompl",
         "unified_planning", "torch", "plotly", "dash")

#: Runs a console script's main in this interpreter as its entry point does, then reports the
#: heavy modules imported and the BLAS thread counts (threadpoolctl) on one JSON line of stderr.
PROBE = """
import json, sys
module, *args = sys.argv[1:]
sys.argv = [module, *args]
import importlib
main = importlib.import_module(module).main
code = 0
try:
    main()
except SystemExit as exc:
    code = exc.code or 0
heavy = sorted({m.split(".")[0] for m in sys.modules} & set(%r))
from threadpoolctl import threadpool_info
blas = sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})
sys.stderr.write("\\nPROBE " + json.dumps({"heavy": heavy, "blas": blas, "code": code}) + "\\n")
""" % (HEAVY,)


def probe(module: str, *args: str, env: dict[str, str] | None = None, cwd: Path | None = None) -> dict:
    """Run ``module.main()`` with ``args`` in a fresh interpreter; its heavy imports, BLAS threads, exit code."""
    full = {k: v for k, v in os.environ.items()
            if k not in ("HYDRA_FULL_ERROR", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                         "TCF_BLAS_THREADS")}
    full.update(env or {})
    proc = subprocess.run([sys.executable, "-c", PROBE, module, *args], capture_output=True, text=True, env=full,
                          cwd=cwd, timeout=300)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("PROBE ")]
    assert lines, proc.stderr[-3000:]
    return json.loads(lines[-1][len("PROBE "):])


def test_tcf_plan_on_a_state_file_imports_no_engine(tmp_path: Path) -> None:
    """The whole command: registry discovery, config composition, the native planner, the plan check."""
    out = probe("tcf.cli.plan", f"state={STATE}", f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    assert out["code"] == 0
    assert out["heavy"] == [], f"tcf-plan imported {out['heavy']}: import them where they are used"
    assert json.loads((tmp_path / "run" / "plan.json").read_text())["status"] == "solved"


@pytest.mark.parametrize("module", ["tcf.cli.plan", "tcf.cli.perceive", "tcf.cli.run", "tcf.cli.bench",
                                    "tcf.cli.plugins"])
def test_importing_a_command_imports_no_engine(module: str, tmp_path: Path) -> None:
    """``import tcf.cli.X`` (what every console script does first) stays cheap for every command."""
    out = _import_probe(module, tmp_path)
    assert out["heavy"] == [], f"import {module} imported {out['heavy']}"


def _import_probe(module: str, cwd: Path) -> dict:
    code = (f"import sys, json, {module}\n"
            f"print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r}))))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=cwd, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return {"heavy": json.loads(proc.stdout.strip().splitlines()[-1])}


def test_a_command_runs_blas_on_one_thread_unless_the_user_says(tmp_path: Path) -> None:
    args = (f"state={STATE}",)
    assert probe("tcf.cli.plan", *args, f"hydra.run.dir={tmp_path / 'a'}", cwd=tmp_path)["blas"] == [1]
    two = probe("tcf.cli.plan", *args, f"hydra.run.dir={tmp_path / 'b'}", env={"TCF_BLAS_THREADS": "2"}, cwd=tmp_path)
    assert two["blas"] == [2]
    own = probe("tcf.cli.plan", *args, f"hydra.run.dir={tmp_path / 'c'}", env={"OPENBLAS_NUM_THREADS": "2"},
                cwd=tmp_path)
    assert own["blas"] == [2], "the user's OPENBLAS_NUM_THREADS is left in force"


def test_a_bad_thread_count_is_one_error_line(tmp_path: Path, tcf_cli) -> None:
    out = tcf_cli("tcf-plan", f"state={STATE}", f"hydra.run.dir={tmp_path / 'run'}", env={"TCF_BLAS_THREADS": "two"})
    assert out.returncode == 2
    assert out.stderr.strip() == ("tcf-plan: error: TCF_BLAS_THREADS='two' is not a thread count "
                                  "(fix: give a whole number >= 1, e.g. TCF_BLAS_THREADS=1, or unset it)")


def test_hydra_mode_from_an_override_still_sweeps(tmp_path: Path, tcf_cli) -> None:
    """The run mode is read from the command line without an extra composition; ``hydra.mode=MULTIRUN`` works."""
    out = tcf_cli("tcf-plan", f"state={STATE}", "hydra.mode=MULTIRUN", "planner.max_nodes=1000,2000",
                  f"hydra.sweep.dir={tmp_path / 'sweep'}")
    assert out.returncode == 0, out.stderr[-2000:]
    assert sorted(p.name for p in (tmp_path / "sweep").iterdir() if p.is_dir() and p.name.isdigit()) == ["0", "1"]


#: Runs a console script's main as PROBE does; reports the ``hydra_plugins.*`` modules it imported.
PLUGIN_PROBE = """
import json, sys
module, *args = sys.argv[1:]
sys.argv = [module, *args]
import importlib
code = 0
try:
    importlib.import_module(module).main()
except SystemExit as exc:
    code = exc.code or 0
plugins = sorted(m for m in sys.modules if m.startswith("hydra_plugins."))
sys.stderr.write("\\nPROBE " + json.dumps({"plugins": plugins, "code": code}) + "\\n")
"""


def plugin_probe(*args: str, cwd: Path) -> dict:
    """``tcf-plan ARGS`` in a fresh interpreter: its exit code and the ``hydra_plugins.*`` modules it imported."""
    full = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    proc = subprocess.run([sys.executable, "-c", PLUGIN_PROBE, "tcf.cli.plan", *args], capture_output=True,
                          text=True, env=full, cwd=cwd, timeout=300)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("PROBE ")]
    assert lines, proc.stderr[-3000:]
    return json.loads(lines[-1][len("PROBE "):])


def test_a_single_run_scans_only_hydras_own_plugins(tmp_path: Path) -> None:
    """Hydra imports every ``hydra_plugins`` module (the Ray launcher's config: 20-35 ms) to know the
    launchers a sweep may name; a single run naming none composes without them (tcf.app)."""
    out = plugin_probe(f"state={STATE}", f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    assert out["code"] == 0 and out["plugins"] == [], out
    assert json.loads((tmp_path / "run" / "plan.json").read_text())["status"] == "solved"


def test_a_launcher_named_in_a_single_run_still_composes(tmp_path: Path) -> None:
    """On the command line (the full scan, up front) or in a config file of the user's (the narrowed
    composition fails, tcf.app scans everything and composes again): as with Hydra's own scan."""
    out = plugin_probe(f"state={STATE}", "hydra/launcher=joblib", f"hydra.run.dir={tmp_path / 'a'}", cwd=tmp_path)
    assert out["code"] == 0 and "hydra_plugins.hydra_joblib_launcher.config" in out["plugins"], out
    assert "JoblibLauncher" in (tmp_path / "a" / ".hydra" / "hydra.yaml").read_text()
    (tmp_path / "conf" / "exp").mkdir(parents=True)
    (tmp_path / "conf" / "exp" / "joblib.yaml").write_text(
        "# @package _global_\ndefaults:\n  - override /hydra/launcher: joblib\n")
    out = plugin_probe("-cd", str(tmp_path / "conf"), f"state={STATE}", "+exp=joblib",
                       f"hydra.run.dir={tmp_path / 'b'}", cwd=tmp_path)
    assert out["code"] == 0, out
    assert "JoblibLauncher" in (tmp_path / "b" / ".hydra" / "hydra.yaml").read_text()


def test_hydra_help_lists_the_installed_launchers(tcf_cli) -> None:
    out = tcf_cli("tcf-plan", "--hydra-help")
    assert out.returncode == 0
    line = next(line for line in out.stdout.splitlines() if line.startswith("hydra/launcher:"))
    assert "joblib" in line and "submitit_local" in line, line


def test_a_command_ends_without_the_interpreters_teardown_and_loses_nothing(tmp_path: Path, tcf_cli) -> None:
    """The console script exits with ``os._exit`` after the atexit handlers (tcf.app): its exit
    code, its last stdout line and its log file (flushed by logging's atexit handler) are whole.
    (In-process calls of ``main()``, as PROBE makes above, return as before.)"""
    out = tcf_cli("tcf-plan", f"state={STATE}", f"hydra.run.dir={tmp_path / 'run'}")
    assert out.returncode == 0 and out.result["status"] == "solved"
    assert "planning 3 objects" in (tmp_path / "run" / "tcf-plan.log").read_text()
    bad = tcf_cli("tcf-plan", f"state={tmp_path / 'missing.json'}", f"hydra.run.dir={tmp_path / 'bad'}")
    assert bad.returncode == 2 and bad.stderr.strip().startswith("tcf-plan: error: state file")


def test_lazy_package_exports() -> None:
    """``from tcf.perception import perceive`` still works; the submodule loads on that first access."""
    code = ("import sys, tcf.perception as p, tcf.state as s\n"
            "assert 'tcf.perception.pipeline' not in sys.modules and 'scipy' not in sys.modules\n"
            "from tcf.perception import perceive, TableNotDominantError\n"
            "from tcf.state import generate_state\n"
            "assert perceive.__module__ == 'tcf.perception.pipeline' and 'perceive' in dir(p)\n"
            "try:\n    p.nothing\nexcept AttributeError as e:\n    print(e)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "module 'tcf.perception' has no attribute 'nothing'" in proc.stdout


def test_open3d_imports_without_plotly_and_its_plotly_helpers_still_work() -> None:
    """Every command defers open3d's plotly/dash module (``tcf.lazy.defer_open3d_plotly``); a call loads it."""
    code = ("import sys\n"
            "from tcf.lazy import defer_open3d_plotly\n"
            "defer_open3d_plotly()\n"
            "import numpy as np, open3d as o3d\n"
            "assert 'plotly' not in sys.modules and 'dash' not in sys.modules, 'open3d imported plotly'\n"
            "cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.zeros((4, 3))))\n"
            "print(type(o3d.visualization.get_plotly_fig([cloud])).__name__, 'plotly' in sys.modules)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.split() == ["Figure", "True"]


def test_tcf_perceive_imports_no_plotly(tmp_path: Path) -> None:
    """The whole command on a small cloud: open3d, SciPy and the segmenter load; plotly and dash do not."""
    import numpy as np

    from tcf.cloud import PointCloud

    g = np.arange(-0.3, 0.3, 0.005)
    x, y = np.meshgrid(g + 0.6, g)
    table = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    u, v = np.meshgrid(np.arange(-0.025, 0.025, 0.003), np.arange(-0.025, 0.025, 0.003))
    box = np.column_stack([u.ravel() + 0.55, v.ravel() - 0.1, np.full(u.size, 0.06)])
    path = tmp_path / "small.ply"
    PointCloud(np.vstack([table, box]), "world").write_ply(path)
    out = probe("tcf.cli.perceive", f"input={path}", f"output_dir={tmp_path / 'out'}", cwd=tmp_path)
    assert out["code"] == 0
    assert "open3d" in out["heavy"] and "plotly" not in out["heavy"] and "dash" not in out["heavy"], out
    assert json.loads((tmp_path / "out" / "perception.json").read_text())["objects"]
