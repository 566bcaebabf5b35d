"""The Hydra configuration of tcf: the top-level schema and the ConfigStore entries.

``conf/config.yaml`` composes one option per config group. The groups named after the
backend kinds (``sensor``, ``robot``, ...) hold one structured config per registered
backend, stored here from the registry: ``tcf robot=NAME`` works for any installed plugin
without a YAML file, and a misspelt key or a wrong type is rejected against the plugin's
dataclass. YAML files in ``conf/<group>/`` are presets on top of those schemas.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore

from tcf.registry import KIND_NAMES, Registry
from tcf.scenes.spec import SceneConfig

CONF_DIR = Path(__file__).resolve().parent / "conf"


@dataclass
class OutputConfig:
    """What a run writes besides its JSON results."""

    images: bool = True  # rgb.png, depth.png
    cloud: bool = True  # cloud.ply


@dataclass
class TcfConfig:
    """The top-level config: the seed every random choice derives from, and one node per group."""

    seed: int = 0
    sensor: Any = None
    segmenter: Any = None
    collision: Any = None
    planner: Any = None
    reachability: Any = None
    robot: Any = None
    scene: SceneConfig = field(default_factory=SceneConfig)
    output: OutputConfig = field(default_factory=OutputConfig)


_STORED: set[int] = set()


def register_configs(registry: Registry) -> None:
    """Put the top-level schema, the scene schema and every backend's config into Hydra's ConfigStore."""
    if id(registry) in _STORED:
        return
    cs = ConfigStore.instance()
    cs.store(name="tcf_schema", node=TcfConfig)
    cs.store(group="scene", name="base", node=SceneConfig)
    for spec in registry.specs():
        cs.store(group=spec.kind, name=spec.name, node=spec.config, provider=spec.distribution or spec.plugin)
    _STORED.add(id(registry))


def kind_of_group(group: str) -> str | None:
    """The backend kind a config group selects, or None for other groups."""
    return group if group in KIND_NAMES else None
