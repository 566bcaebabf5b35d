"""The episode trace: one record per iteration, written to disk after every change.

The file is rewritten atomically (temporary file + rename) each time a record is added or
updated, so a run that dies half-way still leaves a valid ``trace.json`` with every
iteration it finished. :func:`object_record` and :func:`state_record` are the records of
what perception and state generation found (m, ``world``), :func:`iteration_line` an
iteration's record in one line for the log.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


def _umask() -> int:
    """The process's umask, read without changing it (Linux ``/proc``; else the usual 0o022)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    return 0o022


def write_json_atomic(path: Path, data: Any) -> None:
    """Write ``data`` as indented JSON to ``path`` through a temporary file and a rename.

    The file gets the mode a plain ``open(path, "w")`` gives (0644 under the usual umask), as
    every other output of a run, not ``mkstemp``'s 0600.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=path.name, suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=2, default=_json_default)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def object_record(obj: Any) -> dict[str, Any]:
    """A perceived object model for the trace: ``id``, ``points``, ``centroid``, ``box_dims``,
    ``top_height`` (m, 4 decimals) and ``hull_vertices``."""
    return {
        "id": obj.name,
        "points": int(len(obj.points)),
        "centroid": [round(float(v), 4) for v in obj.centroid],
        "box_dims": [round(float(v), 4) for v in obj.box_dims],
        "top_height": round(float(obj.top_height), 4),
        "hull_vertices": int(len(obj.hull_vertices)),
    }


def state_record(state: Any) -> dict[str, Any]:
    """A :class:`tcf.state.generator.StateResult` (or None) for the trace: ``facts`` (PDDL text,
    sorted), ``push_costs`` and ``push_lengths`` (m) keyed ``"o d"``."""
    from tcf.symbolic import format_fact

    if state is None:
        return {"facts": [], "push_costs": {}, "push_lengths": {}}
    return {
        "facts": sorted(format_fact(f) for f in state.state.facts),
        "push_costs": {f"{o} {d}": int(c) for (o, d), c in sorted(state.push_costs.items())},
        "push_lengths": {f"{o} {d}": round(float(v), 4) for (o, d), v in sorted(state.push_lengths.items())},
    }


def iteration_line(record: dict[str, Any]) -> str:
    """An iteration record for the log: objects, the action and its outcome, backtracks, status."""
    outcome = f" ({record['outcome']['result']})" if record.get("outcome") else ""
    backtracks = len(record["decision"]["backtracks"]) if record.get("decision") else 0
    return (f"{len(record.get('objects', []))} objects, {record.get('action') or 'no action'}{outcome}, "
            f"{backtracks} backtracks -> {record['status']}")


def _json_default(value: Any) -> Any:
    import numpy as np

    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if hasattr(value, "to_dict"):
        return value.to_dict()
    raise TypeError(f"cannot write {type(value).__name__} to JSON")


@dataclass
class EpisodeTrace:
    """Per-iteration records of an episode, mirrored to ``path`` on every change."""

    path: Path | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    iterations: list[dict[str, Any]] = field(default_factory=list)

    def add(self, record: dict[str, Any]) -> dict[str, Any]:
        """Append an iteration record and write the trace; returns the stored record."""
        self.iterations.append(record)
        self.flush()
        return record

    def flush(self) -> None:
        """Write the trace to ``path`` (no-op without a path)."""
        if self.path is not None:
            write_json_atomic(self.path, self.to_dict())

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly form."""
        return {"meta": self.meta, "iterations": self.iterations}
