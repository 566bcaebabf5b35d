"""The segmentation-quality benchmark's seeded clutter scenes (``benchmarks/segmentation_quality.py``, the tests).

The scoring and the ground truth of a capture live in the core:
:func:`tcf.evaluation.segmentation.object_ious` and
:func:`tcf.evaluation.segmentation.tabletop_from_capture`. tcf core only (no engine import).
"""

from __future__ import annotations

from tcf.scenes.clutter import generate_clutter
from tcf.scenes.spec import THESIS_WIDTH_RANGE, BinSpec, ClutterSpec, SceneSpec, TableSpec


def quality_scene(seed: int) -> SceneSpec:
    """Benchmark scene ``seed``: ``6 + seed % 5`` clutter objects (touching pairs, stacks) on the default table."""
    table = TableSpec()
    # The thesis's 3-7 cm widths (not the graspable default): the scenes the quality figures were measured on.
    objects = generate_clutter(6 + seed % 5, seed, ClutterSpec(width_range=list(THESIS_WIDTH_RANGE)), table)
    return SceneSpec(f"clutter{seed}", table, BinSpec(), objects)
