"""How well the look-ahead (``predictor``) predicted the pushes that were executed.

For every iteration whose executed action the predictor simulated (the trace's
``predictions`` entry of that action), the predicted class is set against the real one,
classified from the executed action's outcome (ground truth, :class:`tcf.execution.Outcome`)
with the predictor's classes (:data:`tcf.interfaces.predictor.OUTCOMES`): ``off_table`` (an
object was lost during it), ``not_moved`` (the target did not move), ``neighbour_moved``
(another object's centre moved more than 1 cm), else ``as_planned``. ``toppled`` is not
observed by the outcome (no orientation is recorded) and counts as its real class's miss.
Rejected actions have no real outcome; they are counted per predicted class.

``python -m tcf.evaluation.prediction SWEEP_DIR...`` prints the per-class table as JSON.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from pathlib import Path
from typing import Any

from tcf.interfaces.predictor import OUTCOMES


def real_outcome(outcome: dict[str, Any]) -> str:
    """The predictor's class of an executed push's real ``outcome`` (a trace's ``outcome`` record)."""
    if outcome.get("lost"):
        return "off_table"
    if outcome.get("result") == "not_moved":
        return "not_moved"
    if any(v > 0.01 for v in (outcome.get("others_moved") or {}).values()):
        return "neighbour_moved"
    return "as_planned"


def prediction_accuracy(traces: list[Path]) -> dict[str, Any]:
    """Per real class: executed pushes, how many were predicted as that class, and the confusion;
    the rejections per predicted class; the seconds per prediction (median, count)."""
    confusion: Counter[tuple[str, str]] = Counter()
    rejected: Counter[str] = Counter()
    times: list[float] = []
    for path in traces:
        try:
            iterations = json.loads(Path(path).read_text()).get("iterations", [])
        except (OSError, ValueError):
            continue
        for rec in iterations:
            predictions = rec.get("predictions") or []
            times += [float(p.get("time", 0.0)) for p in predictions]
            executed = rec.get("action")
            for p in predictions:
                if p["action"] != executed:
                    rejected[p["outcome"]] += 1
            final = [p for p in predictions if p["action"] == executed]
            if executed and final and rec.get("outcome"):
                confusion[(real_outcome(rec["outcome"]), final[-1]["outcome"])] += 1
    per_class = {}
    for real in OUTCOMES:
        row = {pred: confusion[(real, pred)] for pred in OUTCOMES if confusion[(real, pred)]}
        total = sum(row.values())
        if total:
            per_class[real] = {"executed": total, "predicted_right": row.get(real, 0), "predicted_as": row}
    times.sort()
    return {"per_real_class": per_class, "rejected_by_predicted_class": dict(rejected),
            "accuracy": round(sum(confusion[(c, c)] for c in OUTCOMES) / max(sum(confusion.values()), 1), 4),
            "executed": sum(confusion.values()), "predictions": len(times),
            "median_seconds": times[len(times) // 2] if times else None}


def main(argv: list[str] | None = None) -> None:
    """Print :func:`prediction_accuracy` over the ``trace.json`` files under the given folders."""
    folders = [Path(a) for a in (sys.argv[1:] if argv is None else argv)]
    traces = sorted(t for f in folders for t in f.rglob("trace.json"))
    print(json.dumps(prediction_accuracy(traces), indent=1))


if __name__ == "__main__":
    main()
