"""tcf from a Python script: compose a config with overrides, perceive a capture, plan a
state, run an episode. Run it from the repository root after `make setup`:

    .venv/bin/python examples/python_api.py [OUTPUT_DIR]

Each step prints what it found; the last line is a JSON summary (as every tcf command).
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from hydra import compose, initialize_config_dir

from tcf.config import CONF_DIR, register_configs
from tcf.loop import run_episode
from tcf.pipeline import build, make_world, perceive_state
from tcf.planning.state import load_state
from tcf.registry import BuildContext, get_registry
from tcf.symbolic import format_fact


def main(out_dir: Path) -> dict:
    """Compose, perceive, plan and clear a small table; returns the key results."""
    registry = get_registry()
    register_configs(registry)  # every installed plugin's config becomes a Hydra option
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=["scene=thesis_fig_4_32", "seed=0", "segmenter=lccp", "collision=coal"])

    # 1. perceive one capture of the scene: objects and predicates
    world = make_world(cfg, out_dir)
    try:
        capture = world.sensor.capture(world.robot)
    finally:
        world.close()
    ctx = BuildContext(seed=cfg.seed, run_dir=out_dir)
    scene = perceive_state(capture.cloud, build("segmenter", cfg, ctx), build("collision", cfg, ctx), cfg)
    print(f"perceived {len(scene.perception.objects)} objects:", ", ".join(o.name for o in scene.perception.objects))
    print("facts:", " ".join(sorted(format_fact(f) for f in scene.state.state.facts)))

    # 2. plan a symbolic state from a file with the default planner (native)
    planner = build("planner", cfg, ctx)
    state = load_state(Path(__file__).resolve().parents[1] / "tests" / "data" / "thesis_fig_4_32_state.json")
    plan = planner.plan(state)
    print(f"plan ({plan.planner}, cost {plan.cost}):", " ".join(plan.plan or []))

    # 3. a whole episode on a 3-object clutter, the same as `tcf scene=clutter scene.num_objects=3 seed=5`
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        ecfg = compose("config", overrides=["scene=clutter", "scene.num_objects=3", "seed=5"])
    summary = run_episode(ecfg, out_dir / "episode")
    print("episode:", "cleared" if summary.cleared else f"not cleared ({summary.stop_reason})")
    return {
        "objects_perceived": len(scene.perception.objects),
        "plan": plan.plan,
        "cost": plan.cost,
        "episode_cleared": summary.cleared,
        "run_dir": str(out_dir),
    }


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="tcf_example_"))
    out.mkdir(parents=True, exist_ok=True)
    print(json.dumps(main(out)))
