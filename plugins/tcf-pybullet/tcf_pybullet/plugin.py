"""Entry point of the ``tcf`` plugin group: registers the ``pybullet`` robot backend and the physics predictor.

Imports nothing heavy: PyBullet is imported by the factory ``tcf_pybullet.backend:create``.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_pybullet.config import PhysicsPredictorConfig, PybulletConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy specs of ``robot/pybullet`` and ``predictor/physics`` to the tcf registry."""
    registry.add(
        "robot",
        "pybullet",
        factory="tcf_pybullet.backend:create",
        config=PybulletConfig,
        requires=["pybullet", "pybullet_data"],
        description="Franka Panda + parallel gripper in PyBullet (DIRECT, friction grasps, TinyRenderer camera)",
    )
    registry.add(
        "predictor",
        "physics",
        factory="tcf_pybullet.predictor:create",
        config=PhysicsPredictorConfig,
        requires=["pybullet"],
        description="look-ahead: the first push simulated in a private PyBullet world of the perceived models",
    )
