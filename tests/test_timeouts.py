"""Time limits (issue 7): :mod:`tcf.timeouts` on real slow calls, and each configured limit hit for real.

Every test triggers a limit with a tiny value on a real call and checks the typed outcome and
that its message names the config key. No test asserts how long anything took: only that the
limit was hit (DESIGN.md: timings live in benchmarks).
"""

from __future__ import annotations

import json
import pickle
import signal
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from tcf.errors import TcfError, TimeLimitError
from tcf.timeouts import call_with_deadline, deadline, time_left


def busy_python(seconds: float = 30.0) -> int:
    """Python bytecode for up to ``seconds`` (interruptible between bytecodes)."""
    end, n = time.monotonic() + seconds, 0
    while time.monotonic() < end:
        n += 1
    return n


def native_sum() -> int:
    """One C call that holds the interpreter for a while (about a second): no bytecode runs inside."""
    return sum(range(30_000_000))


# --- tcf.timeouts ------------------------------------------------------------------------------


def test_python_loop_is_interrupted_with_a_typed_error_naming_the_key() -> None:
    with pytest.raises(TimeLimitError) as info:
        with deadline(0.05, what="busy loop", key="test.busy_limit"):
            busy_python()
    err = info.value
    assert isinstance(err, TcfError) and err.key == "test.busy_limit" and err.limit == 0.05
    assert "busy loop exceeded its time limit of 0.05 s (test.busy_limit" in err.one_line()
    assert "fix: raise test.busy_limit" in err.one_line()


def test_blocking_sleep_is_interrupted() -> None:
    with pytest.raises(TimeLimitError, match="test.sleep_limit"):
        with deadline(0.05, what="sleep", key="test.sleep_limit"):
            time.sleep(30)


def test_native_call_is_reported_when_it_returns() -> None:
    """A C call cannot be interrupted: the block still never ends normally past its deadline."""
    with pytest.raises(TimeLimitError, match="test.native_limit"):
        with deadline(0.01, what="native sum", key="test.native_limit"):
            native_sum()


def test_swallowed_interrupt_is_raised_at_the_end_of_the_block() -> None:
    with pytest.raises(TimeLimitError, match="test.swallowed"):
        with deadline(0.05, what="stubborn code", key="test.swallowed"):
            try:
                busy_python()
            except BaseException:  # code that swallows everything
                pass


def test_broad_except_exception_does_not_swallow_the_interrupt() -> None:
    reached = []
    with pytest.raises(TimeLimitError):
        with deadline(0.05, what="library", key="test.library"):
            try:
                busy_python()
            except Exception:  # a library's catch-all: the interrupt is not an Exception
                reached.append("swallowed")
            reached.append("went on")
    assert reached == []


@pytest.mark.parametrize("outer, inner, key", [(0.05, 30.0, "test.outer"), (30.0, 0.05, "test.inner")])
def test_nested_deadlines_raise_the_one_that_ends_first(outer: float, inner: float, key: str) -> None:
    with pytest.raises(TimeLimitError) as info:
        with deadline(outer, what="outer", key="test.outer"):
            with deadline(inner, what="inner", key="test.inner"):
                busy_python()
    assert info.value.key == key


def test_finished_block_leaves_no_timer_or_handler_behind() -> None:
    before = signal.getsignal(signal.SIGALRM)
    with deadline(30.0, what="quick", key="test.quick") as d:
        assert d.mechanism == "signal" and 0 < time_left() <= 30.0
        value = sum(range(10))
    assert value == 45 and time_left() == float("inf")
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) == before


def test_no_limit_and_used_up_limit() -> None:
    with deadline(None, what="unbounded", key="test.none") as d:
        assert d.mechanism == "none" and time_left() == float("inf")
    with pytest.raises(TimeLimitError, match="test.spent"):
        with deadline(0.0, what="spent budget", key="test.spent"):
            pytest.fail("the block must not run")
    with pytest.raises(ValueError):
        deadline(float("nan"), what="x", key="test.nan")


def test_worker_thread_uses_the_watchdog() -> None:
    """Outside the main thread SIGALRM is not available: an injected exception stops the loop."""
    box: dict[str, object] = {}

    def work() -> None:
        try:
            with deadline(0.05, what="thread loop", key="test.thread") as d:
                box["mechanism"] = d.mechanism
                busy_python()
        except TimeLimitError as exc:
            box["error"] = exc

    t = threading.Thread(target=work)
    t.start()
    t.join(60)
    assert box["mechanism"] == "watchdog"
    assert isinstance(box.get("error"), TimeLimitError) and box["error"].key == "test.thread"


def test_call_with_deadline_abandons_a_call_that_does_not_return() -> None:
    release = threading.Event()
    try:
        with pytest.raises(TimeLimitError, match="test.abandon"):
            call_with_deadline(release.wait, 60, seconds=0.05, what="wait", key="test.abandon", abandon=True)
    finally:
        release.set()  # let the abandoned worker finish
    assert call_with_deadline(sum, [1, 2], seconds=5, what="sum", key="test.sum") == 3
    assert call_with_deadline(sum, [1, 2], seconds=5, what="sum", key="test.sum", abandon=True) == 3
    with pytest.raises(ZeroDivisionError):
        call_with_deadline(lambda: 1 / 0, seconds=5, what="div", key="test.div", abandon=True)


def test_time_limit_error_survives_pickling() -> None:
    """Launchers (joblib, Ray) pickle a job's exception."""
    err = pickle.loads(pickle.dumps(TimeLimitError("episode", 900.0, "loop.episode_time_limit", 901.0)))
    assert err.key == "loop.episode_time_limit" and err.limit == 900.0 and "900 s" in err.one_line()


# --- planners: a timeout is a planner outcome; the decision fails cleanly ----------------------


def _timeout_prone_native(time_limit: float):  # type: ignore[no-untyped-def]
    pytest.importorskip("tcf_native_planner", exc_type=ModuleNotFoundError)
    from tcf_native_planner.config import NativeConfig
    from tcf_native_planner.planner import create

    # Uniform-cost search without pruning: thousands of expansions on 10 objects.
    return create(NativeConfig(time_limit=time_limit, heuristic="zero", prune=False, max_nodes=10**9))


class _NoReachability:
    def check(self, action, q_start):  # type: ignore[no-untyped-def]
        raise AssertionError("a timed-out plan has no first action to check")


@pytest.mark.native
def test_planner_timeout_fails_the_decision_and_names_the_key() -> None:
    from tcf.decision.backtracking import plan_with_backtracking
    from tcf.interfaces.strategy import PLANNER_FAILED
    from tcf.planning.random_states import random_state

    state = SimpleNamespace(state=random_state(10, 3), actions={})
    decision = plan_with_backtracking(state, _timeout_prone_native(1e-6), _NoReachability(), [0.0] * 7)
    assert decision.status == PLANNER_FAILED and decision.action is None
    assert decision.plans[-1]["status"] == "timeout"
    assert "planner.time_limit" in decision.message and decision.dropped == []


@pytest.mark.native
def test_planner_timeout_in_the_relational_sub_goals_drops_nothing() -> None:
    """The full goal is unsolvable (a deadlocked pair); planning one object alone times out: that
    says nothing about the object, so it is not dropped as 'relationally blocked'."""
    from tcf_native_planner.config import NativeConfig
    from tcf_native_planner.planner import create

    from tcf.objects import DIRECTIONS
    from tcf.decision.backtracking import plan_with_backtracking
    from tcf.interfaces.strategy import PLANNER_FAILED
    from tcf.planning.random_states import random_state

    base = random_state(10, 3)
    a, b = base.objects[0], base.objects[1]
    for x, y in ((a, b), (b, a)):  # each blocks the other's grasp and every push
        base.facts.add(("block_grasp", x, y))
        base.facts |= {("block_push", x, y, d) for d in DIRECTIONS}
    exact = create(NativeConfig())  # pruned: proves the full goal unsolvable at once
    slow = _timeout_prone_native(1e-6)

    class SinglesTimeOut:
        def plan(self, state, workdir=None):  # type: ignore[no-untyped-def]
            return (slow if len(state.goal_objects) == 1 else exact).plan(state, workdir)

    decision = plan_with_backtracking(SimpleNamespace(state=base, actions={}), SinglesTimeOut(),
                                      _NoReachability(), [0.0] * 7)
    assert decision.plans[0]["status"] == "unsolvable" and decision.plans[-1]["status"] == "timeout"
    assert decision.status == PLANNER_FAILED and decision.dropped == []
    assert "planner.time_limit" in decision.message and "alone" in decision.message


# --- rendering: sensor.render_timeout on the real PyBullet renderer ---------------------------


@pytest.fixture(scope="module")
def pybullet_scene_robot():  # type: ignore[no-untyped-def]
    pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
    from tcf.registry import BuildContext, discover
    from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

    registry = discover()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    box = ObjectSpec(name="box", shape="box", size=[0.05, 0.05, 0.05], position=[0.5, 0.0, 0.025], rpy=[0.0, 0.0, 0.0])
    robot.load_scene(SceneSpec(name="one-box", table=TableSpec(), bin=BinSpec(), objects=[box]))
    yield robot
    robot.close()


@pytest.mark.pybullet
@pytest.mark.render
@pytest.mark.parametrize("sensor", [pytest.param("kinect", marks=pytest.mark.kinect),
                                    pytest.param("stereo", marks=pytest.mark.stereo)])
def test_render_timeout_raises_naming_the_key(pybullet_scene_robot, sensor: str) -> None:  # type: ignore[no-untyped-def]
    from tcf.registry import BuildContext, discover

    pytest.importorskip(f"tcf_{sensor}", exc_type=ModuleNotFoundError)
    registry = discover()
    cfg = registry.get("sensor", sensor).config(render_timeout=1e-4)
    with pytest.raises(TimeLimitError) as info:
        registry.create("sensor", cfg, BuildContext(seed=0)).capture(pybullet_scene_robot)
    assert info.value.key == "sensor.render_timeout"
    assert f"{sensor}: robot.render of camera" in info.value.one_line()
    # The default limit leaves a normal capture alone.
    registry.create("sensor", registry.get("sensor", sensor).config(), BuildContext(seed=0)).capture(pybullet_scene_robot)


@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
@pytest.mark.render
def test_cli_render_timeout_is_a_failed_capture(tcf_cli, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """A render past its limit is a frame that did not arrive: captured again, then a clean stop naming the key."""
    run = tmp_path / "run"
    out = tcf_cli("tcf", "sensor.render_timeout=0.0001", "scene.num_objects=2", "loop.max_iterations=1",
                  "loop.capture_retries=1", "loop.images=false", "output.images=false", "output.cloud=false",
                  f"hydra.run.dir={run}")
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr[-2000:]
    summary = json.loads((run / "summary.json").read_text())
    assert summary["stop_reason"] == "capture_failed" and "sensor.render_timeout" in summary["stop_detail"]
    failures = json.loads((run / "trace.json").read_text())["iterations"][0]["capture_failures"]
    assert len(failures) == 2 and all("sensor.render_timeout" in f for f in failures)


@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_episode_time_limit_cuts_a_call_inside_an_iteration(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """A capture that would take 10 min under a 15 s episode limit: cut inside it, a clean stop, the record kept."""
    from hydra import compose, initialize_config_dir

    import tcf.loop as loop
    from tcf.config import CONF_DIR, register_configs
    from tcf.registry import get_registry

    register_configs(get_registry())
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=["scene.num_objects=2", "loop.episode_time_limit=15", "loop.images=false",
                                           "output.images=false", "output.cloud=false"])
    entered = []
    original = loop._capture

    def hanging_capture(*args, **kwargs):  # type: ignore[no-untyped-def]
        entered.append(True)
        time.sleep(600)
        return original(*args, **kwargs)

    monkeypatch.setattr(loop, "_capture", hanging_capture)
    summary = loop.run_episode(cfg, tmp_path)
    assert entered, "the iteration started (the world was built within the limit)"
    assert summary.stop_reason == "time_limit" and "loop.episode_time_limit" in summary.stop_detail
    assert "time limit of 15 s" in summary.stop_detail
    record = json.loads((tmp_path / "trace.json").read_text())["iterations"][0]
    assert record["status"] == "time_limit" and "objects" not in record  # cut before perception
    assert json.loads((tmp_path / "summary.json").read_text())["stop_reason"] == "time_limit"


@pytest.mark.native
def test_cli_planner_timeout_ends_the_episode_cleanly(tcf_cli, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """A planner that always times out: no action, the episode stops by its rule (no crash)."""
    run = tmp_path / "run"
    out = tcf_cli("tcf", "planner=native", "planner.time_limit=1e-9", "planner.max_nodes=1", "scene.num_objects=3",
                  "loop.images=false", "output.images=false", "output.cloud=false", f"hydra.run.dir={run}")
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.result["stop_reason"] == "no_feasible_action"
    trace = json.loads((run / "trace.json").read_text())
    decision = trace["iterations"][0]["decision"]
    # The 1e-9 s limit holds from the call's start (grounding included), before any expansion.
    assert decision["status"] == "planner_failed" and "(planner.time_limit)" in decision["message"]


def _planner_children() -> list[str]:
    """Running (not zombie) Fast Downward processes started by this test process."""
    import os
    import subprocess

    out = subprocess.run(["ps", "-eo", "pid=,ppid=,stat=,args="], capture_output=True, text=True).stdout
    mine = str(os.getpid())
    return [line for line in out.splitlines()
            if line.split()[1] == mine and not line.split()[2].startswith("Z") and "downward" in line]


@pytest.mark.planner
@pytest.mark.parametrize("backend", [pytest.param("fast_downward", marks=pytest.mark.fast_downward),
                                     pytest.param("unified_planning", marks=pytest.mark.unified_planning)])
def test_outer_deadline_interrupts_a_planner_call_and_leaves_no_process(backend: str) -> None:
    """An episode deadline cutting a long planner call: TimeLimitError, and no planner process left behind."""
    pytest.importorskip(f"tcf_{backend}", exc_type=ModuleNotFoundError)
    from tcf.planning.random_states import random_state
    from tcf.registry import BuildContext, discover

    planner = discover().create("planner", {"name": backend, "time_limit": 60}, BuildContext())
    with pytest.raises(TimeLimitError, match="loop.episode_time_limit"):
        with deadline(1.0, what="episode", key="loop.episode_time_limit"):
            planner.plan(random_state(14, 1))  # blind search needs more than 10 s here
    assert _planner_children() == []


@pytest.mark.pybullet
@pytest.mark.ompl
def test_outer_deadline_cuts_an_ompl_solve_through_its_python_callback() -> None:
    """OMPL's C++ solve calls the Python state validity checker: an episode deadline raises there,
    unwinds through OMPL, and the checker still plans afterwards."""
    pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
    pytest.importorskip("ompl", exc_type=ModuleNotFoundError)
    from tcf.registry import BuildContext, discover

    registry = discover()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    try:
        checker = registry.create("reachability", {"name": "ompl", "planning_time": 60.0, "try_direct": False},
                                  BuildContext(seed=0, robot=robot))
        real = checker.collision.in_collision

        def slow(q):  # type: ignore[no-untyped-def]
            time.sleep(0.002)  # a slow validity check: the search needs far longer than the deadline
            return real(q)

        checker.collision.in_collision = slow
        q0 = robot.arm.home.copy()
        goal = q0.copy()
        goal[0] += 1.0
        with pytest.raises(TimeLimitError, match="loop.episode_time_limit"):
            with deadline(0.3, what="episode", key="loop.episode_time_limit"):
                checker.plan(q0, goal)
        checker.collision.in_collision = real
        path, why = checker.plan(q0, goal)
        assert why is None and path is not None
    finally:
        robot.close()
