"""Fault injection (``faults.*``, tcf/faults.py) and physics sanity (tcf/sanity.py).

The episode tests run the CLI as a user would, each fault at probability 1 so its effect and
the loop's recovery (retry, replan, backtrack, clean stop) are certain; the unit tests pin
the geometry of the injected moves and the seeded streams.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from tcf.cloud import PointCloud
from tcf.config import CONF_DIR, register_configs
from tcf.errors import ConfigError, PhysicsError, SensorError
from tcf.faults import FaultInjector, FaultsConfig, FaultySegmenter, FaultySensor, after_push, place_with_fault
from tcf.plane import Plane
from tcf.pose import Pose
from tcf.registry import BuildContext, get_registry
from tcf.sanity import Workspace, check_world
from tcf.scenes.geometry import penetration
from tcf.scenes.resolve import object_prism
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

pytestmark = pytest.mark.pybullet
FAST = ("loop.images=false", "output.images=false", "output.cloud=false")


def _episode(tcf_cli, tmp_path: Path, *overrides: str) -> tuple[dict, dict, dict]:
    out = tcf_cli("tcf", *FAST, *overrides, f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-2000:]
    assert "Traceback" not in out.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    trace = json.loads((tmp_path / "trace.json").read_text())
    return out.result, summary, trace


# --- the loop recovers, or stops cleanly with the reason -------------------------------------
def test_a_sensor_that_never_delivers_stops_the_episode_with_the_reason(tcf_cli, tmp_path) -> None:
    result, summary, trace = _episode(tcf_cli, tmp_path, "scene=clutter", "scene.num_objects=2",
                                      "faults.missed_capture=1", "loop.capture_retries=2")
    assert result["stop_reason"] == "capture_failed" and "missed capture" in summary["stop_detail"]
    first = trace["iterations"][0]
    assert first["status"] == "capture_failed" and len(first["capture_failures"]) == 3
    assert summary["faults"] == {"missed_capture": 3} and summary["iterations"] == 1


def _seed_where_first_capture_fails_once() -> int:
    """A seed whose missed-capture stream fires on the first draw of p = 0.5 and not on the second."""
    for seed in range(100):
        draws = np.random.default_rng([seed, 5]).random(2)
        if draws[0] < 0.5 <= draws[1]:
            return seed
    raise AssertionError("no such seed below 100")


def test_a_missed_capture_is_captured_again(tcf_cli, tmp_path) -> None:
    seed = _seed_where_first_capture_fails_once()
    _, summary, trace = _episode(tcf_cli, tmp_path, "scene=clutter", "scene.num_objects=2", f"scene.seed={seed}",
                                 f"seed={seed}", "faults.missed_capture=0.5", "loop.max_iterations=1")
    first = trace["iterations"][0]
    assert len(first["capture_failures"]) == 1 and first["status"] in ("acted", "no_action", "clear")
    assert first["objects"], "the second capture was perceived"
    assert summary["stop_reason"] != "capture_failed"


def test_planner_timeouts_end_the_iterations_without_an_action(tcf_cli, tmp_path) -> None:
    result, summary, trace = _episode(tcf_cli, tmp_path, "scene=clutter", "scene.num_objects=2",
                                      "faults.planner_timeout=1")
    assert result["stop_reason"] == "no_feasible_action" and summary["actions"] == {"grasp": 0, "push": 0}
    for rec in trace["iterations"]:
        assert rec["status"] == "no_action" and "timeout" in rec["decision"]["message"]
        assert rec["faults"] and all(f["fault"] == "planner_timeout" for f in rec["faults"])


def test_ik_failures_are_backtracked(tcf_cli, tmp_path) -> None:
    result, _, trace = _episode(tcf_cli, tmp_path, "scene=clutter", "scene.num_objects=2", "faults.ik_failure=1",
                                "loop.max_iterations=1")
    backtracks = trace["iterations"][0]["decision"]["backtracks"]
    assert backtracks and all("fault injection" in b["reason"] for b in backtracks)
    assert any("ik_unfeasible" in json.dumps(b) for b in backtracks)
    assert result["actions"] == {"grasp": 0, "push": 0}


def test_a_slipping_grasp_is_replanned(tcf_cli, tmp_path) -> None:
    _, summary, trace = _episode(tcf_cli, tmp_path, "scene=clutter", "scene.num_objects=1", "faults.grasp_slip=1",
                                 "loop.max_iterations=2")
    grasps = [r for r in trace["iterations"] if r["action"] and r["action"].startswith("(grasp")]
    assert len(grasps) == 2, "the second iteration grasps the object again"
    for rec in grasps:
        assert rec["outcome"]["result"] == "slipped"
        assert any(s["segment"] == "lift_until_slip" for s in rec["outcome"]["trajectories"])
    assert summary["objects_left"] and summary["faults"] == {"grasp_slip": 2}


def test_bad_fault_level_is_one_line(tcf_cli, tmp_path) -> None:
    out = tcf_cli("tcf", "faults.grasp_slip=1.5", f"hydra.run.dir={tmp_path}")
    assert out.returncode != 0 and "Traceback" not in out.stderr
    line = out.stderr.strip().splitlines()[-1]
    assert "faults.grasp_slip" in line and "probability" in line and "fix:" in line


def test_realistic_preset_composes() -> None:
    register_configs(get_registry())
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=["faults=realistic", "faults.grasp_slip=0.2"])
    assert cfg.faults.push_noise == 0.01 and cfg.faults.grasp_slip == 0.2
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        assert not FaultsConfig(**compose("config").faults).any


# --- the seeded streams ---------------------------------------------------------------------
def test_streams_are_seeded_and_independent() -> None:
    def draws(cfg: FaultsConfig, seed: int) -> list[bool]:
        f = FaultInjector(cfg, seed)
        return [f.fires("grasp_slip", cfg.grasp_slip) for _ in range(50)]

    slip = FaultsConfig(grasp_slip=0.3)
    both = FaultsConfig(grasp_slip=0.3, ik_failure=0.5)
    assert draws(slip, 4) == draws(slip, 4) == draws(both, 4)
    assert draws(slip, 4) != draws(slip, 5)
    with pytest.raises(ConfigError, match="faults.ik_failure"):
        FaultsConfig(ik_failure=-0.1)


def test_missed_capture_raises_a_sensor_error() -> None:
    sensor = FaultySensor(SimpleNamespace(capture=lambda robot: "frame"), FaultInjector(FaultsConfig(missed_capture=1.0), 0))
    with pytest.raises(SensorError, match="missed capture"):
        sensor.capture(None)
    assert FaultySensor(SimpleNamespace(capture=lambda robot: "frame"), FaultInjector(FaultsConfig(), 0)).capture(None) == "frame"


def _two_blobs() -> tuple[PointCloud, np.ndarray]:
    rng = np.random.default_rng(0)
    a = rng.uniform([0.40, -0.05, 0.0], [0.46, 0.05, 0.05], (400, 3))
    b = rng.uniform([0.50, -0.03, 0.0], [0.54, 0.03, 0.04], (300, 3))
    return PointCloud(np.vstack([a, b]), "world"), np.r_[np.zeros(400, int), np.ones(300, int)]


def test_segmentation_split_and_merge() -> None:
    cloud, ids = _two_blobs()
    plane = Plane(np.array([0.0, 0.0, 1.0, 0.0]), "world")
    inner = SimpleNamespace(segment=lambda c, p: ids)
    split = FaultySegmenter(inner, FaultInjector(FaultsConfig(segmentation_split=1.0), 0)).segment(cloud, plane)
    assert len(np.unique(split)) == 3
    halves = [np.flatnonzero(split == k) for k in np.unique(split)]
    assert all(len(h) >= 150 for h in halves)  # cut at the median: two halves of the cut segment
    merged = FaultySegmenter(inner, FaultInjector(FaultsConfig(segmentation_merge=1.0), 0)).segment(cloud, plane)
    assert len(np.unique(merged)) == 1
    untouched = FaultySegmenter(inner, FaultInjector(FaultsConfig(), 0)).segment(cloud, plane)
    assert np.array_equal(untouched, ids)


# --- injected moves on a real PyBullet world ------------------------------------------------
def _scene() -> SceneSpec:
    return SceneSpec(name="faults", table=TableSpec(), bin=BinSpec(), objects=[
        ObjectSpec("a", "box", [0.04, 0.04, 0.05], [0.55, 0.0, 0.025]),
        ObjectSpec("b", "box", [0.04, 0.04, 0.05], [0.55, 0.07, 0.025]),
    ])


@pytest.fixture
def world():
    registry = get_registry()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    robot.load_scene(_scene())
    yield robot
    robot.close()


def _prisms(robot):
    specs = {o.name: o for o in robot.scene.objects}
    import dataclasses

    return {n: object_prism(dataclasses.replace(specs[n], position=list(p.translation), rpy=list(p.rpy)))
            for n, p in robot.object_poses().items()}


def test_push_noise_moves_and_turns_the_object(world) -> None:
    faults = FaultInjector(FaultsConfig(push_noise=0.01, push_noise_rotation=0.1), 0)
    before = world.object_poses()["a"]
    after_push(world, faults, "a", np.array([1.0, 0.0, 0.0]))
    after = world.object_poses()["a"]
    event = faults.events[0]
    assert event["fault"] == "push_noise" and event["object"] == "a"
    assert np.allclose(after.translation[:2] - before.translation[:2], event["offset"][:2], atol=0.003)
    yaw = np.arctan2(after.rotation[1, 0], after.rotation[0, 0])
    assert yaw == pytest.approx(event["yaw"], abs=0.02)


def test_a_move_into_another_object_is_shortened_or_skipped(world) -> None:
    faults = FaultInjector(FaultsConfig(), 0)
    # 8 cm towards b, whose face is 3 cm away: the full and the half move would enter it.
    moved = place_with_fault(world, faults, "push_noise", "a", np.array([0.0, 0.08, 0.0]), 0.0)
    prisms = _prisms(world)
    assert moved and faults.events[0]["offset"][1] == pytest.approx(0.02)
    assert penetration(prisms["a"], prisms["b"]) <= 1e-3
    assert not place_with_fault(world, faults, "push_noise", "a", np.array([0.0, 0.5, 0.0]), 0.0) or \
        penetration(*_prisms(world).values()) <= 1e-3


def test_a_brushed_neighbour_moves_along_the_push(world) -> None:
    faults = FaultInjector(FaultsConfig(neighbour_push=1.0, neighbour_push_distance=0.02), 0)
    before = world.object_poses()["b"].translation
    after_push(world, faults, "a", np.array([1.0, 0.0, 0.0]))
    moved = world.object_poses()["b"].translation - before
    assert faults.events[0]["fault"] == "neighbour_push" and faults.events[0]["object"] == "b"
    assert moved[0] == pytest.approx(0.02, abs=0.004) and abs(moved[1]) < 0.004


# --- physics sanity ---------------------------------------------------------------------------
def test_a_body_thrown_out_of_the_workspace_is_an_error(world) -> None:
    space = Workspace.around(world.scene)
    check_world(world, space, "at rest")  # a settled scene is fine
    world.set_object_pose("b", Pose(np.eye(3), [6.0, 0.0, 0.5], "world", "b"))
    with pytest.raises(PhysicsError, match="object b was thrown out of the workspace"):
        check_world(world, space, "after the test's throw")


def test_a_non_finite_pose_is_an_error() -> None:
    pose = Pose(np.eye(3), [0.5, 0.0, 0.02], "world", "a")
    bad = SimpleNamespace(translation=np.array([np.nan, 0.0, 0.0]), rotation=np.eye(3))
    scene = SimpleNamespace(table=TableSpec())
    robot = SimpleNamespace(joint_positions=lambda: np.zeros(7), object_poses=lambda: {"a": pose, "b": bad})
    with pytest.raises(PhysicsError, match="object b has a non-finite pose") as err:
        check_world(robot, Workspace.around(scene), "in a test")
    assert "robot.time_step" in err.value.one_line()
    robot.joint_positions = lambda: np.array([0.0, np.inf])
    with pytest.raises(PhysicsError, match="non-finite arm joint values"):
        check_world(robot, Workspace.around(scene), "in a test")


def test_an_exploding_simulation_ends_the_episode_with_physics_error(tmp_path, monkeypatch) -> None:
    """An object thrown away mid-action: the episode stops with the reason; trace and summary are written."""
    from tcf.execution import Executor
    from tcf.loop import run_episode

    register_configs(get_registry())
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=["scene=clutter", "scene.num_objects=2", *FAST])
    original = Executor.move

    def exploding_move(self, name, waypoints, speed, log_to):
        original(self, name, waypoints, speed, log_to)
        if name in ("to_grasp", "to_pushing"):  # in contact with the object: the engine "explodes"
            victim = sorted(self.robot.object_poses())[0]
            self.robot.set_object_pose(victim, Pose(np.eye(3), [0.5, 0.0, 30.0], "world", victim))
            original(self, "after_explosion", [self.robot.joint_positions()], speed, log_to)

    monkeypatch.setattr(Executor, "move", exploding_move)
    summary = run_episode(cfg, tmp_path)
    assert summary.stop_reason == "physics_error" and "thrown out of the workspace" in summary.stop_detail
    trace = json.loads((tmp_path / "trace.json").read_text())
    assert trace["iterations"][-1]["status"] == "physics_error" and trace["iterations"][-1]["action"]
    assert json.loads((tmp_path / "summary.json").read_text())["stop_reason"] == "physics_error"


def test_ctrl_c_leaves_the_trace_and_the_summary(tmp_path) -> None:
    """SIGINT mid-episode (a user's Ctrl-C): the iterations done so far and the reason are on disk."""
    import os
    import signal
    import subprocess
    import sys
    import time

    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    proc = subprocess.Popen([str(Path(sys.executable).parent / "tcf"), "scene=clutter", "scene.num_objects=4", *FAST,
                             f"hydra.run.dir={tmp_path}"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    trace_path = tmp_path / "trace.json"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and proc.poll() is None:
        if trace_path.is_file() and json.loads(trace_path.read_text() or "{}").get("iterations"):
            break
        time.sleep(0.2)
    assert proc.poll() is None, "the episode ended before the test could interrupt it"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode != 0 and "Traceback" not in err
    trace = json.loads(trace_path.read_text())
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert len(trace["iterations"]) >= 1 and summary["iterations"] == len(trace["iterations"])
    assert summary["stop_reason"].startswith("error: KeyboardInterrupt")
    assert trace["meta"]["summary"]["stop_reason"] == summary["stop_reason"]
