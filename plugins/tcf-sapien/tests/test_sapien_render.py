"""SAPIEN (Vulkan) pictures against geometry (tcf.testing.render_contract)."""

from __future__ import annotations

import pytest

from tcf.testing.render_contract import RenderContract

pytestmark = [pytest.mark.sapien, pytest.mark.render]


class TestSapienRender(RenderContract):
    """RenderContract on the registered backend: a fresh SAPIEN backend, default config (renderer on)."""

    backend = "sapien"  # built through the registry with its default config, as tcf.testing does
