"""Parameters of the unified-planning planner backend (the structured config of ``planner=unified_planning``).

No heavy import: this module is imported when plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from tcf.errors import ConfigError


@dataclass
class UnifiedPlanningConfig:
    """unified-planning backend parameters (seconds)."""

    name: str = "unified_planning"
    # A UP one-shot planner by name: fast-downward (any search config, handles the domain's
    # conditional effects), fast-downward-opt (LM-cut: rejects conditional effects), ...
    engine: str = "fast-downward"
    # For the fast-downward engine: its fast_downward_search_config, or its fast_downward_alias
    # when a word without parentheses (lama-first). astar(blind()) gives optimal plans, as in
    # the thesis; UP's own default would be lama-first (satisficing).
    search: str = "astar(blind())"
    # Further engine parameters, passed as they are (they override the ones derived above).
    params: dict[str, Any] = field(default_factory=dict)
    # Wall-clock limit of one plan() call: UP's solve timeout (it kills the engine's process
    # group) and, for fast-downward, its fast_downward_search_time_limit as a backstop.
    time_limit: float = 30.0

    def __post_init__(self) -> None:
        if not self.engine.strip():
            raise ConfigError(
                "planner.engine is empty", "give a UP one-shot planner name, e.g. planner.engine=fast-downward"
            )
        if not self.time_limit > 0:
            raise ConfigError(
                f"planner.time_limit must be positive, got {self.time_limit}",
                "give seconds, e.g. planner.time_limit=30",
            )
