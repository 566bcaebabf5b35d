"""Entry point of the ``tcf`` plugin group: registers the reachability backends ``ik`` and ``ompl``.

Imports nothing heavy: pinocchio, coal and OMPL are imported by the factory modules.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_reachability.config import IkConfig, OmplConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy specs of ``reachability/ik`` and ``reachability/ompl`` to the tcf registry."""
    registry.add(
        "reachability",
        "ik",
        factory="tcf_reachability.ik:create",
        config=IkConfig,
        requires=["pinocchio"],
        description="damped least-squares IK of every waypoint (pinocchio, the robot backend's URDF)",
    )
    registry.add(
        "reachability",
        "ompl",
        factory="tcf_reachability.motion:create",
        config=OmplConfig,
        requires=["pinocchio", "ompl"],
        description="IK goals + collision-free joint-space path to the first waypoint (OMPL RRTConnect, coal)",
    )
