"""The backend-agnostic collision contract (tcf.testing.collision_contract) on the coal checker."""

from __future__ import annotations

import pytest

from tcf.testing.collision_contract import CollisionContract
from tcf_coal import CoalConfig
from tcf_coal.checker import CoalChecker, create

pytestmark = pytest.mark.coal


class TestCoalContract(CollisionContract):
    """CollisionContract with the default coal checker (signed distance)."""

    @pytest.fixture
    def checker(self) -> CoalChecker:
        return create(CoalConfig())


class TestCoalUnsignedContract(CollisionContract):
    """CollisionContract with ``signed_distance=False`` (0.0 inside, like fcl)."""

    @pytest.fixture
    def checker(self) -> CoalChecker:
        return create(CoalConfig(signed_distance=False))
