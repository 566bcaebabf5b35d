"""tcf from a Python script: perceive a capture, plan a state, run an episode (``import tcf``).

Run it after ``make setup`` (from any folder):

    .venv/bin/python examples/python_api.py [OUTPUT_DIR]

Each step prints what it found; the last line is a JSON summary (as every tcf command).

How many objects the thesis's scene of Fig. 4.32 gives, and why: perception labels the
segments ``o0..`` in its own order, not the scene's, so the example prints the label map
(``PerceivedObject.scene_name``, ground truth of the simulated capture). One label per box
(3 objects) is the usual answer: the three boxes, ``thesis_o0`` 5 mm beside the taller
``thesis_o1``, come out as three segments. More labels than boxes means perception cut one in two: the colour rule
(``perception.split_color_delta``, 30 in CIE a*b* chroma, docs/rules.md) cuts a segment whose
rendered colours differ by more than that, which is why the example perceives the scene a
second time with ``perception.split_color_delta=0`` (geometry only, as the thesis). Fewer
means two boxes merged into one segment. Measured on 2026-12-20 with ``seed=0``: 3 objects,
``o0 = thesis_o2, o1 = thesis_o0, o2 = thesis_o1``, 15 facts, both with and without the rule
(while the perception code was being changed that day one build gave 4, the rule cutting
``thesis_o0`` in two). The labels being the perceiver's also explain why the perceived state's
plan (``(push o0 dir2) (grasp o0) ...``, cost 5: o0 is thesis_o2) reads differently from the
plan of the thesis's own state file of the figure (tests/data/thesis_fig_4_32_state.json):
the text's ``(push o2 dir1), (grasp o2), (push o0 dir1), (grasp o1), (grasp o0)``, cost 6.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import tcf

STATE_FILE = Path(__file__).resolve().parents[1] / "tests" / "data" / "thesis_fig_4_32_state.json"


def main(out_dir: Path) -> dict:
    """Perceive, plan and clear a small table; returns the key results."""
    # 1. perceive one simulated capture of the figure's scene (overrides as on the command line)
    seen = tcf.perceive(scene="thesis_fig_4_32", seed=0)
    print(f"perceived {seen.count} objects in the {seen.frame} frame:")
    for o in seen.objects:
        x, y, z = o.centroid
        print(f"  {o.name} = {o.scene_name}: centre ({x:.3f}, {y:.3f}, {z:.3f}) m, box "
              + " x ".join(f"{v * 100:.1f}" for v in o.box_dims) + " cm")
    print("facts:", " ".join(seen.facts))
    named = [o.scene_name for o in seen.objects]
    for name in sorted({n for n in named if n is not None}):
        if named.count(name) > 1:
            print(f"  {name} was cut into {named.count(name)} segments")
    for name in sorted(n for n in ("thesis_o0", "thesis_o1", "thesis_o2") if n not in named):
        print(f"  {name} has no segment of its own (merged or hidden)")
    plain = tcf.perceive(scene="thesis_fig_4_32", seed=0, **{"perception.split_color_delta": 0})
    print(f"without the colour rule: {plain.count} objects, {plain.scene_names}")

    # 2. plan: what perception found, and the thesis's state of the figure
    ours = tcf.plan(seen, planner="native")
    print(f"plan of the perceived state ({ours.status}, cost {ours.cost}):", " ".join(ours.plan or []))
    thesis = tcf.plan(STATE_FILE, planner="native")
    print(f"plan of the thesis's state ({thesis.status}, cost {thesis.cost}):", " ".join(thesis.plan or []))

    # 3. a whole episode, the same as `tcf scene=clutter scene.num_objects=3 seed=5`
    episode = tcf.run_episode(scene="clutter", seed=5, run_dir=out_dir / "episode", **{"scene.num_objects": 3})
    print(f"episode: {'cleared' if episode.cleared else 'not cleared'} ({episode.stop_reason}), "
          f"{episode.objects_removed}/{episode.objects_initial} in the bin, {episode.iterations} iterations")
    for name, per_iteration in episode.labels.items():
        print(f"  {name}: " + " ".join("+".join(labels) or "-" for labels in per_iteration))
    return {
        "objects_perceived": seen.count,
        "scene_names": seen.scene_names,
        "objects_without_colour_rule": plain.count,
        "perceived_plan": ours.plan,
        "plan": thesis.plan,
        "cost": thesis.cost,
        "episode_cleared": episode.cleared,
        "episode_labels": episode.labels,
        "run_dir": str(episode.run_dir),
    }


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="tcf_example_"))
    out.mkdir(parents=True, exist_ok=True)
    print(json.dumps(main(out)))
