"""planner/fast_downward passes the planner contract in each of its PDDL encodings."""

from __future__ import annotations

import pytest

pytest.importorskip("up_fast_downward")  # skip only when the package is absent

from tcf_fast_downward.config import FastDownwardConfig  # noqa: E402
from tcf_fast_downward.planner import FastDownwardPlanner, create  # noqa: E402

from tcf.testing.planner_contract import PlannerContract  # noqa: E402

pytestmark = pytest.mark.fast_downward


class TestFastDownwardLifted(PlannerContract):
    @pytest.fixture
    def planner(self) -> FastDownwardPlanner:
        return create(FastDownwardConfig(time_limit=30))


class TestFastDownwardGrounded(PlannerContract):
    @pytest.fixture
    def planner(self) -> FastDownwardPlanner:
        return create(FastDownwardConfig(grounded=True, time_limit=30))


class TestFastDownwardStripsLmcut(PlannerContract):
    @pytest.fixture
    def planner(self) -> FastDownwardPlanner:
        return create(FastDownwardConfig(strips=True, search="astar(lmcut())", time_limit=30))
