"""planner/unified_planning passes the planner contract (engine fast-downward, astar(blind()))."""

from __future__ import annotations

import pytest

pytest.importorskip("unified_planning")  # skip only when the package is absent
pytest.importorskip("up_fast_downward")

from tcf_unified_planning.config import UnifiedPlanningConfig  # noqa: E402
from tcf_unified_planning.planner import UnifiedPlanningPlanner, create  # noqa: E402

from tcf.testing.planner_contract import PlannerContract  # noqa: E402

pytestmark = pytest.mark.unified_planning


class TestUnifiedPlanningFastDownward(PlannerContract):
    @pytest.fixture(scope="class")
    @classmethod
    def planner(cls) -> UnifiedPlanningPlanner:
        return create(UnifiedPlanningConfig(time_limit=30))


class TestUnifiedPlanningFastDownwardHmax(PlannerContract):
    @pytest.fixture(scope="class")
    @classmethod
    def planner(cls) -> UnifiedPlanningPlanner:
        return create(UnifiedPlanningConfig(search="astar(hmax())", time_limit=30))
