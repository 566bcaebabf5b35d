"""The episode trace: one record per iteration, written to disk after every change.

The file is rewritten atomically (temporary file + rename) each time a record is added or
updated, so a run that dies half-way still leaves a valid ``trace.json`` with every
iteration it finished.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


def write_json_atomic(path: Path, data: Any) -> None:
    """Write ``data`` as indented JSON to ``path`` through a temporary file and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=path.name, suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=2, default=_json_default)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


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
