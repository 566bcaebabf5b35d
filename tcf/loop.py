"""The decision loop (thesis Alg. 1, Sec. 3.6): capture, perceive, plan with backtracking, act, repeat.

:func:`run_episode` builds the configured backends, then per iteration ``NN``:

1. captures the scene (the arm is home, out of the view) and perceives it (objects ``o0..``
   labelled afresh, Sec. 3.6); no object on the table: the episode is done;
2. generates the symbolic state and plans with backtracking and sub-goals
   (:func:`tcf.decision.backtracking.plan_with_backtracking`; planner files in
   ``iter_NN/plan_KK/``);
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
``finally`` when an exception ends the episode), ``summary.json``, ``iter_NN.png``. Frames:
``world``; units SI; times wall-clock seconds unless called ``sim_time``.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
from omegaconf import DictConfig

from tcf.action_checks import PhysicalChecks
from tcf.config import LoopConfig
from tcf.errors import PhysicsError, SensorError, TimeLimitError
from tcf.evaluation.episode import EpisodeSummary
from tcf.evaluation.places import classify, in_bin_footprint
from tcf.execution import ExecutionParams, Executor, Outcome
from tcf.faults import FaultInjector, FaultsConfig, FaultyPlanner, FaultyReachability, FaultySegmenter, FaultySensor
from tcf.interfaces.strategy import FEASIBLE, NO_PLAN, Decision, DecisionProblem
from tcf.registry import BuildContext, to_dataclass
from tcf.sanity import Workspace
from tcf.timeouts import deadline
from tcf.symbolic import format_fact
from tcf.trace import EpisodeTrace, write_json_atomic

log = logging.getLogger("tcf")


def drop_bin_segments(scene_state: Any, robot: Any, checker: Any, cfg: DictConfig) -> list[dict[str, Any]]:
    """Remove the segments over the bin from ``scene_state`` (relabel ``o0..``, regenerate the state).

    The robot knows where its bin is, as it knows the table. Returns what was removed (for
    the trace); the state generation time is added to ``scene_state.timings["state"]``.
    """
    import dataclasses

    from tcf.pipeline import action_kinds, state_config
    from tcf.state.generator import generate_state

    perception = scene_state.perception
    keep = [o for o in perception.objects if not in_bin_footprint(robot, np.asarray(o.centroid, float))]
    if len(keep) == len(perception.objects):
        return []
    removed = [{"id": o.name, "centroid": [round(float(v), 4) for v in o.centroid], "points": int(len(o.points))}
               for o in perception.objects if o not in keep]
    # Relabel o0..oK-1 in the old order; the per-point labels follow (dropped ones become -1).
    old_index = {o.name: k + 1 for k, o in enumerate(perception.objects)}
    renamed = [dataclasses.replace(o, name=f"o{k}") for k, o in enumerate(keep)]
    lut = np.full(len(perception.objects) + 1, -1, np.int32)
    lut[0] = 0
    for k, o in enumerate(keep):
        lut[old_index[o.name]] = k + 1
    labels = np.asarray(perception.labels)
    perception.labels = np.where(labels > 0, lut[np.clip(labels, 0, None)], labels).astype(np.int32)
    perception.objects = renamed
    t0 = time.perf_counter()
    scene_state.state = generate_state(renamed, perception.plane, checker, state_config(cfg, robot.arm.gripper),
                                       action_kinds(cfg))
    scene_state.timings["state"] += time.perf_counter() - t0
    return removed


def _object_record(obj: Any, perception: Any) -> dict[str, Any]:
    return {
        "id": obj.name,
        "points": int(len(obj.points)),
        "centroid": [round(float(v), 4) for v in obj.centroid],
        "box_dims": [round(float(v), 4) for v in obj.box_dims],
        "top_height": round(float(obj.top_height), 4),
        "hull_vertices": int(len(obj.hull_vertices)),
    }


def run_episode(cfg: DictConfig, run_dir: Path, registry: Any = None) -> EpisodeSummary:
    """Clear the table of the configured scene; writes ``trace.json``, ``summary.json``, ``iter_NN.png``.

    Args:
        cfg: the composed tcf config (robot, sensor, segmenter, collision, planner,
            reachability, scene, perception, state, loop).
        run_dir: output folder (created).
        registry: the plugin registry (the discovered one when None).

    Raises:
        The typed errors of the backends (after writing the trace and the summary).
    """
    from tcf.pipeline import action_kinds, build, make_world, perceive_state, state_config, write_capture, write_resolved

    t_start = time.perf_counter()
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    lcfg: LoopConfig = to_dataclass(cfg.loop, LoopConfig) if cfg.get("loop") is not None else LoopConfig()
    summary = EpisodeSummary(run_dir=str(run_dir.resolve()))
    trace = EpisodeTrace(run_dir / "trace.json")
    world = make_world(cfg, run_dir, registry)
    faults: FaultInjector | None = None
    try:
        robot = world.robot
        write_resolved(cfg, world.scene, run_dir)
        n0 = len(world.scene.objects)
        summary.objects_initial = n0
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
        ctx = BuildContext(seed=int(cfg.seed), run_dir=run_dir, robot=robot)
        segmenter = build("segmenter", cfg, ctx, registry)
        checker = build("collision", cfg, ctx, registry)
        planner = build("planner", cfg, ctx, registry)
        reach = build("reachability", cfg, ctx, registry)
        strategy = build("strategy", cfg, ctx, registry)
        summary.strategy = str(cfg.strategy.name)
        fcfg = to_dataclass(cfg.faults, FaultsConfig) if cfg.get("faults") is not None else FaultsConfig()
        if fcfg.any:
            faults = FaultInjector(fcfg, int(cfg.seed))
        sensor = world.sensor
        decision_reach = reach  # the executor's own IK (the bin's drop pose) never gets injected failures
        if faults is not None:
            trace.meta["faults"] = dict(fcfg.__dict__)
            sensor, segmenter = FaultySensor(sensor, faults), FaultySegmenter(segmenter, faults)
            planner, decision_reach = FaultyPlanner(planner, faults), FaultyReachability(reach, faults)
        guard = PhysicalChecks(decision_reach, robot.arm.gripper, lcfg.grasp_width_margin, lcfg.push_tipping_friction,
                               lcfg.min_grip_depth)
        tool = state_config(cfg, robot.arm.gripper).gripper
        trace.meta["state_gripper"] = dict(tool.__dict__)
        log.info("state: the tool frame's closing point is %.2f cm above the fingertips (%s; state.tool_from_robot)",
                 100 * tool.closing_point_to_tip, f"robot {cfg.robot.name}" if cfg.state.tool_from_robot else "state.gripper")
        executor = Executor(robot, reach, ExecutionParams(
            joint_speed=lcfg.joint_speed, contact_joint_speed=lcfg.contact_joint_speed,
            carry_joint_speed=lcfg.carry_joint_speed,
            move_duration=lcfg.move_duration, drop_height=lcfg.drop_height, release_time=lcfg.release_time,
            shake=lcfg.shake, release_retries=lcfg.release_retries), faults, Workspace.around(world.scene),
            action_kinds(cfg))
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
                    _iteration(it, cfg, lcfg, world, sensor, segmenter, checker, planner, guard, executor, run_dir,
                               summary, perceive_state, write_capture, strategy, record)
            except TimeLimitError as exc:
                if exc.key != "loop.episode_time_limit":
                    raise
                # Said with the whole episode's limit and time, not the part left to this iteration.
                whole = TimeLimitError("episode", lcfg.episode_time_limit, exc.key, time.perf_counter() - t_start)
                record["status"], record["error"] = "time_limit", whole.one_line()
            finally:  # a failing iteration still leaves what it got to in the trace
                if faults is not None:
                    record["faults"] = faults.events_of(it)
                summary.iterations = it + 1
                trace.add(record)
            log.info(
                "iter %02d: %d objects, %s%s, %d backtracks -> %s",
                it, len(record.get("objects", [])), record.get("action") or "no action",
                f" ({record['outcome']['result']})" if record.get("outcome") else "",
                len(record["decision"]["backtracks"]) if record.get("decision") else 0,
                record["status"],
            )
            it += 1
            if record["status"] == "clear":
                summary.stop_reason = "table_clear"
                break
            if record["status"] in ("capture_failed", "physics_error", "time_limit"):
                summary.stop_reason, summary.stop_detail = record["status"], record["error"]
                break
            failed_in_row = 0 if record["status"] == "acted" else failed_in_row + 1
            if failed_in_row >= lcfg.max_failed_iterations:
                summary.stop_reason = "no_feasible_action"
                break
    except BaseException as exc:
        summary.stop_reason = f"error: {type(exc).__name__}: {exc}"
        raise
    finally:
        try:
            places = classify(world.robot) if world.robot.scene is not None else {}
            summary.objects_removed = sum(1 for w in places.values() if w == "bin")
            summary.objects_lost = sorted(n for n, w in places.items() if w == "lost")
            summary.objects_left = sorted(n for n, w in places.items() if w == "table")
            summary.cleared = bool(places) and not summary.objects_left
            summary.sim_time = float(world.robot.sim_time)
        except Exception as exc:  # the robot died with the error: keep what we have
            log.warning("could not read the final ground truth: %s", exc)
        summary.times["total"] = time.perf_counter() - t_start
        if faults is not None:
            summary.faults = faults.counts()
        trace.meta["summary"] = summary.to_dict()
        trace.flush()
        write_json_atomic(run_dir / "summary.json", summary.to_dict())
        world.close()
    log.info(
        "episode: %s, %d/%d objects in the bin, %d lost, %d iterations, %d grasps, %d pushes, %d backtracks, %.1f s (%s)",
        "cleared" if summary.cleared else "NOT cleared", summary.objects_removed, summary.objects_initial,
        len(summary.objects_lost), summary.iterations, summary.actions["grasp"], summary.actions["push"],
        summary.backtracks, summary.times["total"], summary.stop_reason,
    )
    return summary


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


def _iteration(it: int, cfg: DictConfig, lcfg: LoopConfig, world: Any, sensor: Any, segmenter: Any, checker: Any,
               planner: Any, reach: Any, executor: Executor, run_dir: Path, summary: EpisodeSummary,
               perceive_state: Any, write_capture: Any, strategy: Any, record: dict[str, Any]) -> None:
    """One iteration of Alg. 1, filling its trace ``record`` (``status``: clear / acted / no_action /
    capture_failed / physics_error) as it goes."""
    robot = world.robot
    times = summary.times
    t0 = time.perf_counter()
    capture = _capture(sensor, robot, lcfg.capture_retries, record)
    times["capture"] += time.perf_counter() - t0
    if capture is None:
        record["status"] = "capture_failed"
        return
    if it == 0:
        write_capture(capture, run_dir, cfg.output.images, cfg.output.cloud)
    scene_state = perceive_state(capture.cloud, segmenter, checker, cfg, robot.arm.gripper)
    in_bin_segments = drop_bin_segments(scene_state, robot, checker, cfg)
    if in_bin_segments:
        log.info("iter %02d: ignored %d segment(s) over the bin", it, len(in_bin_segments))
    times["perception"] += scene_state.timings["perception"]
    times["state"] += scene_state.timings["state"]
    perception, state = scene_state.perception, scene_state.state
    truth = {n: [round(float(v), 4) for v in p.translation] for n, p in robot.object_poses().items()}
    record.update({
        "objects": [_object_record(o, perception) for o in perception.objects],
        "truth": {"positions": truth, "places": classify(robot)},
        "ignored_over_bin": in_bin_segments,
        "facts": sorted(format_fact(f) for f in state.state.facts) if state is not None else [],
        "push_costs": {f"{o} {d}": int(c) for (o, d), c in sorted(state.push_costs.items())} if state else {},
        "push_lengths": {f"{o} {d}": round(float(v), 4) for (o, d), v in sorted(state.push_lengths.items())} if state else {},
        "plan": None, "decision": None, "action": None, "outcome": None,
        "timings": {"capture": sum(capture.timings.values()), **scene_state.timings,
                    "perception_stages": dict(perception.timings), "state_stages": dict(state.timings) if state else {}},
        "status": "error",  # until the iteration ends
    })
    if not perception.objects:
        record["status"] = "clear"
        _draw(run_dir, it, capture, perception, None, lcfg)
        return

    inner = reach.inner if isinstance(reach, PhysicalChecks) else reach
    if hasattr(inner, "set_obstacles"):
        inner.set_obstacles([np.asarray(o.hull_vertices, float) for o in perception.objects])
    if isinstance(reach, PhysicalChecks):
        # Too wide is not excluded from the goal: a merged segment of two objects looks wide, and
        # pushing it (the planner's answer to the rejected grasp) may separate them. Two touching
        # at the same height it moved together, step after step: perception cuts those by colour
        # (perception.split_color_delta) before they get here.
        table_points = capture.cloud.xyz[perception.tabletop.table_mask]
        reach.update(perception.objects, perception.plane, state.state.facts,
                     table_points[~in_bin_footprint(robot, table_points)], lcfg.table_edge_margin)
    def decide(state_result: Any, subdir: str) -> Decision:
        return strategy.decide(DecisionProblem(
            state_result, planner, reach, robot.joint_positions(), run_dir / f"iter_{it:02d}" / subdir,
            lcfg.max_backtracks, lcfg.relational_subgoals))

    decision, superseded = decide_with_last_resorts(decide, state, reach)
    for key, first in superseded:  # the decisions a last resort replaced: counted and traced
        log.info("iter %02d: %s; decided again (%s)", it, first.message or first.status, key)
        times["planning"] += first.timings["planning"]
        times["reachability"] += first.timings["reachability"]
        summary.backtracks += len(first.backtracks)
        summary.replans += first.replans + 1
        record[key] = {"first_decision": first.to_dict()}
    times["planning"] += decision.timings["planning"]
    times["reachability"] += decision.timings["reachability"]
    summary.backtracks += len(decision.backtracks)
    summary.replans += decision.replans
    summary.dropped += len(decision.dropped)
    summary.out_of_reach = sum(1 for why in decision.drop_reasons.values() if "unreachable" in why)
    record["decision"] = decision.to_dict()
    record["plan"] = decision.plan
    record["timings"].update(decision.timings)
    _draw(run_dir, it, capture, perception, decision, lcfg)
    if decision.status != FEASIBLE or decision.action is None or decision.reachability is None:
        record["status"] = "no_action"
        log.info("iter %02d: no feasible action (%s: %s)", it, decision.status, decision.message)
        return

    action = decision.action
    obj = next(o for o in perception.objects if o.name == action.obj)
    t0 = time.perf_counter()
    inside = np.asarray(obj.top_centroid, float) - 0.01 * np.asarray(obj.normal, float)
    record["action"] = action.pddl
    summary.actions[action.kind] = summary.actions.get(action.kind, 0) + 1
    try:
        outcome: Outcome = executor.execute(action, decision.reachability, inside)
    except PhysicsError as exc:
        times["execution"] += time.perf_counter() - t0
        record["status"], record["error"] = "physics_error", exc.one_line()
        log.error("iter %02d: %s", it, exc.one_line())
        return
    times["execution"] += time.perf_counter() - t0
    summary.sim_times["execution"] += outcome.sim_time
    if outcome.result == "in_bin":
        summary.grasps_in_bin += 1
    record["outcome"] = outcome.to_dict()
    record["timings"]["execution"] = outcome.time
    record["status"] = "acted"


def decide_with_last_resorts(decide: Callable[[Any, str], Decision], state: Any,
                             reach: Any) -> tuple[Decision, list[tuple[str, Decision]]]:
    """Decide on ``state`` (a StateResult), then, while nothing is feasible, with the last resorts.

    ``decide(state_result, subdir)`` is one strategy decision (planner files under ``subdir``).
    The last resorts, in this order and each only if the one before found no action:

    1. ``shove_fallback``: the cluster is deadlocked (no plan) and some pushes are blocked only
       because the gripper's approach would shove a neighbour along (``state.push_approach_step``):
       decide again on Alg. 4's state, those shoves allowed (they move the cluster; the next
       picture may show it apart, Fig. 7.2).
    2. ``tipping_fallback``: the physical checks rejected pushes that may tip their object
       (:class:`tcf.action_checks.PhysicalChecks`): decide again with them allowed (a toppled
       box may still be graspable; a merged stack loses its top box).

    Returns the final decision and the superseded ones as ``(key, decision)``.
    """
    superseded: list[tuple[str, Decision]] = []
    decision = decide(state, "")
    if decision.status == NO_PLAN and state is not None and state.shove_facts():
        superseded.append(("shove_fallback", decision))
        state = state.allowing_shoves()
        decision = decide(state, "shoving_allowed")
    if decision.status != FEASIBLE and isinstance(reach, PhysicalChecks) and reach.rejected_tipping:
        superseded.append(("tipping_fallback", decision))
        reach.allow_tipping = True
        try:
            decision = decide(state, "tipping_allowed")
        finally:
            reach.allow_tipping = False
    return decision, superseded


def _draw(run_dir: Path, it: int, capture: Any, perception: Any, decision: Decision | None, lcfg: LoopConfig) -> None:
    """``iter_NN.png``: the camera RGB, objects tinted by label, names, dir1..dir4 and the chosen action."""
    if not lcfg.images:
        return
    import cv2

    from tcf.drawing import PALETTE
    from tcf.objects import DIRECTIONS

    img = cv2.cvtColor(np.ascontiguousarray(capture.rgb), cv2.COLOR_RGB2BGR)
    h, w = img.shape[:2]
    labels = np.asarray(perception.labels)
    if labels.size == h * w:  # organized cloud: one label per pixel
        lab = labels.reshape(h, w)
        tint = np.zeros_like(img)
        for k in range(1, int(lab.max(initial=0)) + 1):
            tint[lab == k] = PALETTE[(k - 1) % len(PALETTE)][::-1]
        mask = lab > 0
        img[mask] = (0.5 * img[mask] + 0.5 * tint[mask]).astype(np.uint8)
    k_ = capture.intrinsics
    cam_T_world = capture.pose.inverse()

    def px(points: np.ndarray) -> np.ndarray:
        pc = cam_T_world.apply(np.atleast_2d(np.asarray(points, float)))
        z = np.maximum(pc[:, 2], 1e-6)
        return np.column_stack([k_.fx * pc[:, 0] / z + k_.cx, k_.fy * pc[:, 1] / z + k_.cy]).round().astype(int)

    for obj in perception.objects:
        c = np.asarray(obj.centroid, float)
        tips = px(np.array([c + 0.05 * obj.direction(d) for d in DIRECTIONS]))
        pc = tuple(px(c)[0])
        for d, tip in zip(DIRECTIONS, tips):
            cv2.arrowedLine(img, pc, tuple(tip), (255, 255, 255), 1, tipLength=0.25)
            cv2.putText(img, d[-1], tuple(tip + 2), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (255, 255, 255), 1)
        cv2.putText(img, obj.name, (pc[0] + 6, pc[1] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 3)
        cv2.putText(img, obj.name, (pc[0] + 6, pc[1] - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1)
    text = f"iter {it:02d}: {len(perception.objects)} objects"
    if decision is not None:
        action = decision.action
        if action is not None:
            poses = dict(action.waypoints)
            if action.kind == "grasp":
                g = px(poses["grasp"].translation)[0]
                cv2.circle(img, tuple(g), 9, (0, 0, 255), 2)
            else:
                a, b = px(np.array([poses["pushing"].translation, poses["end"].translation]))
                cv2.arrowedLine(img, tuple(a), tuple(b), (0, 0, 255), 3, tipLength=0.25)
            text += f", action {action.pddl}"
        else:
            text += f", no action ({decision.status})"
        text += f", {len(decision.backtracks)} backtracks"
    (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)
    cv2.rectangle(img, (0, 0), (min(tw + 16, w - 1), th + 14), (40, 40, 40), -1)
    cv2.putText(img, text, (8, th + 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    cv2.imwrite(str(run_dir / f"iter_{it:02d}.png"), img)
