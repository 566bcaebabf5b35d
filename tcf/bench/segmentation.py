"""``tcf-bench bench=segmentation dataset=DIR``: perception's segments against labelled clouds.

Every ``*.pcd`` of ``dataset`` with a ``label`` field (:mod:`tcf.evaluation.labelled`: the mOSD
convention, objects ``label // 10`` for labels >= 20; our simulated frames written the same way)
is perceived by :func:`tcf.perception.pipeline.perceive` with the configured segmenter and
``perception.*`` (``perception=real`` for real sensors), in the file's frame ``bench.frame``
(mOSD: ``camera``). Scores over the file's finite points, per ground-truth object with at least
``bench.min_points`` points (:func:`tcf.evaluation.segmentation.object_ious`; the table,
unassigned and filtered points are no segment):

- ``fraction_iou_ge_0.5``: objects whose best segment has IoU >= 0.5; ``mean_iou``: of the best IoUs;
- ``segments_per_object``: segments found / ground-truth objects;
- ``over``: extra segments, each segment being assigned to the object it shares most points with
  (an object with three segments counts 2); ``under``: segments holding at least
  ``bench.under_share`` of each of two or more objects' points (a merge); ``spurious``: segments
  mostly on no object (table edge, background).

Categories come from ``bench.categories`` (``{name: [file stems]}``), else from the dataset's
README table ``| files | category |`` (rows like ``| learn0, 4, 8, 12 | boxes |``: a bare number
repeats the first name's prefix), else every file is ``all``. Written: the table per file and per
category (stdout, ``bench.md``), the figures (``bench.json``) and ``scenes/<file>.png`` per file:
the ground truth beside the segments on the file's colours (organized clouds only).
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np
from omegaconf import DictConfig

from tcf.bench.common import format_table
from tcf.errors import ConfigError, InputFileError
from tcf.evaluation.labelled import LabelledCloud, read_labelled_pcd
from tcf.evaluation.segmentation import object_ious
from tcf.progress import progress

log = logging.getLogger("tcf.bench")
IOU_PASS = 0.5


@dataclass
class SegmentationBenchConfig:
    """The dataset and how to score it."""

    name: str = "segmentation"
    dataset: Optional[str] = None  # folder of labelled .pcd files (``dataset=DIR`` is shorthand)
    frame: str = "camera"  # frame of the files' points (mOSD: the Kinect's optical frame)
    min_points: int = 30  # ground-truth objects with fewer finite points are not scored
    under_share: float = 0.2  # a segment holding this share of two objects' points merges them
    categories: Optional[Dict[str, List[str]]] = None  # {category: [file stems]}; null: the README table
    pictures: bool = True
    files: List[str] = field(default_factory=list)  # only these stems (empty: every .pcd)


@dataclass
class FileScore:
    """The scores of one file (see the module docstring)."""

    name: str
    category: str
    objects: int
    segments: int
    passed: int
    ious: list[float]
    over: int
    under: int
    spurious: int
    warnings: list[str]

    def row(self) -> list[Any]:
        """The file's row of the table (the module docstring's columns)."""
        return [self.name, self.category, self.objects, self.segments, self.passed,
                float(np.mean(self.ious)) if self.ious else float("nan"), self.over, self.under, self.spurious]


def score_segments(labels: np.ndarray, truth: np.ndarray, min_points: int, under_share: float) -> dict[str, Any]:
    """Scores of perception ``labels`` (k >= 1 segments; 0 table, -1 none) against ``truth`` (>= 0 objects).

    Both (N,) over the same (finite) points. Returns ``ious`` (best IoU per scored object),
    ``segments``, ``over``, ``under`` and ``spurious`` (module docstring).
    """
    seg = np.where(np.asarray(labels) > 0, labels, -1).astype(np.int64)
    truth = np.asarray(truth, dtype=np.int64)
    scores = object_ious(seg, truth, min_points=min_points)
    scored = {s.object_id for s in scores}
    seg_ids = np.unique(seg[seg >= 0])
    obj_ids, obj_count = np.unique(truth[truth >= 0], return_counts=True)
    assigned: dict[int, int] = {}
    under = spurious = 0
    for s in seg_ids.tolist():
        mine = truth[seg == s]
        on = mine[mine >= 0]
        if len(on) * 2 < len(mine):  # mostly on no object
            spurious += 1
            continue
        ids, counts = np.unique(on, return_counts=True)
        best = int(ids[np.argmax(counts)])
        assigned[best] = assigned.get(best, 0) + 1
        share = counts / obj_count[np.searchsorted(obj_ids, ids)]
        if int((share >= under_share).sum()) >= 2:
            under += 1
    over = sum(n - 1 for o, n in assigned.items() if o in scored and n > 1)
    return {"ious": [s.iou for s in scores], "segments": int(len(seg_ids)), "over": over, "under": under,
            "spurious": spurious}


def categories_of(dataset: Path, stems: list[str], given: dict[str, list[str]] | None) -> dict[str, str]:
    """File stem -> category: ``given``, else the README's ``| files | category |`` table, else ``all``."""
    out = {stem: "all" for stem in stems}
    if given:
        for cat, names in given.items():
            for name in names:
                out[Path(str(name)).stem] = str(cat)
        return out
    readme = next((p for p in (dataset / "README.md", dataset / "README") if p.is_file()), None)
    if readme is None:
        return out
    for line in readme.read_text(errors="replace").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 2 or not cells[0] or set(cells[0]) <= set("-: "):
            continue
        names = [n.strip() for n in cells[0].split(",") if n.strip()]
        prefix = re.match(r"^(.*?)\d*$", names[0]).group(1) if names else ""
        for name in names:
            stem = prefix + name if name.isdigit() else name
            if stem in out:
                out[stem] = cells[1]
    return out


def _picture(path: Path, lc: LabelledCloud, labels: np.ndarray, n_segments: int, title: str) -> None:
    import cv2

    from tcf.drawing import overlay_image

    h, w = lc.cloud.shape  # type: ignore[misc]
    rgb = (lc.cloud.rgb if lc.cloud.rgb is not None else np.full((h * w, 3), 128, np.uint8)).reshape(h, w, 3)
    ids = np.unique(lc.truth[lc.truth >= 0])
    gt = np.where(lc.truth >= 0, np.searchsorted(ids, lc.truth) + 1, np.where(lc.raw > 0, 0, -1))
    left = overlay_image(rgb, gt, [f"gt{int(i)}" for i in ids], f"ground truth: {len(ids)} objects")
    right = overlay_image(rgb, labels, [f"o{k}" for k in range(n_segments)], title)
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), np.hstack([left, right]))


def _totals(rows: list[FileScore]) -> dict[str, Any]:
    ious = [v for r in rows for v in r.ious]
    objects = sum(r.objects for r in rows)
    return {
        "files": len(rows),
        "objects": objects,
        "segments": sum(r.segments for r in rows),
        "fraction_iou_ge_0.5": round(sum(r.passed for r in rows) / max(objects, 1), 4),
        "mean_iou": round(float(np.mean(ious)), 4) if ious else None,
        "segments_per_object": round(sum(r.segments for r in rows) / max(objects, 1), 3),
        "over": sum(r.over for r in rows),
        "under": sum(r.under for r in rows),
        "spurious": sum(r.spurious for r in rows),
    }


def run(cfg: DictConfig, bench: SegmentationBenchConfig) -> dict[str, Any]:
    """Score every labelled file of ``bench.dataset``; returns the table and the JSON-ready figures."""
    from tcf.app import run_dir_of_job
    from tcf.perception.config import PerceptionConfig
    from tcf.perception.errors import PerceptionError
    from tcf.perception.pipeline import perceive
    from tcf.registry import BuildContext, get_registry, to_dataclass

    if not bench.dataset:
        raise ConfigError("bench=segmentation needs a dataset", "give dataset=DIR, a folder of labelled .pcd files")
    dataset = Path(bench.dataset).expanduser()
    if not dataset.is_dir():
        raise InputFileError(f"dataset folder not found: {dataset}", "give dataset=DIR, a folder of labelled .pcd files")
    files = sorted(dataset.glob("*.pcd"), key=lambda p: (re.sub(r"\d+$", "", p.stem), _number(p.stem), p.stem))
    if bench.files:
        files = [p for p in files if p.stem in set(bench.files)]
    if not files:
        raise InputFileError(f"no .pcd files in {dataset}", "give a folder of labelled .pcd files (mOSD convention)")
    cats = categories_of(dataset, [p.stem for p in files], bench.categories)
    pcfg = to_dataclass(cfg.perception, PerceptionConfig)
    segmenter = get_registry().create("segmenter", cfg.segmenter, BuildContext(seed=int(cfg.seed)))
    run_dir = run_dir_of_job()
    rows: list[FileScore] = []
    for path in progress(files, total=len(files), desc="tcf-bench segmentation", unit="file", cfg=cfg, work=True):
        lc = read_labelled_pcd(path, bench.frame)
        finite = lc.cloud.finite_mask()
        try:
            result = perceive(lc.cloud, segmenter, pcfg, seed=int(cfg.seed))
            labels, n_seg, warnings = result.labels, len(result.objects), [w["code"] for w in result.tabletop.warnings]
        except PerceptionError as exc:  # a frame perception cannot read scores zero, the others go on
            log.warning("bench segmentation: %s: %s", path.name, exc)
            labels, n_seg, warnings = np.full(len(lc.cloud), -1, np.int32), 0, [type(exc).__name__]
        s = score_segments(labels[finite], lc.truth[finite], bench.min_points, bench.under_share)
        score = FileScore(path.stem, cats[path.stem], len(s["ious"]), s["segments"],
                          sum(v >= IOU_PASS for v in s["ious"]), s["ious"], s["over"], s["under"], s["spurious"],
                          warnings)
        rows.append(score)
        log.info("bench segmentation: %s: %d/%d objects at IoU >= 0.5, %d segments", path.stem, score.passed,
                 score.objects, score.segments)
        if bench.pictures and lc.cloud.shape is not None:
            _picture(run_dir / "scenes" / f"{path.stem}.png", lc, labels, n_seg,
                     f"{cfg.segmenter.name}: {n_seg} segments, {score.passed}/{score.objects} at IoU>=0.5")
    by_cat = {c: _totals([r for r in rows if r.category == c]) for c in dict.fromkeys(r.category for r in rows)}
    total = _totals(rows)
    header = ["file", "category", "objects", "segments", "IoU>=0.5", "mean IoU", "over", "under", "spurious"]
    table = format_table(header, [r.row() for r in rows])
    cat_rows = [[c, t["files"], t["objects"], t["segments"], f"{100 * t['fraction_iou_ge_0.5']:.1f}%",
                 t["mean_iou"], t["segments_per_object"], t["over"], t["under"], t["spurious"]]
                for c, t in [*by_cat.items(), ("total", total)]]
    cat_table = format_table(["category", "files", "objects", "segments", "IoU>=0.5", "mean IoU", "segs/object",
                              "over", "under", "spurious"], cat_rows)
    figures = {
        "dataset": str(dataset.resolve()),
        "segmenter": cfg.segmenter.name,
        "total": total,
        "categories": by_cat,
        "files": [{"file": r.name, "category": r.category, "objects": r.objects, "segments": r.segments,
                   "passed": r.passed, "ious": [round(v, 4) for v in r.ious], "over": r.over, "under": r.under,
                   "spurious": r.spurious, "warnings": r.warnings} for r in rows],
    }
    return {"table": f"{dataset}\n{table}\n\n{cat_table}", "figures": figures}


def _number(stem: str) -> int:
    m = re.search(r"(\d+)$", stem)
    return int(m.group(1)) if m else -1
