"""The `tcf` command as a user drives it: Hydra overrides, run files, one-line errors.

Unknown plugins and keys, wrong types and bad scene files are tested in tests/test_bad_input.py.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]

pytestmark = [pytest.mark.pybullet, pytest.mark.kinect]


def one_error_line(out) -> str:
    lines = [line for line in out.stderr.strip().splitlines() if line.strip()]
    assert out.returncode != 0
    assert len(lines) == 1, out.stderr
    assert "Traceback" not in out.stderr
    return lines[0]


# One iteration (capture, perceive, plan, act once) keeps these tests short; whole episodes
# are tested in tests/test_loop.py.
ONE = "loop.max_iterations=1"


def test_default_run_writes_its_files(tmp_path, tcf_cli):
    run_dir = tmp_path / "run"
    out = tcf_cli("tcf", ONE, f"hydra.run.dir={run_dir}")
    assert out.returncode == 0, out.stderr
    result = out.result
    assert result["run_dir"] == str(run_dir.resolve())
    assert result["iterations"] == 1 and result["stop_reason"] in ("iteration_cap", "table_clear", "no_feasible_action")
    for name in ("scene.yaml", "cloud.ply", "rgb.png", "depth.png", "capture.json", "config.yaml",
                 "trace.json", "summary.json", "iter_00.png"):
        assert (run_dir / name).is_file(), name
    capture = json.loads((run_dir / "capture.json").read_text())
    assert capture["points"] == 640 * 480 and capture["valid_points"] > 0.5 * 640 * 480
    assert capture["intrinsics"]["width"] == 640
    assert capture["frame"] == "world"
    import open3d as o3d

    cloud = np.asarray(o3d.io.read_point_cloud(str(run_dir / "cloud.ply"), remove_nan_points=False).points)
    assert len(cloud) == 640 * 480
    # the table top is at z = 0 in world: most finite points lie near it
    z = cloud[np.isfinite(cloud).all(axis=1), 2]
    assert np.median(np.abs(z)) < 0.02


def test_clutter_with_overrides(tmp_path, tcf_cli):
    out = tcf_cli("tcf", "scene=clutter", "scene.num_objects=7", "seed=3", ONE, f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr
    assert out.result["objects"] == 7
    # the resolved scene is a file `scene.file=` loads back: same objects
    again = tcf_cli("tcf", f"scene.file={tmp_path / 'scene.yaml'}", ONE, f"hydra.run.dir={tmp_path / 'again'}")
    assert again.returncode == 0, again.stderr
    assert again.result["objects"] == 7


def test_cfg_job_shows_the_composed_config(tcf_cli):
    out = tcf_cli("tcf", "--cfg", "job", "sensor.fov_deg=60")
    assert out.returncode == 0, out.stderr
    assert "fov_deg: 60" in out.stdout and "name: pybullet" in out.stdout and "seed: 0" in out.stdout


def test_full_error_shows_the_traceback(tcf_cli):
    out = tcf_cli("tcf", "robot=does_not_exist", env={"HYDRA_FULL_ERROR": "1"})
    assert out.returncode != 0 and "Traceback" in out.stderr


@pytest.fixture(scope="module")
def third_party_site(tmp_path_factory) -> Path:
    """The example plugin installed (pip, like a user would) into a folder of its own."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
         "--target", str(target), str(REPO / "examples" / "third_party_plugin")],
        check=True, capture_output=True, text=True,
    )
    return target


def test_third_party_plugin_is_listed_and_selectable(third_party_site, tmp_path, tcf_cli):
    env = {"PYTHONPATH": str(third_party_site)}
    listed = tcf_cli("tcf-plugins", env=env)
    rows = {(r["kind"], r["name"]): r for r in listed.result["plugins"]}
    assert rows[("sensor", "ideal_depth")]["distribution"] == "tcf-example-plugin"
    assert rows[("sensor", "ideal_depth")]["available"]
    out = tcf_cli("tcf", "sensor=ideal_depth", "sensor.width=160", "sensor.height=120", ONE,
                  f"hydra.run.dir={tmp_path}", env=env)
    assert out.returncode == 0, out.stderr
    assert out.result["sensor"] == "ideal_depth"
    assert json.loads((tmp_path / "capture.json").read_text())["points"] == 160 * 120
    # without the plugin on the path the same selection is a clear error listing what exists
    line = one_error_line(tcf_cli("tcf", "sensor=ideal_depth", ONE, f"hydra.run.dir={tmp_path}"))
    assert "ideal_depth" in line and "kinect" in line


def test_config_works_from_an_installed_wheel(tmp_path):
    """conf/ ships inside the wheel (tcf/conf): an installed tcf composes without the source tree."""
    wheels, site = tmp_path / "wheels", tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation", "-w", str(wheels), str(REPO)],
        check=True, capture_output=True, text=True,
    )
    [wheel] = wheels.glob("tcf_clearing-*.whl")  # the core distribution tcf-clearing
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(site), str(wheel)],
        check=True, capture_output=True, text=True,
    )
    code = "import tcf.config as c; print(c.CONF_DIR)"
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"}
    where = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert where.stdout.strip().startswith(str(site)), where.stderr
    out = subprocess.run(
        [sys.executable, "-m", "tcf.cli.run", "--cfg", "job", "scene=thesis_fig_4_32"],
        cwd=tmp_path, env=env, capture_output=True, text=True,
    )
    assert out.returncode == 0, out.stderr
    assert "thesis_fig_4_32" in out.stdout and "name: kinect" in out.stdout
