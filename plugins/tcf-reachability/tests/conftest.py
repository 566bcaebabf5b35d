"""Test set-up of tcf-reachability: skip when pinocchio or PyBullet is absent.

Helpers live in ``reach_helpers`` (a repo-unique module name); nothing is imported from here.
"""

from __future__ import annotations

from typing import Iterator

import pytest

pytest.importorskip("pinocchio")  # skip only when the package is absent; a broken install fails
pytest.importorskip("pybullet")

from tcf_pybullet.backend import PybulletRobot, create  # noqa: E402
from tcf_pybullet.config import PybulletConfig  # noqa: E402



@pytest.fixture(scope="module")
def reach_robot() -> Iterator[PybulletRobot]:
    """One PyBullet backend per test module (the arm model and FK; no scene unless a test loads one)."""
    backend = create(PybulletConfig())
    yield backend
    backend.close()
