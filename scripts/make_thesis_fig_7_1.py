"""Write the Fig. 7.1 scene set (tcf/scenes/data/thesis_fig_7_1/): 3-7 objects x 3 arrangements.

The thesis's text does not carry the figure's pictures, only what Ch. 7 says about them:
"scenes with 3, 4, 5, 6 and 7 objects ... repeated three times changing the configuration of
the objects", boxes and "circular objects" (cylinders that sometimes slipped), and "the top
objects ... prevent the majority of the actions (see the third trials with 4,5,6 objects)".
So each size gets: (a) one cluster, (b) two clusters, (c) for 4-6 objects one object stacked
on another (two clusters otherwise), from the seeded clutter generator with neighbours 0.8-2.5
cm apart (close enough to block grasps, far enough for pushes to separate them; the thesis's
trials were solvable: Table 7.1 reports 4.3-12 actions). Each scene's seed is the first from
7100 + 10 n + k whose perceived state (PyBullet, Kinect, lccp, coal) has a plan with the
native planner; the scenes are frozen into fixed scene files. Rerun to regenerate:

    .venv/bin/python scripts/make_thesis_fig_7_1.py
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from tcf.scenes import ClutterSpec, SceneSpec, TableSpec, BinSpec, generate_clutter, validate_scene, write_scene

OUT = Path(__file__).resolve().parents[1] / "tcf" / "scenes" / "data" / "thesis_fig_7_1"


def arrangement(n: int, which: str) -> ClutterSpec:
    """The clutter parameters of arrangement ``which`` (a, b, c) with ``n`` objects."""
    base = ClutterSpec(cylinder_fraction=0.25, stack_fraction=0.0, min_stacks=0, touching_gap_range=[0.008, 0.025])
    if which == "a":
        return dataclasses.replace(base, cluster_count=1)
    if which == "b":
        return dataclasses.replace(base, cluster_count=2)
    if 4 <= n <= 6:
        return dataclasses.replace(base, cluster_count=2, min_stacks=1, stack_fraction=0.2)
    return dataclasses.replace(base, cluster_count=3 if n >= 6 else 2)


def solvable(spec: SceneSpec, tmp: Path) -> bool:
    """Whether the perceived first state of ``spec`` has a plan (the default backends)."""
    from hydra import compose, initialize_config_dir

    from tcf.config import CONF_DIR, register_configs
    from tcf.pipeline import build, make_world, perceive_state
    from tcf.registry import BuildContext, get_registry

    path = write_scene(spec, tmp / "candidate.yaml")
    registry = get_registry()
    register_configs(registry)
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=[f"scene.file={path}"])
    world = make_world(cfg)
    try:
        capture = world.sensor.capture(world.robot)
        ctx = BuildContext()
        scene_state = perceive_state(capture.cloud, build("segmenter", cfg, ctx), build("collision", cfg, ctx), cfg)
        return build("planner", cfg, ctx).plan(scene_state.state.state).solved
    finally:
        world.close()


def main() -> None:
    import tempfile

    OUT.mkdir(parents=True, exist_ok=True)
    table, bin_ = TableSpec(), BinSpec()
    with tempfile.TemporaryDirectory() as tmp:
        for n in range(3, 8):
            for k, which in enumerate("abc"):
                for attempt in range(20):
                    seed = 7100 + 10 * n + k + 1000 * attempt
                    objects = generate_clutter(n, seed, arrangement(n, which), table)
                    spec = SceneSpec(f"thesis_fig_7_1_{n}{which}", table, bin_, objects)
                    validate_scene(spec)
                    if solvable(spec, Path(tmp)):
                        break
                write_scene(spec, OUT / f"n{n}_{which}.yaml")
                print(OUT / f"n{n}_{which}.yaml", len(objects), "seed", seed, "attempts", attempt + 1, flush=True)


if __name__ == "__main__":
    main()
