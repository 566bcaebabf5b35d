"""``tcf-bench bench=segmentation``: labelled PCD files, the scores, the categories, and the acceptance figure
on the real Kinect frames of mOSD learn (../shared/data/mosd-learn) with ``perception=real``."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from tcf.bench.segmentation import categories_of, score_segments
from tcf.cloud import PointCloud
from tcf.evaluation.labelled import read_labelled_pcd, truth_of_labels, write_labelled_pcd

def _mosd_dir() -> Path:
    """``TCF_MOSD_DIR``, else ``shared/data/mosd-learn`` beside the checkout or any folder above it
    (the team's data sits in ../shared; a CI clone may be deeper)."""
    if os.environ.get("TCF_MOSD_DIR"):
        return Path(os.environ["TCF_MOSD_DIR"])
    here = Path(__file__).resolve()
    for parent in here.parents[1:]:
        if (parent / "shared" / "data" / "mosd-learn").is_dir():
            return parent / "shared" / "data" / "mosd-learn"
    return here.parents[2] / "shared" / "data" / "mosd-learn"


MOSD = _mosd_dir()


def test_mosd_labels_to_objects() -> None:
    assert truth_of_labels(np.array([0, 1, 9, 20, 21, 29, 30, 45])).tolist() == [-1, -1, -1, 2, 2, 2, 3, 4]


def test_labelled_pcd_round_trip(tmp_path) -> None:
    rng = np.random.default_rng(0)
    xyz = rng.uniform(-1, 1, size=(12, 3))
    xyz[3] = np.nan
    rgb = rng.integers(0, 255, size=(12, 3)).astype(np.uint8)
    objects = np.array([-1, 0, 0, 1, 1, 2, -1, -1, 0, 1, 2, 2])
    table = objects < 0
    path = write_labelled_pcd(tmp_path / "c.pcd", PointCloud(xyz, "camera", rgb, shape=(3, 4)), objects, table)
    back = read_labelled_pcd(path)
    assert back.cloud.shape == (3, 4) and back.cloud.frame == "camera"
    np.testing.assert_allclose(back.cloud.xyz, xyz.astype(np.float32), equal_nan=True)
    assert (back.cloud.rgb == rgb).all()
    expected = np.where(objects >= 0, objects + 2, -1)
    expected[3] = -1  # a NaN point is "no data" (label 0)
    assert back.truth.tolist() == expected.tolist()
    assert back.raw[3] == 0 and back.raw[0] == 1


def test_scores_count_over_under_and_spurious_segments() -> None:
    # objects 5 (40 points), 6 (20) and 7 (20); 60 background points
    truth = np.array([5] * 40 + [6] * 20 + [7] * 20 + [-1] * 60)
    labels = np.array([1] * 25 + [2] * 15   # object 5 in two segments: one extra (over)
                      + [3] * 40           # objects 6 and 7 in one segment (under)
                      + [4] * 40 + [0] * 20)  # a segment on the background (spurious) and table
    s = score_segments(labels, truth, min_points=10, under_share=0.2)
    assert s["segments"] == 4 and s["over"] == 1 and s["under"] == 1 and s["spurious"] == 1
    assert s["ious"] == pytest.approx([25 / 40, 0.5, 0.5])


def test_categories_from_the_readme_table(tmp_path) -> None:
    (tmp_path / "README.md").write_text("| files | category |\n|---|---|\n| learn0, 4, 8 | boxes |\n| learn17 | stacks |\n")
    cats = categories_of(tmp_path, ["learn0", "learn4", "learn8", "learn17", "other"], None)
    assert cats == {"learn0": "boxes", "learn4": "boxes", "learn8": "boxes", "learn17": "stacks", "other": "all"}
    assert categories_of(tmp_path, ["learn0"], {"mine": ["learn0.pcd"]}) == {"learn0": "mine"}


@pytest.mark.segmenters
@pytest.mark.skipif(not MOSD.is_dir(), reason=f"the mOSD learn subset is not at {MOSD} nor in a shared/data/ above the "
                    "checkout: set TCF_MOSD_DIR=<folder of learn*.pcd>")
def test_mosd_learn_with_the_real_preset(tmp_path, tcf_cli) -> None:
    """The issue's acceptance on the learn subset: >= 85 % of objects at IoU >= 0.5, <= 1.3 segments each."""
    out = tcf_cli("tcf-bench", "bench=segmentation", f"dataset={MOSD}", "perception=real", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr
    total = out.result["total"]
    assert total["files"] == 16 and total["objects"] == 40
    assert total["fraction_iou_ge_0.5"] >= 0.85 and total["segments_per_object"] <= 1.3, total
    assert set(out.result["categories"]) == {"boxes", "stacked boxes", "occluded objects", "cylindric objects"}
    bench = json.loads((tmp_path / "bench.json").read_text())
    assert bench["total"] == total and len(bench["files"]) == 16
    assert sorted(p.stem for p in (tmp_path / "scenes").glob("*.png")) == sorted(f["file"] for f in bench["files"])
    assert "cylindric objects" in (tmp_path / "bench.md").read_text()
