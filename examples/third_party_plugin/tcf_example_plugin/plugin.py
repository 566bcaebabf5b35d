"""The plugin module named by the entry point: registers the backend lazily.

Keep this module light: it is imported by every tcf command (``tcf-plugins``, config
composition). The backend's code, and anything heavy it needs, is imported only when a
user selects it, through the ``factory`` string.
"""

from dataclasses import dataclass, field
from typing import List

from tcf.hookspecs import hookimpl


@dataclass
class IdealDepthConfig:
    """Parameters of the noise-free camera; ``name`` must equal the registered name."""

    name: str = "ideal_depth"
    width: int = 320  # pixels
    height: int = 240
    fov_deg: float = 60.0  # horizontal field of view (degrees)
    position: List[float] = field(default_factory=lambda: [0.9, 0.0, 0.8])  # camera centre in world (m)
    look_at: List[float] = field(default_factory=lambda: [0.5, 0.0, 0.0])  # point it looks at, world (m)


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add ``sensor/ideal_depth``."""
    registry.add(
        "sensor",
        "ideal_depth",
        factory="tcf_example_plugin.sensor:create",
        config=IdealDepthConfig,
        requires=["numpy"],
        description="noise-free pinhole depth camera (example third-party plugin)",
    )
