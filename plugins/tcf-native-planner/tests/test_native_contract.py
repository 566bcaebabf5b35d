"""planner/native passes the planner contract with each heuristic, pruned and unpruned."""

from __future__ import annotations

import pytest

from tcf.testing.planner_contract import PlannerContract
from tcf_native_planner.config import NativeConfig
from tcf_native_planner.planner import NativePlanner, create

pytestmark = pytest.mark.native


class TestNativeBlocking(PlannerContract):
    @pytest.fixture
    def planner(self) -> NativePlanner:
        return create(NativeConfig())


class TestNativeGrasps(PlannerContract):
    @pytest.fixture
    def planner(self) -> NativePlanner:
        return create(NativeConfig(heuristic="grasps"))


class TestNativeUniformCostUnpruned(PlannerContract):
    @pytest.fixture
    def planner(self) -> NativePlanner:
        return create(NativeConfig(heuristic="zero", prune=False))
