"""Entry point of the ``tcf`` plugin group: registers the ``native`` planner backend."""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_native_planner.config import NativeConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy spec of ``planner/native`` to the tcf registry."""
    registry.add(
        "planner",
        "native",
        factory="tcf_native_planner.planner:create",
        config=NativeConfig,
        requires=[],
        description="in-process A* over bitset states with an admissible, consistent heuristic (optimal)",
    )
