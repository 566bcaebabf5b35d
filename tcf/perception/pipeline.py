"""One perception pass (thesis Sec. 4.3-4.4.1): cloud -> table, segments, object models.

Stages (the keys of ``PerceptionResult.timings``, wall-clock seconds, and of ``cpu_timings``, process
CPU seconds: :mod:`tcf.perception.timing`):

``input_downsample`` only when the cloud has more than ``max_input_points`` finite points
              (logged): one point per ``max_points_voxel`` voxel goes on, labels are mapped back;
``tabletop``  table plane, hull and prism on the whole cloud (:func:`extract_tabletop`);
``downsample`` only when the prism holds more than ``max_points`` points (logged);
``filter``    statistical outlier removal on the prism points only (why: module docstring of
              :mod:`tcf.perception.tabletop`);
``segment``   the configured :class:`tcf.interfaces.segmenter.Segmenter` on the kept points;
``merge_slivers`` :func:`tcf.perception.slivers.merge_slivers` (thin side-face segments into their object);
``split_color`` :func:`tcf.perception.color_split.split_by_color` (segments of two colours cut in two);
``merge_color`` :func:`tcf.perception.color_merge.merge_by_color` (touching segments of one colour joined);
``merge_occluded`` :func:`tcf.perception.occlusion.merge_occluded` (one object's parts across an occluder);
``model``     :func:`model_objects`; ``total`` everything.

Labels are one int32 per *input* point: -1 unassigned (NaN, off the table, outlier, left out
by the segmenter, or in a dropped segment), 0 table, k >= 1 object ``o{k-1}``.
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass, field

import numpy as np

from tcf.cloud import PointCloud
from tcf.interfaces.segmenter import Segmenter
from tcf.perception.color_merge import merge_by_color
from tcf.perception.color_split import split_by_color
from tcf.perception.occlusion import merge_occluded
from tcf.perception.slivers import merge_slivers
from tcf.objects import ObjectModel
from tcf.perception.config import PerceptionConfig
from tcf.perception.errors import SegmenterOutputError
from tcf.perception.filtering import statistical_outlier_mask
from tcf.perception.geometry import voxel_representatives
from tcf.perception.modelling import model_objects
from tcf.perception.tabletop import Tabletop, extract_tabletop
from tcf.perception.timing import StageClock
from tcf.plane import Plane

log = logging.getLogger("tcf.perception")


@dataclass
class PerceptionResult:
    """What one perception pass found.

    Attributes:
        plane: the table plane (frame of the cloud), normal up / towards the sensor.
        tabletop: the table and prism masks, the hull and the tabletop step timings.
        labels: (N,) int32 per input point: -1 unassigned, 0 table, k >= 1 object ``o{k-1}``.
        objects: the object models ``o0..oK-1``.
        timings: wall-clock seconds per stage (module docstring).
        segment_indices: (M,) input rows handed to the segmenter (prism points kept by the filter).
        segment_ids: (M,) the segmenter's ids for them.
        cpu_timings: process CPU seconds per stage (every thread; the keys of ``timings``).
    """

    plane: Plane
    tabletop: Tabletop
    labels: np.ndarray
    objects: list[ObjectModel]
    timings: dict[str, float] = field(default_factory=dict)
    segment_indices: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    segment_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))
    cpu_timings: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-friendly summary (no per-point arrays)."""
        return {
            "plane": self.plane.to_dict(),
            "num_objects": len(self.objects),
            "objects": [o.to_dict() for o in self.objects],
            "table_points": int((self.labels == 0).sum()),
            "object_points": int((self.labels > 0).sum()),
            "timings": dict(self.timings),
            "tabletop_timings": dict(self.tabletop.timings),
        }


def _check_segment_ids(ids: object, n: int, segmenter: object) -> np.ndarray:
    arr = np.asarray(ids)
    name = type(segmenter).__name__
    if arr.shape != (n,):
        raise SegmenterOutputError(
            f"segmenter {name} returned ids of shape {arr.shape} for {n} points",
            "Segmenter.segment must return one id per input point, shape (N,)",
        )
    if arr.dtype.kind not in "iu" and not (arr.dtype.kind == "f" and np.all(arr == np.round(arr))):
        raise SegmenterOutputError(
            f"segmenter {name} returned non-integer ids (dtype {arr.dtype})",
            "return an int32 array of ids, -1 unassigned",
        )
    return arr.astype(np.int32)


def _to_input_rows(
    labels: np.ndarray,
    top: Tabletop,
    kept: np.ndarray,
    rows: np.ndarray,
    slot: np.ndarray,
    finite_rows: np.ndarray,
    n_input: int,
) -> tuple[np.ndarray, Tabletop, np.ndarray]:
    """Labels, tabletop masks and segmenter rows of a downsampled cloud, over the input rows.

    ``rows`` are the input rows of the voxel representatives perception ran on, ``slot`` the
    representative of each finite input row ``finite_rows``; non-finite rows stay -1 / False.
    """
    full = np.full(n_input, -1, dtype=np.int32)
    full[finite_rows] = labels[slot]

    def mask(m: np.ndarray) -> np.ndarray:
        out = np.zeros(n_input, dtype=bool)
        out[finite_rows] = m[slot]
        return out

    top = dataclasses.replace(
        top, table_mask=mask(top.table_mask), object_mask=mask(top.object_mask), finite_mask=mask(top.finite_mask)
    )
    return full, top, rows[kept]


def perceive(
    cloud: PointCloud, segmenter: Segmenter, cfg: PerceptionConfig | None = None, seed: int = 0
) -> PerceptionResult:
    """Table, segments and object models of ``cloud`` (m, any frame; ``world`` for a sensor's capture).

    Args:
        cloud: the captured cloud, organized or not, NaN rows allowed.
        segmenter: splits the filtered tabletop points into objects (gets them in ``cloud.frame``).
        cfg: perception parameters.
        seed: seed of every RANSAC (table and top surfaces): the same seed, cloud and
            segmenter give the same result.

    Raises:
        The :mod:`tcf.perception.errors` of :func:`extract_tabletop`, and
        :class:`SegmenterOutputError` when the segmenter breaks its contract.
    """
    cfg = cfg or PerceptionConfig()
    clock = StageClock()
    timings, t_start = clock.wall, clock.start
    xyz, rgb_all = cloud.xyz, cloud.rgb
    n_input = len(xyz)
    # A huge cloud goes on as one point per voxel; `rows` are their input rows and `slot` maps
    # every finite input row (`finite_rows`) to its representative, to label every input point.
    rows = slot = finite_rows = None
    if cfg.max_input_points > 0 and n_input > cfg.max_input_points:
        finite_rows = np.flatnonzero(np.isfinite(xyz[:, 0] + xyz[:, 1] + xyz[:, 2]))
        if len(finite_rows) > cfg.max_input_points:
            first, slot = voxel_representatives(xyz[finite_rows], cfg.max_points_voxel)
            rows = finite_rows[first]
            log.warning(
                "perception: %d points > perception.max_input_points %d: voxel-downsampled at %.4f m to %d "
                "(every point gets its voxel's label)%s",
                len(finite_rows), cfg.max_input_points, cfg.max_points_voxel, len(rows),
                "; still over the budget: raise perception.max_points_voxel" if len(rows) > cfg.max_input_points else "",
            )
            xyz = xyz[rows]
            rgb_all = None if rgb_all is None else rgb_all[rows]
            clock.record("input_downsample", t_start)

    top = extract_tabletop(xyz, cfg, seed=seed, frame=cloud.frame)
    clock.record("tabletop", t_start)

    t = clock.now()
    prism = np.flatnonzero(top.object_mask)
    work, prism_slot = prism, None  # `prism_slot` maps each prism point to its representative in `work`
    if len(prism) > cfg.max_points:
        first, prism_slot = voxel_representatives(xyz[prism], cfg.max_points_voxel)
        work = prism[first]
        log.info(
            "perception: %d tabletop points > perception.max_points %d: voxel-downsampled at %.4f m to %d",
            len(prism),
            cfg.max_points,
            cfg.max_points_voxel,
            len(work),
        )
        clock.record("downsample", t)
        t = clock.now()

    keep = statistical_outlier_mask(xyz[work], cfg.mean_k, cfg.std_ratio)
    kept = work[keep]
    clock.record("filter", t)

    t = clock.now()
    if len(kept):
        rgb = None if rgb_all is None else rgb_all[kept]
        raw = segmenter.segment(PointCloud(xyz[kept], cloud.frame, rgb), top.plane)
        ids = _check_segment_ids(raw, len(kept), segmenter)
    else:  # a bare table: nothing to segment
        ids = np.zeros(0, np.int32)
    clock.record("segment", t)

    # The kept points and colours once for every post-step (the segmenter got its own copies above).
    kept_xyz = xyz[kept]
    kept_rgb = None if rgb_all is None else rgb_all[kept]
    if cfg.merge_sliver_thickness > 0 and len(ids):
        t = clock.now()
        ids, merges = merge_slivers(kept_xyz, ids, top.plane, cfg.merge_sliver_thickness, cfg.merge_sliver_gap,
                                    cfg.min_object_points)
        if merges:
            log.info("perception: merged %d sliver segment(s) into their neighbours %s", len(merges), merges)
        clock.record("merge_slivers", t)

    if cfg.split_color_delta > 0 and len(ids):
        t = clock.now()
        ids, splits = split_by_color(kept_xyz, kept_rgb, ids, top.plane,
                                     cfg.split_color_delta, cfg.split_color_gap, cfg.merge_sliver_thickness,
                                     cfg.min_object_points, cfg.split_color_max_parts, seed)
        if splits:
            log.info("perception: split %d segment(s) by colour (segment, parts) %s", len(splits), splits)
        clock.record("split_color", t)

    if cfg.merge_color_delta > 0 and len(ids):
        t = clock.now()
        ids, joined = merge_by_color(kept_xyz, kept_rgb, ids,
                                     cfg.merge_color_delta, cfg.merge_color_gap)
        if joined:
            log.info("perception: merged %d touching segment(s) of one colour (kept, absorbed) %s", len(joined), joined)
        clock.record("merge_color", t)

    if cfg.merge_occluded_delta > 0 and len(ids):
        t = clock.now()
        if cloud.shape is None or rows is not None or cloud.sensor_position is None or rgb_all is None:
            log.debug("perception: merge_occluded needs an organized, coloured cloud with a known sensor: skipped")
        else:
            ids, joined = merge_occluded(kept_xyz, kept_rgb, ids, kept, cloud.shape, cfg.merge_occluded_delta,
                                         cfg.merge_occluded_gap, top.finite_mask, cloud.sensor_position)
            if joined:
                log.info("perception: joined %d segment pair(s) across an occluder (kept, absorbed) %s", len(joined),
                         joined)
        clock.record("merge_occluded", t)

    t = clock.now()
    objects = model_objects(kept_xyz, ids, top.plane, cfg, seed)
    clock.record("model", t)

    labels = np.full(len(xyz), -1, dtype=np.int32)
    labels[top.table_mask] = 0
    work_labels = np.full(len(work), -1, dtype=np.int32)
    kept_rows = np.flatnonzero(keep)
    by_segment = {o.extra["segment"]: k + 1 for k, o in enumerate(objects)}
    if by_segment:
        lut = np.full(int(ids.max()) + 2, -1, dtype=np.int32)  # segment id + 1 -> label (-1 stays -1)
        for seg, label in by_segment.items():
            lut[seg + 1] = label
        work_labels[kept_rows] = lut[ids + 1]
    # Downsampled prism points take their representative's label; otherwise slot is identity.
    labels[prism] = work_labels if prism_slot is None else work_labels[prism_slot]
    if rows is not None:  # back from the voxels of a huge cloud to every input row
        labels, top, kept = _to_input_rows(labels, top, kept, rows, slot, finite_rows, n_input)
    clock.record("total", t_start)
    log.info(
        "perception: %d objects, %d table points, %.1f ms (%s)",
        len(objects),
        int(top.table_mask.sum()),
        1e3 * timings["total"],
        ", ".join(f"{k} {1e3 * v:.1f}" for k, v in timings.items() if k != "total"),
    )
    return PerceptionResult(top.plane, top, labels, objects, timings, kept, ids, clock.cpu)
