"""Entry point of the ``tcf`` plugin group: registers the ``coal`` collision checker.

Imports nothing heavy: coal is imported by the factory ``tcf_coal.checker:create``.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_coal.config import CoalConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy spec of ``collision/coal`` to the tcf registry."""
    registry.add(
        "collision",
        "coal",
        factory="tcf_coal.checker:create",
        config=CoalConfig,
        requires=["coal"],
        description="coal 3 (hpp-fcl's successor): convex-hull collision and signed distance (GJK/EPA)",
    )
