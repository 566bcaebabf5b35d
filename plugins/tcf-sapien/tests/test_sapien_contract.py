"""The backend-agnostic robot contract (tcf.testing.robot_contract), run on the SAPIEN backend."""

from __future__ import annotations

from typing import Iterator

import pytest

from tcf.testing.robot_contract import RobotContract
from tcf_sapien.backend import SapienRobot, create
from tcf_sapien.config import SapienConfig

pytestmark = pytest.mark.sapien


class TestSapienContract(RobotContract):
    """RobotContract with a fresh SAPIEN backend (default config, renderer on) per test."""

    @pytest.fixture
    def robot(self) -> Iterator[SapienRobot]:
        backend = create(SapienConfig())
        yield backend
        backend.close()
