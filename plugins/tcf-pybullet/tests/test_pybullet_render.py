"""TinyRenderer pictures against geometry (tcf.testing.render_contract), on the PyBullet backend."""

from __future__ import annotations

import pytest

from tcf.testing.render_contract import RenderContract

pytestmark = [pytest.mark.pybullet, pytest.mark.render]


class TestPybulletRender(RenderContract):
    """RenderContract on the registered backend: a fresh PyBullet backend, default config."""

    backend = "pybullet"  # built through the registry with its default config, as tcf.testing does
