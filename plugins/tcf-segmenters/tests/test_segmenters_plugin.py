"""The two backends are found through the ``tcf`` entry point and built by the registry."""

from __future__ import annotations

import subprocess
import sys

import pytest
from omegaconf import OmegaConf

from tcf.interfaces.segmenter import Segmenter
from tcf.registry import discover
from tcf_segmenters.config import EuclideanConfig, LccpConfig
from tcf_segmenters.euclidean import EuclideanSegmenter
from tcf_segmenters.lccp import LccpSegmenter


@pytest.mark.parametrize(
    "name, config, factory, cls",
    [
        ("euclidean", EuclideanConfig, "tcf_segmenters.euclidean:create", EuclideanSegmenter),
        ("lccp", LccpConfig, "tcf_segmenters.lccp:create", LccpSegmenter),
    ],
)
def test_entry_point_registers_and_creates(name: str, config: type, factory: str, cls: type) -> None:
    registry = discover(autoload=True)
    spec = registry.get("segmenter", name)
    assert spec.factory == factory and spec.config is config
    assert spec.distribution == "tcf-segmenters" and spec.plugin == "segmenters"
    assert not registry.missing_imports(spec)
    assert not [b for b in registry.broken if b.plugin == "segmenters"]
    backend = registry.create("segmenter", config())
    assert isinstance(backend, cls) and isinstance(backend, Segmenter)


def test_config_is_omegaconf_structured() -> None:
    node = OmegaConf.merge(OmegaConf.structured(LccpConfig), {"seed_resolution": 0.03, "viewpoint": [0.9, 0.0, 0.7]})
    seg = discover(autoload=True).create("segmenter", node)
    assert seg.cfg.seed_resolution == 0.03 and seg.cfg.viewpoint == [0.9, 0.0, 0.7]
    seg = discover(autoload=True).create("segmenter", {"name": "euclidean", "tolerance": 0.02})
    assert seg.cfg.tolerance == 0.02


def test_entry_module_imports_nothing_heavy() -> None:
    code = (
        "import sys, tcf_segmenters.plugin, tcf_segmenters.config; "
        "print(*[m in sys.modules for m in ('open3d', 'scipy', 'tcf_segmenters.lccp', 'tcf_segmenters.euclidean')])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False"] * 4
