"""The per-stage thread measurement behind :mod:`tcf.threads` (docs/results.md, "Start-up and threads").

``python -m tcf.bench.threads [--runs N] [OVERRIDE ...]`` builds the configured world once (the
default scene, robot and sensor unless overrides say otherwise) and, in one process, times its
stages with the BLAS on 1 thread and on 2 threads in turn (threadpoolctl), ``N`` rounds after a
warm-up round: capture (render and back-projection), perception with state generation (and
their sub-stages), and the reachability checker (inverse kinematics) on every candidate action
from home. Before them it times ``Pose.apply`` on a Kinect-sized cloud (640 x 480 points), the
product the issue measured. Settings taken in turn, seconds apart, keep the ratio meaningful on
a loaded machine: the table shows each stage's median and the median of the per-round ratios
2 threads / 1 thread.

Run it without ``OPENBLAS_NUM_THREADS`` in the environment (OpenBLAS sizes its pool when it
loads). The last stdout line is one JSON object with the medians, ratios and every run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

SETTINGS = (1, 2)
STAGES = ("capture", "perception", "reachability")


def pose_apply_seconds(threads: int, repeats: int = 20) -> float:
    """Median seconds of ``Pose.apply`` on 307,200 points (m, camera -> world) with ``threads`` BLAS threads."""
    import numpy as np

    from tcf.pose import Pose
    from tcf.threads import blas_limited

    points = np.random.default_rng(0).uniform(-1.0, 1.0, (640 * 480, 3))
    pose = Pose.from_rpy([0.5, 0.0, 1.2], [3.0, 0.2, 1.5], "world", "camera")
    times = []
    with blas_limited(threads):
        for _ in range(repeats):
            t0 = time.perf_counter()
            pose.apply(points)
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def stage_pairs(cfg: Any, runs: int) -> dict[int, list[dict[str, float]]]:
    """Per BLAS setting, ``runs`` samples of the stages on one world, the settings in turn within each run.

    ``capture``: ``sensor.capture`` (render and back-projection); ``perception``: segmentation,
    modelling and state generation of that capture (:func:`tcf.pipeline.perceive_state`), with
    its sub-stages; ``reachability``: the reachability checker (inverse kinematics) on every
    candidate action of the state from the arm's home (rad).
    """
    from tcf.pipeline import build, make_world, perceive_state
    from tcf.registry import BuildContext
    from tcf.threads import blas_limited

    world = make_world(cfg)
    out: dict[int, list[dict[str, float]]] = {n: [] for n in SETTINGS}
    try:
        ctx = BuildContext(seed=int(cfg.seed), robot=world.robot)
        segmenter, checker, reach = (build(k, cfg, ctx) for k in ("segmenter", "collision", "reachability"))
        gripper, home = world.robot.arm.gripper, world.robot.arm.home
        for r in range(runs + 1):  # the first round warms up (open3d's KD-tree, TBB's pool, IK caches)
            for n in SETTINGS:
                sample: dict[str, float] = {}
                with blas_limited(n):
                    t0 = time.perf_counter()
                    cloud = world.sensor.capture(world.robot).cloud
                    sample["capture"] = time.perf_counter() - t0
                    t0 = time.perf_counter()
                    seen = perceive_state(cloud, segmenter, checker, cfg, gripper)
                    sample["perception"] = time.perf_counter() - t0
                    for k, v in seen.perception.timings.items():
                        if k != "total":
                            sample[f"perception.{k}"] = float(v)
                    sample["perception.state"] = float(seen.state.timings.get("total", 0.0))
                    actions = list(seen.state.actions.values())
                    t0 = time.perf_counter()
                    for action in actions:
                        reach.check(action, home)
                    sample["reachability"] = time.perf_counter() - t0
                    sample["actions"] = float(len(actions))
                if r:
                    out[n].append(sample)
    finally:
        world.close()
    return out


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Time the stages with 1 and 2 BLAS threads in turn and print the per-stage medians and ratios."""
    parser = argparse.ArgumentParser(prog="python -m tcf.bench.threads", description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10, help="samples of each setting (default 10)")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides of the scene and backends, e.g. scene.num_objects=9")
    args = parser.parse_args(argv)

    from hydra import compose, initialize_config_dir
    from threadpoolctl import threadpool_info

    from tcf.config import CONF_DIR, register_configs
    from tcf.errors import ConfigError
    from tcf.registry import get_registry
    from tcf.threads import blas_limited

    pools = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    if not pools or max(pools) < max(SETTINGS):
        raise ConfigError(f"the BLAS has {max(pools, default=0)} thread(s): a 2-thread run is not possible",
                          "run it without OPENBLAS_NUM_THREADS/TCF_BLAS_THREADS on a machine with 2 or more cores")
    apply: dict[int, list[float]] = {n: [] for n in SETTINGS}
    for _ in range(5):
        for n in SETTINGS:
            apply[n].append(pose_apply_seconds(n))

    register_configs(get_registry())
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=list(args.overrides))
    runs = stage_pairs(cfg, args.runs)
    stages = sorted({k for rs in runs.values() for x in rs for k in x}, key=lambda k: (k.split(".")[0] not in STAGES, k))
    medians = {n: {k: statistics.median(x[k] for x in rs if k in x) for k in stages} for n, rs in runs.items()}
    ratios = {k: statistics.median(b[k] / a[k] for a, b in zip(runs[1], runs[2]) if k in a and k in b and a[k] > 0)
              for k in stages}
    stages.insert(0, "pose_apply_307k")
    for n in SETTINGS:
        medians[n]["pose_apply_307k"] = statistics.median(apply[n])
    ratios["pose_apply_307k"] = statistics.median(b / a for a, b in zip(apply[1], apply[2]))
    runs_out = {**{f"blas{n}": rs for n, rs in runs.items()}, **{f"pose_apply_blas{n}": v for n, v in apply.items()}}
    print(f"median wall seconds of {args.runs} runs each, BLAS threads 1 and 2 in turn; ratio: median of 2/1 pairs")
    print(f"{'stage':<28}{'1 thread':>12}{'2 threads':>12}{'2/1':>8}")
    for k in stages:
        print(f"{k:<28}{medians[1][k]:>12.4f}{medians[2][k]:>12.4f}{ratios[k]:>8.2f}")
    result = {"medians": medians, "ratios_2_over_1": ratios, "runs": runs_out}
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
