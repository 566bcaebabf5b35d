"""Record and compare what state generation decides, to prove a change keeps it (docs/results.md).

Three steps, each a subcommand (run from outside a checkout, with the code to test first on
PYTHONPATH, as docs/results.md "State generation" does for main and a branch):

    python scripts/state_digest.py capture scenes.pkl 8:0 8:1 16:0 ...   # size:seed, perceived once
    python scripts/state_digest.py digest scenes.pkl old.json [--plain]   # with the old code
    python scripts/state_digest.py digest scenes.pkl new.json [--plain]   # with the new code
    python scripts/state_digest.py compare old.json new.json

``capture`` builds the state bench's clutter scenes (``tcf-bench bench=state``'s sensor,
segmenter and region growth) and pickles perception's object models and table plane.
``digest`` runs every scene through both collision backends, cold (shape cache emptied) and
warm, and writes per scene: the facts, push lengths, costs, clearances ``d_min`` (repr, to the
bit), blockers and shoves, every grasp and push waypoint (rotation and translation), the ``on``
counts and areas, and the query counts. ``compare`` names the fields that differ. World frame, m.
"""

from __future__ import annotations

import argparse
import json
import logging
import pickle
import sys


def capture(path: str, pairs: list[str]) -> None:
    """Pickle ``{(size, seed): (objects, plane)}`` of the state bench's perceived clutter scenes."""
    from hydra import compose, initialize_config_dir

    from tcf.bench.common import capture_clutter
    from tcf.bench.state import StateBenchConfig, _scene_config
    from tcf.cli.bench import register_bench_configs
    from tcf.config import CONF_DIR, register_configs
    from tcf.perception.config import PerceptionConfig
    from tcf.perception.pipeline import perceive
    from tcf.registry import BuildContext, get_registry, to_dataclass
    from tcf.threads import configure

    logging.disable(logging.INFO)
    configure()
    register_configs(get_registry())
    register_bench_configs()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
        cfg = compose(config_name="bench", overrides=["bench=state"])
    pcfg = to_dataclass(cfg.perception, PerceptionConfig)
    segmenter = get_registry().create("segmenter", cfg.segmenter, BuildContext(seed=int(cfg.seed)))
    density = StateBenchConfig().max_density
    scenes = {}
    for pair in pairs:
        size, seed = (int(v) for v in pair.split(":"))
        scene = capture_clutter(_scene_config(cfg, size, density), size, seed)
        perceived = perceive(scene.capture.cloud, segmenter, pcfg, seed=seed)
        scenes[(size, seed)] = (perceived.objects, perceived.plane)
        print(f"{size} objects, seed {seed}: {len(perceived.objects)} perceived", flush=True)
    with open(path, "wb") as f:
        pickle.dump(scenes, f)


def _summary(res) -> dict:
    def poses(waypoints):
        return [(name, p.translation.tolist() + p.rotation.ravel().tolist()) for name, p in waypoints]

    return {
        "facts": sorted(res.state.facts),
        "lengths": sorted(res.push_lengths.items()),
        "costs": sorted(res.push_costs.items()),
        "d_min": sorted((k, repr(r.d_min)) for k, r in res.push_results.items()),
        "blockers": sorted((k, r.blockers, r.shoved, r.exhausted) for k, r in res.push_results.items()),
        "grasps": sorted((k, poses(a.waypoints)) for k, a in res.grasps.items()),
        "pushes": sorted((k, poses(a.waypoints), poses(a.predicted_grasp)) for k, a in res.pushes.items()),
        "on_counts": res.on.counts.tolist(),
        "on_areas": [repr(float(x)) for x in res.on.areas.ravel()],
        "queries": res.queries,
    }


def digest(scenes_path: str, out_path: str, plain: bool) -> None:
    """Write every scene's decisions with both backends, cold and (when different) warm, as JSON."""
    from tcf.registry import discover
    from tcf.state import StateConfig, generate_state
    from tcf.state.predicates import clear_shape_cache

    with open(scenes_path, "rb") as f:
        scenes = pickle.load(f)
    cfg = StateConfig(fast_setup=not plain)
    out = {}
    for backend in ("coal", "fcl"):
        checker = discover().create("collision", {"name": backend})
        for key in sorted(scenes):
            objects, plane = scenes[key]
            clear_shape_cache(checker)
            cold = _summary(generate_state(objects, plane, checker, cfg))
            out[f"{backend} {key}"] = cold
            warm = _summary(generate_state(objects, plane, checker, cfg))  # shapes from the cache
            if warm != cold:
                out[f"{backend} {key} warm"] = warm
    with open(out_path, "w") as f:
        json.dump(out, f, default=str)
    print(f"{len(out)} digests written to {out_path}")


def compare(a_path: str, b_path: str) -> int:
    """Print the fields that differ between two digests; 0 when none does."""
    with open(a_path) as f:
        a = json.load(f)
    with open(b_path) as f:
        b = json.load(f)
    differ: dict[str, list[str]] = {}
    for key in sorted(set(a) | set(b)):
        for field in sorted(set(a.get(key, {})) | set(b.get(key, {}))):
            if a.get(key, {}).get(field) != b.get(key, {}).get(field):
                differ.setdefault(field, []).append(key)
    print(f"{len(a)} / {len(b)} digests")
    for field, keys in differ.items():
        print(f"differ: {field} in {len(keys)} ({', '.join(keys[:4])}{', ...' if len(keys) > 4 else ''})")
    if set(differ) == {"on_areas"}:  # counts equal, areas in their last bits: say how far
        worst = max(abs(float(x) - float(y)) / abs(float(x)) for key in differ["on_areas"]
                    for x, y in zip(a[key]["on_areas"], b[key]["on_areas"]) if float(x))
        print(f"on_areas: worst relative difference {worst:.1e} (the counts are equal)")
    if not differ:
        print("identical")
    return 1 if differ else 0


def main() -> int:
    """Command line: capture | digest | compare (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("capture")
    p.add_argument("scenes")
    p.add_argument("pairs", nargs="+", help="size:seed")
    p = sub.add_parser("digest")
    p.add_argument("scenes")
    p.add_argument("out")
    p.add_argument("--plain", action="store_true", help="state.fast_setup=false")
    p = sub.add_parser("compare")
    p.add_argument("a")
    p.add_argument("b")
    args = parser.parse_args()
    if args.cmd == "capture":
        capture(args.scenes, args.pairs)
        return 0
    if args.cmd == "digest":
        digest(args.scenes, args.out, args.plain)
        return 0
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
