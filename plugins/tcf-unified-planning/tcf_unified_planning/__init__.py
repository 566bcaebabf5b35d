"""tcf-unified-planning: the unified-planning planner backend of tcf.

The entry point ``tcf_unified_planning.plugin`` registers ``planner/unified_planning``;
unified-planning (slow to import: about 1.5 s) is imported only by
:mod:`tcf_unified_planning.model` and :mod:`tcf_unified_planning.planner`.
"""

from tcf_unified_planning.config import UnifiedPlanningConfig

__all__ = ["UnifiedPlanningConfig"]
