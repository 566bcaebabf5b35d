"""The backend-agnostic collision contract (tcf.testing.collision_contract) on the fcl checker."""

from __future__ import annotations

import pytest

from tcf.testing.collision_contract import CollisionContract
from tcf_fcl import FclConfig
from tcf_fcl.checker import FclChecker, create

pytestmark = pytest.mark.fcl


class TestFclContract(CollisionContract):
    """CollisionContract with the default fcl checker (libccd solver)."""

    @pytest.fixture
    def checker(self) -> FclChecker:
        return create(FclConfig())


class TestFclIndepContract(CollisionContract):
    """CollisionContract with FCL's own GJK solver (``gjk_solver="indep"``)."""

    @pytest.fixture
    def checker(self) -> FclChecker:
        return create(FclConfig(gjk_solver="indep"))
