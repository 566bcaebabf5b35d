"""Ground truth and metrics: how an episode, a segmentation or a stack is scored against the simulator.

One concept a module; everything here reads the backend's or the renderer's ground truth
(``world`` frame, m) and never drives a backend:

:mod:`tcf.evaluation.places`        where an object is: :func:`classify` (``table`` / ``bin`` /
                                    ``lost``), :func:`in_bin`, :func:`on_table`,
                                    :func:`in_bin_footprint` (the bin's outline seen from above) and
                                    the trace's :func:`truth_record`;
:mod:`tcf.evaluation.matching`      which scene object a perceived object is: :func:`match_object`;
:mod:`tcf.evaluation.segmentation`  segmentation quality: per-object best-match IoU
                                    (:func:`object_ious`) and the object points of a capture by its
                                    renderer's ground truth (:func:`tabletop_from_capture`);
:mod:`tcf.evaluation.resting`       the ground truth of ``on``: :func:`resting_on`;
:mod:`tcf.evaluation.episode`       an episode's result and its metrics: :class:`EpisodeSummary`,
                                    :data:`SUBSYSTEMS`, :data:`METRICS`.

A new metric goes here: an episode metric into :meth:`EpisodeSummary.metrics` and
:data:`METRICS` (``tcf-bench bench=clearing`` tabulates every key of :data:`METRICS`).
"""

from __future__ import annotations

from tcf.evaluation.episode import METRICS, SUBSYSTEMS, EpisodeSummary
from tcf.evaluation.matching import match_object
from tcf.evaluation.places import classify, in_bin, in_bin_footprint, on_table, truth_record
from tcf.evaluation.resting import resting_on
from tcf.evaluation.segmentation import MIN_VISIBLE_POINTS, ObjectScore, Tabletop, object_ious, tabletop_from_capture

__all__ = [
    "METRICS", "MIN_VISIBLE_POINTS", "SUBSYSTEMS", "EpisodeSummary", "ObjectScore", "Tabletop", "classify", "in_bin",
    "in_bin_footprint", "match_object", "object_ious", "on_table", "resting_on", "tabletop_from_capture", "truth_record",
]
