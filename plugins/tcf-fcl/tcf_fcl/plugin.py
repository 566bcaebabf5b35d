"""Entry point of the ``tcf`` plugin group: registers the ``fcl`` collision checker.

Imports nothing heavy: python-fcl is imported by the factory ``tcf_fcl.checker:create``.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_fcl.config import FclConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy spec of ``collision/fcl`` to the tcf registry."""
    registry.add(
        "collision",
        "fcl",
        factory="tcf_fcl.checker:create",
        config=FclConfig,
        requires=["fcl"],
        description="python-fcl (FCL 0.7): convex-hull collision and distance (libccd GJK; 0.0 inside)",
    )
