"""The look-ahead's accuracy against the executed outcomes (tcf.evaluation.prediction)."""

from __future__ import annotations

import json
from pathlib import Path

from tcf.evaluation.prediction import prediction_accuracy, real_outcome


def test_real_outcome_classes() -> None:
    assert real_outcome({"result": "moved", "lost": ["obj3"]}) == "off_table"
    assert real_outcome({"result": "not_moved", "lost": []}) == "not_moved"
    assert real_outcome({"result": "moved", "others_moved": {"obj1": 0.03}}) == "neighbour_moved"
    assert real_outcome({"result": "moved", "others_moved": {"obj1": 0.005}}) == "as_planned"


def test_confusion_counts_the_executed_and_the_rejected(tmp_path: Path) -> None:
    trace = {"iterations": [
        {"action": "(push o0 dir1)", "outcome": {"result": "moved", "others_moved": {"obj2": 0.04}},
         "predictions": [{"action": "(push o1 dir2)", "outcome": "off_table", "time": 0.2},
                         {"action": "(push o0 dir1)", "outcome": "neighbour_moved", "time": 0.4}]},
        {"action": "(push o0 dir3)", "outcome": {"result": "moved", "lost": ["obj1"]},
         "predictions": [{"action": "(push o0 dir3)", "outcome": "as_planned", "time": 0.3}]},
        {"action": "(grasp o0)", "outcome": {"result": "in_bin"}},
    ]}
    (tmp_path / "trace.json").write_text(json.dumps(trace))
    acc = prediction_accuracy([tmp_path / "trace.json"])
    assert acc["executed"] == 2 and acc["accuracy"] == 0.5 and acc["predictions"] == 3
    assert acc["per_real_class"]["neighbour_moved"] == {"executed": 1, "predicted_right": 1,
                                                        "predicted_as": {"neighbour_moved": 1}}
    assert acc["per_real_class"]["off_table"]["predicted_as"] == {"as_planned": 1}
    assert acc["rejected_by_predicted_class"] == {"off_table": 1} and acc["median_seconds"] == 0.3
