"""Entry point of the ``tcf`` plugin group: registers the ``unified_planning`` planner backend.

Imports nothing heavy: unified-planning is imported by the factory
``tcf_unified_planning.planner:create`` only.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_unified_planning.config import UnifiedPlanningConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy spec of ``planner/unified_planning`` to the tcf registry."""
    registry.add(
        "planner",
        "unified_planning",
        factory="tcf_unified_planning.planner:create",
        config=UnifiedPlanningConfig,
        requires=["unified_planning", "up_fast_downward"],
        description="the thesis domain through the unified-planning API; engine by name (default fast-downward, astar(blind()))",
    )
