"""The Python API (``import tcf``): perceive, plan, run an episode, as a script would use it."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

import tcf
from tcf.api import override_texts
from tcf.errors import ConfigError, TcfError

STATE_FILE = Path(__file__).resolve().parent / "data" / "thesis_fig_4_32_state.json"
pytestmark = [pytest.mark.pybullet, pytest.mark.kinect]


def test_overrides_as_on_the_command_line() -> None:
    assert override_texts(["scene=clutter"], {"scene.num_objects": 3, "output.images": False, "loop.max_iterations": None,
                                              "actions": ["grasp", "push"], "+action_params.nudge.length": 0.02}) == [
        "scene=clutter", "scene.num_objects=3", "output.images=false", "loop.max_iterations=null",
        "actions=[grasp,push]", "+action_params.nudge.length=0.02"]
    assert override_texts((), {"scene.file": Path("/tmp/a b.yaml")}) == ["scene.file=/tmp/a b.yaml"]
    assert override_texts((), {"scene.name": "a, b"}) == ["scene.name='a, b'"]


def test_compose_takes_dotted_overrides() -> None:
    cfg = tcf.compose("config", ["scene=clutter"], seed=4, **{"scene.num_objects": 5, "planner": "native"})
    assert (cfg.scene.num_objects, cfg.seed, cfg.planner.name) == (5, 4, "native")


def test_overrides_given_as_the_config_name_are_one_error_line() -> None:
    with pytest.raises(ConfigError, match="config_name") as err:
        tcf.compose(["scene=packed"])  # type: ignore[arg-type]
    assert "overrides=" in err.value.one_line()


@pytest.mark.parametrize("options, words", [
    ({"sensor.fov_degs": 60}, ["fov_degs", "valid keys are"]),
    ({"robot": "does_not_exist"}, ["unknown robot 'does_not_exist'", "robot=NAME"]),
    ({"seed": "many"}, ["seed", "many"]),
])
def test_bad_override_is_one_error_line(options: dict, words: list[str]) -> None:
    with pytest.raises(ConfigError) as err:
        tcf.compose("config", **options)
    line = err.value.one_line()
    assert "\n" not in line and "fix:" in line, line
    for word in words:
        assert word in line, line


def test_plan_a_state_file() -> None:
    answer = tcf.plan(STATE_FILE, planner="native")
    assert answer.solved and answer.status == "solved" and answer.planner == "native"
    assert answer.plan == ["(push o2 dir1)", "(grasp o2)", "(push o0 dir1)", "(grasp o0)", "(grasp o1)"]
    assert answer.cost == 6 and answer.objects == ["o0", "o1", "o2"]


def test_plan_errors_name_the_fix(tmp_path: Path) -> None:
    with pytest.raises(TcfError) as err:
        tcf.plan(STATE_FILE, planner="nope")
    assert "unknown planner 'nope'" in err.value.one_line()
    with pytest.raises(TcfError) as err:
        tcf.plan(tmp_path / "missing.json")
    assert "missing.json" in err.value.one_line()


def test_perceive_rejects_what_it_cannot_read() -> None:
    with pytest.raises(ConfigError, match="cannot read a int"):
        tcf.perceive(42)  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def episode(tmp_path_factory: pytest.TempPathFactory) -> tcf.Episode:
    run_dir = tmp_path_factory.mktemp("api") / "episode"
    return tcf.run_episode(scene="clutter", seed=5, run_dir=run_dir,
                           **{"scene.num_objects": 2, "loop.max_iterations": 2})


def test_run_episode(episode: tcf.Episode) -> None:
    assert isinstance(episode, tcf.Episode)
    assert episode.objects_initial == 2 and 1 <= episode.iterations <= 2
    assert episode.stop_reason and episode.seconds > 0 and episode.run_dir.is_absolute()
    summary = json.loads((episode.run_dir / "summary.json").read_text())
    assert summary["metrics"] == episode.metrics
    # summary.json maps the scene's names to each iteration's labels; the trace has the reverse
    assert sorted(summary["labels"]) == ["obj0", "obj1"] == sorted(episode.labels)
    trace = json.loads((episode.run_dir / "trace.json").read_text())
    perceived = [it for it in trace["iterations"] if "scene_names" in it]
    assert perceived
    for it in perceived:
        k = it["iteration"]
        assert sorted(it["scene_names"]) == sorted(o["id"] for o in it["objects"])
        for name, per_iteration in summary["labels"].items():
            assert per_iteration[k] == sorted(lab for lab, n in it["scene_names"].items() if n == name)
    first = perceived[0]
    assert first["iteration"] == 0 and any(first["scene_names"].values())  # the objects are named


def test_outputs_are_0644(episode: tcf.Episode) -> None:
    """Every file of a run is readable by others, as a plain open() makes it (not mkstemp's 0600)."""
    files = [p for p in episode.run_dir.rglob("*") if p.is_file()]
    assert any(p.name == "summary.json" for p in files) and any(p.name == "trace.json" for p in files)
    modes = {str(p.relative_to(episode.run_dir)): stat.S_IMODE(p.stat().st_mode) for p in files}
    umask = os.umask(0)
    os.umask(umask)
    assert all(m == 0o666 & ~umask for m in modes.values()), (oct(umask), modes)  # 0644 under the usual 022


def test_perceive_a_cloud_file_and_plan_it(episode: tcf.Episode) -> None:
    cloud_file = episode.run_dir / "cloud.ply"
    seen = tcf.perceive(cloud_file, seed=5)
    trace = json.loads((episode.run_dir / "trace.json").read_text())
    assert seen.count == len(trace["iterations"][0]["objects"]) >= 1  # the episode's first perception
    assert seen.frame == "world" and seen.source["file"] == str(cloud_file.resolve())
    assert all(o.scene_name is None for o in seen.objects)  # a file has no ground truth
    a, b, c, d = seen.plane
    assert c > 0.99 and abs(d + 0.0) < 0.05  # the table top: horizontal, near z = 0 in world
    assert all(0 < o.top_height < 0.3 and len(o.box_dims) == 3 for o in seen.objects)
    answer = tcf.plan(seen, planner="native")
    assert answer.solved and set(answer.goal) == {o.name for o in seen.objects}

    from tcf.cloud_io import load_cloud

    again = tcf.perceive(load_cloud(cloud_file, frame="world"), seed=5)  # a PointCloud in memory
    assert again.count == seen.count and again.facts == seen.facts


def test_import_is_cheap_typed_and_versioned() -> None:
    code = ("import sys, tcf; print(json.dumps(['tcf.api' in sys.modules, tcf.__version__, "
            "(__import__('importlib.resources').resources.files('tcf') / 'py.typed').is_file(), "
            "'tcf.api' in sys.modules]))")
    out = subprocess.run([sys.executable, "-c", "import json; " + code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).parent)
    before, version, typed, _ = json.loads(out.stdout)
    assert not before  # import tcf does not import the API's dependencies (hydra, the pipeline)
    assert version == "0.1.0" and typed


def test_compose_inside_a_callers_hydra(tmp_path: Path) -> None:
    """A script that initialized Hydra itself can call the API; its Hydra is put back after."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    (tmp_path / "mine.yaml").write_text("answer: 42\n")
    with initialize_config_dir(str(tmp_path), version_base=None):
        assert tcf.compose("config", seed=3).seed == 3
        assert GlobalHydra.instance().is_initialized()
        assert compose("mine").answer == 42  # the caller's config search path again
