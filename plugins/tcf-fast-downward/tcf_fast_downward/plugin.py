"""Entry point of the ``tcf`` plugin group: registers the ``fast_downward`` planner backend.

Imports nothing heavy: the planner module (and the Fast Downward files) are used by the
factory ``tcf_fast_downward.planner:create`` only.
"""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_fast_downward.config import FastDownwardConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the lazy spec of ``planner/fast_downward`` to the tcf registry."""
    registry.add(
        "planner",
        "fast_downward",
        factory="tcf_fast_downward.planner:create",
        config=FastDownwardConfig,
        requires=["up_fast_downward"],
        description="Fast Downward driver in a subprocess on the thesis PDDL (default astar(blind()), optimal)",
    )
