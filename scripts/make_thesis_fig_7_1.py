"""Write the Fig. 7.1 scene set (tcf/scenes/data/thesis_fig_7_1/): 3-7 objects x 3 arrangements.

The thesis's text does not carry the figure's pictures, only what Ch. 7 says about them:
"scenes with 3, 4, 5, 6 and 7 objects ... repeated three times changing the configuration of
the objects", boxes and "circular objects" (cylinders that sometimes slipped), and "the top
objects ... prevent the majority of the actions (see the third trials with 4,5,6 objects)".
So each size gets: (a) one tight cluster, (b) two clusters, (c) for 4-6 objects one object
stacked on another (two clusters otherwise), from the seeded clutter generator with the
default scene's parameters, frozen into fixed scene files. Rerun to regenerate:

    .venv/bin/python scripts/make_thesis_fig_7_1.py
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from tcf.scenes import ClutterSpec, SceneSpec, TableSpec, BinSpec, generate_clutter, validate_scene, write_scene

OUT = Path(__file__).resolve().parents[1] / "tcf" / "scenes" / "data" / "thesis_fig_7_1"


def arrangement(n: int, which: str) -> ClutterSpec:
    """The clutter parameters of arrangement ``which`` (a, b, c) with ``n`` objects."""
    base = ClutterSpec(cylinder_fraction=0.25, stack_fraction=0.0, min_stacks=0)
    if which == "a":
        return dataclasses.replace(base, cluster_count=1)
    if which == "b":
        return dataclasses.replace(base, cluster_count=2)
    if 4 <= n <= 6:
        return dataclasses.replace(base, cluster_count=2, min_stacks=1, stack_fraction=0.2)
    return dataclasses.replace(base, cluster_count=3 if n >= 6 else 2)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    table, bin_ = TableSpec(), BinSpec()
    for n in range(3, 8):
        for k, which in enumerate("abc"):
            seed = 7100 + 10 * n + k
            objects = generate_clutter(n, seed, arrangement(n, which), table)
            spec = SceneSpec(f"thesis_fig_7_1_{n}{which}", table, bin_, objects)
            validate_scene(spec)
            write_scene(spec, OUT / f"n{n}_{which}.yaml")
            print(OUT / f"n{n}_{which}.yaml", len(objects))


if __name__ == "__main__":
    main()
