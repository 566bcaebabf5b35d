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
from typing import Any, Optional

from hydra.core.config_store import ConfigStore

from tcf.perception.config import PerceptionConfig
from tcf.registry import KIND_NAMES, Registry
from tcf.scenes.spec import SceneConfig
from tcf.state.config import StateConfig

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
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    state: StateConfig = field(default_factory=StateConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    bench: Any = None  # tcf-bench: the benchmark's parameters (its config group)


@dataclass
class InputConfig:
    """A point cloud file to perceive instead of a simulated capture (``tcf-perceive input=FILE``).

    ``frame`` is the frame of the file's points: ``world`` (robot base, z up) or ``camera``
    (sensor at the origin, OpenCV axes). ``extrinsics`` is the camera pose in ``world``, as 16
    numbers (row-major 4x4), 7 (x, y, z, qx, qy, qz, qw) or 6 (x, y, z, roll, pitch, yaw), in
    metres and radians, or the path of a .npy/.txt 4x4 matrix; with it a ``camera`` cloud is
    moved into ``world`` before perception.
    """

    file: Optional[str] = None
    frame: str = "world"
    extrinsics: Any = None


@dataclass
class PerceiveConfig(TcfConfig):
    """``tcf-perceive``: the main config plus the input cloud and an output folder."""

    input: InputConfig = field(default_factory=InputConfig)
    output_dir: Optional[str] = None  # write here instead of the Hydra run directory


_STORED: set[int] = set()


def register_configs(registry: Registry) -> None:
    """Put the top-level schema, the scene schema and every backend's config into Hydra's ConfigStore."""
    if id(registry) in _STORED:
        return
    cs = ConfigStore.instance()
    # The top-level schema is a group of its own so an app's primary config can swap it for
    # an extended one (`override schema: perceive`) while reusing conf/config.yaml.
    cs.store(group="schema", name="tcf", node=TcfConfig, package="_global_")
    cs.store(group="schema", name="perceive", node=PerceiveConfig, package="_global_")
    cs.store(group="scene", name="base", node=SceneConfig)
    for spec in registry.specs():
        cs.store(group=spec.kind, name=spec.name, node=spec.config, provider=spec.distribution or spec.plugin)
    _STORED.add(id(registry))


def kind_of_group(group: str) -> str | None:
    """The backend kind a config group selects, or None for other groups."""
    return group if group in KIND_NAMES else None
