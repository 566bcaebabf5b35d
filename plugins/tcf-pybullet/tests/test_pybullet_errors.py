"""Errors people can act on (tcf.testing.panda_contract), and PyBullet's own config checks."""

from __future__ import annotations

import pytest
from pybullet_helpers import PybulletPanda

from tcf.testing.panda_contract import PandaErrorContract
from tcf_pybullet.config import PybulletConfig

pytestmark = pytest.mark.pybullet


class TestPybulletErrors(PybulletPanda, PandaErrorContract):
    """PandaErrorContract on a fresh PyBullet backend (default config) per test."""


def test_bad_grasp_mode() -> None:
    with pytest.raises(ValueError, match="grasp_mode"):
        PybulletConfig(grasp_mode="magnet")
