"""Entry point of the ``tcf`` plugin group: registers the ``sapien`` robot backend.

Imports nothing heavy: SAPIEN is imported by the factory ``tcf_sapien.backend:create``.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_sapien.config import SapienConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy spec of ``robot/sapien`` to the tcf registry."""
    registry.add(
        "robot",
        "sapien",
        factory="tcf_sapien.backend:create",
        config=SapienConfig,
        requires=["sapien", "pybullet_data"],
        description="Franka Panda + parallel gripper in SAPIEN 3 (PhysX CPU, friction grasps, Vulkan camera)",
    )
