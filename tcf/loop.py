"""The decision loop (thesis Alg. 1, Sec. 3.6): capture, perceive, decide, act, repeat.

:func:`run_episode` builds the configured backends, then per iteration ``NN``:

1. captures the scene (the arm is home, out of the view) and perceives it (objects ``o0..``
   labelled afresh, Sec. 3.6; the segments over the robot's bin are left out before state
   generation, :mod:`tcf.perception.regions`); no object on the table: the episode is done;
2. generates the symbolic state and decides (:mod:`tcf.decision`): the strategy plans with
   backtracking and sub-goals, its reachability checks behind the physical pre-checks
   (``loop.checks``), and the last resorts (``loop.last_resorts``) decide again when nothing
   is feasible; planner files in ``iter_NN/plan_KK/``;
3. executes the first action (:class:`tcf.execution.Executor`) and records its outcome.

It stops when the table is clear, after ``loop.max_steps_factor`` x the initial object
count iterations, after ``loop.max_failed_iterations`` consecutive iterations without a
feasible action, at ``loop.episode_time_limit`` (also inside an iteration,
:func:`tcf.timeouts.deadline`), when the sensor fails more than
``loop.capture_retries`` times in a row (``capture_failed``; a render past
``sensor.render_timeout`` counts as a failed capture), or when the simulation
explodes (``physics_error``, :mod:`tcf.sanity`). Objects that leave the table (ground
truth) are reported as lost; perception no longer sees them, so they are not retried.
Injected faults (``faults.*``, :mod:`tcf.faults`) wrap the sensor, segmenter, planner and
reachability checker and act in the executor; the loop recovers from them by replanning.

Outputs in ``run_dir``: ``trace.json`` (rewritten after every iteration, and in a
``finally`` when an exception ends the episode), ``summary.json``, ``iter_NN.png``, and
(``output.report``, also when the episode fails) ``report.html`` and ``episode.gif``
(:mod:`tcf.report`). Frames:
``world``; units SI; times wall-clock seconds unless called ``sim_time``.
"""

from __future__ import annotations

import logging
import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig

from tcf.config import LoopConfig
from tcf.decision.last_resorts import decide_with_last_resorts
from tcf.drawing import draw_iteration
from tcf.episode_parts import EpisodeParts, build_episode_parts
from tcf.errors import PhysicsError, SensorError, TimeLimitError
from tcf.evaluation.episode import EpisodeSummary
from tcf.evaluation.matching import label_map
from tcf.evaluation.places import in_bin_footprint, truth_record
from tcf.execution import Outcome
from tcf.faults import FaultInjector
from tcf.interfaces.strategy import FEASIBLE, REACHABILITY_TIMEOUT, Decision, DecisionProblem
from tcf.pipeline import make_world, perceive_state, write_capture, write_resolved
from tcf.registry import to_dataclass
from tcf.signals import Terminated, received
from tcf.timeouts import deadline
from tcf.trace import EpisodeTrace, iteration_line, object_record, state_record, write_json_atomic

log = logging.getLogger("tcf")


def run_episode(cfg: DictConfig, run_dir: Path, registry: Any = None) -> EpisodeSummary:
    """Clear the table of the configured scene; writes ``trace.json``, ``summary.json``, ``iter_NN.png``.

    Args:
        cfg: the composed tcf config (robot, sensor, segmenter, collision, planner,
            reachability, strategy, scene, perception, state, loop).
        run_dir: output folder (created).
        registry: the plugin registry (the discovered one when None).

    Raises:
        The typed errors of the backends (after writing the trace and the summary).
    """
    t_start = time.perf_counter()
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    lcfg: LoopConfig = to_dataclass(cfg.loop, LoopConfig) if cfg.get("loop") is not None else LoopConfig()
    summary = EpisodeSummary(run_dir=str(run_dir.resolve()))
    trace = EpisodeTrace(run_dir / "trace.json")
    world = make_world(cfg, run_dir, registry)
    faults: FaultInjector | None = None
    recorder = _start_animation(cfg, world)
    try:
        write_resolved(cfg, world.scene, run_dir)
        n0 = summary.objects_initial = len(world.scene.objects)
        summary.labels = {o.name: [] for o in world.scene.objects}
        max_iter = lcfg.max_steps_factor * max(n0, 1)
        if lcfg.max_iterations is not None:
            max_iter = min(max_iter, lcfg.max_iterations)
        trace.meta = {
            "scene": world.scene.name, "seed": int(cfg.seed), "objects_initial": n0,
            "scene_objects": [o.name for o in world.scene.objects],
            "backends": {k: (cfg[k].name if cfg.get(k) is not None else None) for k in ("robot", "sensor", "segmenter", "collision", "planner", "reachability")},
            "max_iterations": max_iter, "loop": dict(lcfg.__dict__),
        }
        trace.flush()  # before the backends are built: a failing build still leaves the trace
        ep = build_episode_parts(cfg, lcfg, world, run_dir, registry, trace.meta)
        faults, summary.strategy = ep.faults, str(cfg.strategy.name)
        failed_in_row = 0
        it = 0
        while True:
            if it >= max_iter:
                summary.stop_reason = "iteration_cap" if lcfg.max_iterations is not None and it >= lcfg.max_iterations else "step_limit"
                break
            if faults is not None:
                faults.iteration = it
            record: dict[str, Any] = {"iteration": it, "status": "error"}  # filled in by _iteration
            try:
                # The limit also holds inside an iteration: a slow planner, IK or render is cut off.
                with deadline(lcfg.episode_time_limit - (time.perf_counter() - t_start), what="episode",
                              key="loop.episode_time_limit"):
                    _iteration(it, ep, summary, record)
            except TimeLimitError as exc:
                if exc.key != "loop.episode_time_limit":
                    raise
                # Said with the whole episode's limit and time, not the part left to this iteration.
                whole = TimeLimitError("episode", lcfg.episode_time_limit, exc.key, time.perf_counter() - t_start)
                record["status"], record["error"] = "time_limit", whole.one_line()
            except Terminated as exc:  # SIGTERM / SIGHUP (tcf.signals): the iteration is recorded as cut
                record["status"], record["error"] = "terminated", str(exc)
                raise
            finally:  # a failing iteration still leaves what it got to in the trace
                if faults is not None:
                    record["faults"] = faults.events_of(it)
                summary.iterations = it + 1
                trace.add(record)
            log.info("iter %02d: %s", it, iteration_line(record))
            it += 1
            if record["status"] == "clear":
                summary.stop_reason = "table_clear"
                break
            if record["status"] in ("capture_failed", "physics_error", "time_limit", REACHABILITY_TIMEOUT):
                summary.stop_reason, summary.stop_detail = record["status"], record["error"]
                break
            failed_in_row = 0 if record["status"] == "acted" else failed_in_row + 1
            if failed_in_row >= lcfg.max_failed_iterations:
                summary.stop_reason = "no_feasible_action"
                break
    except BaseException as exc:
        stopped = exc if isinstance(exc, Terminated) else received()  # a signal can surface as an ImportError
        if stopped is None:
            summary.stop_reason = f"error: {type(exc).__name__}: {exc}"
            raise
        summary.stop_reason, summary.stop_detail = "terminated", stopped.name
        if stopped is exc:
            raise
        raise stopped from exc
    finally:
        summary.read_final_places(world.robot)
        if summary.stop_reason == "table_clear" and summary.objects_left:  # perception saw none, some are there
            summary.stop_reason = "objects_unseen"
            summary.stop_detail = (f"perception saw no object, but the ground truth has {len(summary.objects_left)} "
                                   f"on the table ({', '.join(summary.objects_left)}): too small or too flat to be seen")
        summary.times["total"] = time.perf_counter() - t_start
        if faults is not None:
            summary.faults = faults.counts()
        trace.meta["summary"] = summary.to_dict()
        trace.flush()
        write_json_atomic(run_dir / "summary.json", summary.to_dict())
        _finish_report(cfg, run_dir, recorder)
        world.close()
    log.info("episode: %s", summary.one_line())
    return summary


def _start_animation(cfg: DictConfig, world: Any) -> Any:
    """The overview-camera recorder of ``episode.gif`` (``output.animation``), started; None when off."""
    out = cfg.get("output")
    if out is None or not out.get("animation", True) or not out.get("report", True):
        return None
    from tcf.report.animation import OverviewRecorder, overview_camera

    camera = overview_camera(world.scene, int(out.get("animation_width", 256)))
    return OverviewRecorder(world.robot, camera, float(out.get("animation_interval", 4.0))).start()


def _finish_report(cfg: DictConfig, run_dir: Path, recorder: Any) -> None:
    """Write ``episode.gif`` and ``report.html`` (``output.report``); never raises (the episode's error wins)."""
    out = cfg.get("output")
    if recorder is not None:
        recorder.stop()
        try:
            from tcf.report.animation import ANIMATION_FILE

            recorder.write(run_dir / ANIMATION_FILE)
            log.info("animation: %d frames, %.2f s rendering", len(recorder.frames), recorder.render_time)
        except Exception as exc:  # noqa: BLE001
            log.warning("could not write the animation: %s: %s", type(exc).__name__, exc)
    if out is None or out.get("report", True):
        from tcf.report import write_report

        write_report(run_dir)


def _capture(sensor: Any, robot: Any, retries: int, record: dict[str, Any]) -> Any:
    """The sensor's capture, tried ``retries`` more times after a :class:`SensorError` or a render time-out; None when all fail.

    The failures go to ``record["capture_failures"]``, the last one also to ``record["error"]``.
    """
    for attempt in range(retries + 1):
        try:
            return sensor.capture(robot)
        except (SensorError, TimeLimitError) as exc:
            if isinstance(exc, TimeLimitError) and exc.key == "loop.episode_time_limit":
                raise
            record.setdefault("capture_failures", []).append(exc.one_line())
            record["error"] = exc.one_line()
            log.warning("capture %d of %d failed: %s", attempt + 1, retries + 1, exc.one_line())
    return None


def _iteration(it: int, ep: EpisodeParts, summary: EpisodeSummary, record: dict[str, Any]) -> None:
    """One iteration of Alg. 1, filling its trace ``record`` (``status``: clear / acted / no_action /
    capture_failed / physics_error) as it goes."""
    robot, lcfg = ep.world.robot, ep.lcfg
    times = summary.times
    t0 = t_iteration = time.perf_counter()
    cpu_iteration = time.process_time()
    capture = _capture(ep.sensor, robot, lcfg.capture_retries, record)
    times["capture"] += time.perf_counter() - t0
    if capture is None:
        record["status"] = "capture_failed"
        return
    if it == 0:
        write_capture(capture, ep.run_dir, ep.cfg.output.images, ep.cfg.output.cloud)
    over_bin = partial(in_bin_footprint, robot)  # the robot knows where its bin is, as it knows the table
    scene_state = perceive_state(capture.cloud, ep.segmenter, ep.checker, ep.cfg, robot.arm.gripper, exclude=over_bin,
                                 configs=ep.perception_configs)
    if scene_state.excluded:
        log.info("iter %02d: ignored %d segment(s) over the bin", it, len(scene_state.excluded))
    times["perception"] += scene_state.timings["perception"]
    times["state"] += scene_state.timings["state"]
    perception, state = scene_state.perception, scene_state.state
    names = label_map(robot, perception.objects)  # o0.. -> scene names (ground truth), for summary.json
    summary.add_labels(it, names)
    record.update({
        "objects": [object_record(o) for o in perception.objects], "truth": truth_record(robot), "scene_names": names,
        "ignored_over_bin": scene_state.excluded, **state_record(state),
        "plan": None, "decision": None, "action": None, "outcome": None,
        "timings": {"capture": sum(capture.timings.values()), **scene_state.timings,
                    "perception_stages": dict(perception.timings), "state_stages": dict(state.timings) if state else {}},
        "status": "error",  # until the iteration ends
    })
    draw = partial(draw_iteration, ep.run_dir / f"iter_{it:02d}.png", it, capture, perception) if lcfg.images else None
    if not perception.objects:
        record["status"] = "clear"
        if draw:
            draw(None)
        return

    t0 = time.perf_counter()
    checks = ep.checks
    checks.set_obstacles([np.asarray(o.hull_vertices, float) for o in perception.objects])
    # Too wide is not excluded from the goal: a merged segment of two objects looks wide, and
    # pushing it (the planner's answer to the rejected grasp) may separate them. Two touching
    # at the same height it moved together, step after step: perception cuts those by colour
    # (perception.split_color_delta) before they get here.
    xyz = capture.cloud.xyz  # the table's points not over the bin, gathered once (not twice)
    table_points = xyz[perception.tabletop.table_mask & ~over_bin(xyz)]
    checks.update(perception.objects, perception.plane, state.state.facts, table_points)
    record["timings"]["checks"] = time.perf_counter() - t0  # the physical pre-checks' set-up for this scene

    def decide(state_result: Any, subdir: str) -> Decision:
        return ep.strategy.decide(DecisionProblem(
            state_result, ep.planner, checks, robot.joint_positions(), ep.run_dir / f"iter_{it:02d}" / subdir,
            lcfg.max_backtracks, lcfg.relational_subgoals))

    decision, superseded = decide_with_last_resorts(decide, state, checks, ep.last_resorts)
    for key, first in superseded:  # the decisions a last resort replaced: counted and traced
        log.info("iter %02d: %s; decided again (%s)", it, first.message or first.status, key)
        summary.add_decision(first, superseded=True)
        record[key] = {"first_decision": first.to_dict()}
    summary.add_decision(decision)
    record["decision"] = decision.to_dict()
    if checks.predictions:  # the look-ahead's predictions of the actions it simulated (predictor=...)
        record["predictions"] = list(checks.predictions)
    record["plan"] = decision.plan
    record["timings"].update(decision.timings)
    # capture -> decided (a checked first action, or none): every stage above, last resorts included
    record["timings"]["decision_latency"] = time.perf_counter() - t_iteration
    record["timings"]["decision_cpu"] = time.process_time() - cpu_iteration  # this process's CPU s (all threads)
    if draw:
        draw(decision)
    if decision.status == REACHABILITY_TIMEOUT:  # no answer in time: the episode stops, saying so
        record["status"], record["error"] = REACHABILITY_TIMEOUT, decision.message
        log.warning("iter %02d: %s", it, decision.message)
        return
    if decision.status != FEASIBLE or decision.action is None or decision.reachability is None:
        record["status"] = "no_action"
        log.info("iter %02d: no feasible action (%s: %s)", it, decision.status, decision.message)
        return

    action = decision.action
    obj = next(o for o in perception.objects if o.name == action.obj)
    cloud = capture.cloud.xyz
    ep.executor.observe(cloud[over_bin(cloud)], perception.objects)  # where a grasped object is released
    t0 = time.perf_counter()
    inside = np.asarray(obj.top_centroid, float) - 0.01 * np.asarray(obj.normal, float)
    record["action"] = action.pddl
    summary.add_action(action.kind, ep.executor.kinds.of(action).removes)
    try:
        outcome: Outcome = ep.executor.execute(action, decision.reachability, inside)
    except PhysicsError as exc:
        times["execution"] += time.perf_counter() - t0
        record["status"], record["error"] = "physics_error", exc.one_line()
        log.error("iter %02d: %s", it, exc.one_line())
        return
    times["execution"] += time.perf_counter() - t0
    summary.add_outcome(outcome)
    record["outcome"] = outcome.to_dict()
    record["timings"]["execution"] = outcome.time
    record["status"] = "acted"
