"""The backend-agnostic robot contract (tcf.testing.robot_contract), run on the PyBullet backend."""

from __future__ import annotations

from typing import Iterator

import pytest

from tcf.testing.robot_contract import RobotContract
from tcf_pybullet.backend import PybulletRobot, create
from tcf_pybullet.config import PybulletConfig

pytestmark = pytest.mark.pybullet


class TestPybulletContract(RobotContract):
    """RobotContract with a fresh PyBullet backend (default config) per test."""

    @pytest.fixture
    def robot(self) -> Iterator[PybulletRobot]:
        backend = create(PybulletConfig())
        yield backend
        backend.close()
