"""Fixtures of the tcf-pybullet tests (helpers live in ``pybullet_helpers``, a unique module name)."""

from __future__ import annotations

from typing import Iterator

import pytest

pytest.importorskip("pybullet")  # skip only when the package is absent; a broken install fails

from tcf_pybullet.backend import PybulletRobot, create  # noqa: E402
from tcf_pybullet.config import PybulletConfig  # noqa: E402


@pytest.fixture
def robot() -> Iterator[PybulletRobot]:
    """A fresh PyBullet backend with the default config, closed afterwards."""
    backend = create(PybulletConfig())
    yield backend
    backend.close()
