"""Benchmark of the reachability checkers ``ik`` and ``ompl`` on the PyBullet Panda.

Workload (seeded): top-down grasps and pushes (with their predicted grasp) of objects on the
thesis's placement area (x 0.38..0.66 m, y -0.22..0.22 m), a share of them out of reach
(x up to 1.1 m), from home. The ompl checker also gets the hulls of six objects (the action's own and five others) as
obstacles and, with ``--detour``, an 8 cm cube on the straight path from home to above
(0.5, 0, 0) so that the planner has to search for the actions near it.

Reports median (and 90th percentile) wall-clock times: one waypoint's IK (``solve`` seeded
from the previous waypoint, as the checker does), one action's ``check`` for ``ik`` and
for ``ompl``, the planning part of ``ompl`` (its check minus the IK part), and one collision
query. Log lines go to stderr; the last line of stdout is one JSON object.

    .venv/bin/python plugins/tcf-reachability/benchmarks/bench_reach.py --actions 40
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from tcf.actions import Action, GraspAction, PushAction
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec

DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])  # tool z = approach = -z world


def _tool(xyz: np.ndarray, rotation: np.ndarray = DOWN) -> Pose:
    return Pose(rotation, np.asarray(xyz, float), "world", "tool")


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def make_actions(n: int, seed: int, out_of_reach: float) -> tuple[list[Action], list[np.ndarray]]:
    """``n`` seeded grasp/push actions (half each) and the (8, 3) hulls of their 5 cm objects."""
    rng = np.random.default_rng(seed)
    actions: list[Action] = []
    hulls: list[np.ndarray] = []
    for k in range(n):
        far = rng.random() < out_of_reach
        x = rng.uniform(0.8, 1.1) if far else rng.uniform(0.38, 0.66)
        y = rng.uniform(-0.22, 0.22)
        yaw = rng.uniform(-np.pi / 2, np.pi / 2)
        rot = _rz(yaw) @ DOWN
        grasp = np.array([x, y, 0.0275])  # 5 cm cube: closing point 2.25 cm below its top
        if k % 2 == 0:
            actions.append(
                GraspAction(f"o{k}", [("post_grasp", _tool(grasp + [0, 0, 0.3], rot)),
                                      ("approach", _tool(grasp + [0, 0, 0.1], rot)), ("grasp", _tool(grasp, rot))])
            )
        else:
            d = np.array([np.cos(yaw), np.sin(yaw), 0.0])
            length = rng.uniform(0.03, 0.12)
            start = np.array([x, y, 0.02]) - 0.075 * d  # 5 cm behind a 5 cm cube's rear face
            end = start + (0.05 + length) * d
            push_rot = np.column_stack([-d, np.cross([0, 0, 1.0], d), [0, 0, -1.0]])
            moved = grasp + length * d
            actions.append(
                PushAction(
                    f"o{k}",
                    [("pre_push", _tool(start + [0, 0, 0.3], push_rot)), ("pushing", _tool(start, push_rot)),
                     ("midway", _tool((start + end) / 2, push_rot)), ("end", _tool(end, push_rot)),
                     ("post_push", _tool(end + [0, 0, 0.3], push_rot))],
                    length=float(length),
                    predicted_grasp=[("approach", _tool(moved + [0, 0, 0.1], rot)), ("grasp", _tool(moved, rot))],
                )
            )
        corners = [(sx, sy, sz) for sx in (-0.025, 0.025) for sy in (-0.025, 0.025) for sz in (0.0, 0.05)]
        hulls.append(np.array([[x + sx, y + sy, sz] for sx, sy, sz in corners]))
    return actions, hulls


def _stats(values: list[float]) -> dict[str, float]:
    if not values:
        return {"median_ms": float("nan"), "p90_ms": float("nan"), "n": 0}
    a = np.asarray(values) * 1e3
    return {"median_ms": round(float(np.median(a)), 3), "p90_ms": round(float(np.percentile(a, 90)), 3), "n": len(a)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--actions", type=int, default=40, help="number of actions (half grasps, half pushes)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out-of-reach", type=float, default=0.2, help="share of actions placed out of reach")
    parser.add_argument("--planners", default="RRTConnect", help="comma-separated OMPL planners for the ompl checker")
    parser.add_argument("--detour", action="store_true", help="add a cube on the straight path from home")
    args = parser.parse_args(argv)

    from tcf_pybullet.backend import create as create_robot
    from tcf_pybullet.config import PybulletConfig
    from tcf_reachability.config import IkConfig, OmplConfig
    from tcf_reachability.ik import IkChecker
    from tcf_reachability.motion import OmplChecker

    robot = create_robot(PybulletConfig())
    robot.load_scene(SceneSpec("bench", TableSpec(), BinSpec(), [ObjectSpec()]))
    home = robot.arm.home
    ctx = BuildContext(seed=args.seed, robot=robot)
    actions, hulls = make_actions(args.actions, args.seed, args.out_of_reach)
    extra: list[np.ndarray] = []
    if args.detour:
        c = np.array([0.268, 0.0, 0.462])
        signs = [(sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        extra.append(c + 0.04 * np.array(signs, float))

    t = time.perf_counter()
    ik = IkChecker(IkConfig(), ctx)
    build_ik = time.perf_counter() - t

    # Per-waypoint IK, seeded from the previous solution as the checker does.
    waypoint_times, solved_waypoints = [], 0
    for k, action in enumerate(actions):
        q = home
        for j, (_, pose) in enumerate(action.waypoints):
            t = time.perf_counter()
            sol = ik.kinematics.solve(pose, q, ik.cfg, np.random.default_rng([args.seed, k, j]))
            waypoint_times.append(time.perf_counter() - t)
            solved_waypoints += sol.success
            if not sol.success:
                break
            q = sol.q
    ik_results = [ik.check(a, home) for a in actions]
    ik_times = [r.time for r in ik_results]
    print(f"ik: {sum(r.feasible for r in ik_results)}/{len(actions)} feasible, "
          f"median {np.median(ik_times) * 1e3:.2f} ms per action", file=sys.stderr)

    summary: dict = {
        "actions": len(actions),
        "ik": {
            "build_s": round(build_ik, 3),
            "waypoint": _stats(waypoint_times),
            "waypoint_solved": solved_waypoints,
            "action": _stats(ik_times),
            "action_feasible": _stats([r.time for r in ik_results if r.feasible]),
            "action_infeasible": _stats([r.time for r in ik_results if not r.feasible]),
            "feasible": sum(r.feasible for r in ik_results),
        },
        "ompl": {},
    }
    for planner in [p.strip() for p in args.planners.split(",") if p.strip()]:
        t = time.perf_counter()
        om = OmplChecker(OmplConfig(planner=planner), ctx)
        build = time.perf_counter() - t
        results, planning = [], []
        for k, action in enumerate(actions):
            # A scene of six objects: the action's own and the next five of the workload.
            om.set_obstacles([hulls[(k + j) % len(actions)] for j in range(min(6, len(actions)))] + extra)
            r = om.check(action, home)
            results.append(r)
            if ik_results[k].feasible:
                planning.append(max(r.time - ik_results[k].time, 0.0))
        rng = np.random.default_rng(args.seed)
        qs = [rng.uniform(robot.arm.lower, robot.arm.upper) for _ in range(2000)]
        t = time.perf_counter()
        for q in qs:
            om.collision.in_collision(q)
        per_query = (time.perf_counter() - t) / len(qs)
        summary["ompl"][planner] = {
            "build_s": round(build, 3),
            "action": _stats([r.time for r in results]),
            "planning": _stats(planning),
            "feasible": sum(r.feasible for r in results),
            "no_path": sum("no collision-free path" in r.reason for r in results),
            "in_collision": sum("in collision" in r.reason for r in results),
            "planned": sum(r.path_states > 0 for r in results),  # the straight motion was blocked
            "collision_query_us": round(per_query * 1e6, 2),
            "obstacles": om.collision.num_obstacles,
        }
        print(f"ompl/{planner}: {summary['ompl'][planner]['feasible']}/{len(actions)} feasible, "
              f"median {summary['ompl'][planner]['action']['median_ms']:.2f} ms per action", file=sys.stderr)
    robot.close()
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
