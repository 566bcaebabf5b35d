"""The plugin module named by the entry point: registers ``action/nudge`` lazily.

Keep this module light: every tcf command imports it (``tcf-plugins``, config composition).
The kind's code is imported only when a run lists it (``actions=[grasp,push,nudge]``),
through the ``factory`` string.
"""

from __future__ import annotations

from dataclasses import dataclass

from tcf.hookspecs import hookimpl


@dataclass
class NudgeKindConfig:
    """The ``nudge`` kind's parameters; ``name`` must equal the registered name.

    Set them per run with ``+action_params.nudge.length=0.02 +action_params.nudge.cost=1``.
    The pushing geometry (pushing distance, palm clearance, thin/wide pose, lift height) is
    the push's, from ``state.*``.
    """

    name: str = "nudge"
    length: float = 0.01  # how far the object is pushed (m, along the direction, on the table plane)
    cost: int = 2  # the symbolic cost of every nudge (a positive integer; a grasp costs 1)


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add ``action/nudge``."""
    registry.add(
        "action",
        "nudge",
        factory="tcf_example_nudge.nudge:create",
        config=NudgeKindConfig,
        description="a short closed-gripper push (length m, default 1 cm) along dir1..dir4 (example third-party kind)",
    )
