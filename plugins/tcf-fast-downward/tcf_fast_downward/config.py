"""Parameters of the Fast Downward planner backend (the structured config of ``planner=fast_downward``).

No heavy import: this module is imported when plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tcf.errors import ConfigError


@dataclass
class FastDownwardConfig:
    """Fast Downward backend parameters (seconds, megabytes)."""

    name: str = "fast_downward"
    # A search configuration (passed as `--search CONFIG`) or a driver alias (`lama-first`,
    # `seq-opt-bjolp`, ...; a word without parentheses). The thesis used astar(blind()):
    # optimal, and fast enough for its problem sizes (Sec. 3.3). astar(hmax()) is optimal too.
    # On the command line quote it, or Hydra parses the parentheses: 'planner.search="astar(hmax())"'.
    search: str = "astar(blind())"
    # Listing 3.1's per-problem domain (one action per object and direction, constant costs)
    # instead of the lifted domain with the static (push-cost ?o ?d) function.
    grounded: bool = False
    # Grounded AND quantifier-free (every forall/exists expanded over the objects): no axioms
    # and no conditional effects, so astar(lmcut()) works (optimal, fast at 12+ objects) and
    # blind search is faster too. Same semantics and plans' costs; implies grounded names.
    strips: bool = False
    # Wall-clock limit of one plan() call. Enforced by a subprocess timeout that kills the
    # planner's process group, with Fast Downward's own (CPU, whole-second) limit as backstop.
    time_limit: float = 30.0
    memory_limit_mb: int | None = None  # Fast Downward's --overall-memory-limit; None: no limit
    translate_options: list[str] = field(
        default_factory=list
    )  # extra translator options, e.g. [--keep-unimportant-variables]
    driver: str | None = None  # another fast-downward.py (e.g. a source build); None: the one in up-fast-downward

    def __post_init__(self) -> None:
        if not self.search.strip():
            raise ConfigError(
                "planner.search is empty", "give a search config like astar(blind()) or an alias like lama-first"
            )
        if not self.time_limit > 0:
            raise ConfigError(
                f"planner.time_limit must be positive, got {self.time_limit}",
                "give seconds, e.g. planner.time_limit=30",
            )
        if self.memory_limit_mb is not None and self.memory_limit_mb <= 0:
            raise ConfigError(
                f"planner.memory_limit_mb must be positive, got {self.memory_limit_mb}",
                "give megabytes or null (no limit)",
            )
