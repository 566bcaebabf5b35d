"""Entry point ``actions`` of the ``tcf`` plugin group: registers the thesis's two action kinds."""

from __future__ import annotations

from tcf.actions.grasp import GraspKindConfig
from tcf.actions.push import PushKindConfig
from tcf.hookspecs import hookimpl


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add ``action/grasp`` and ``action/push``."""
    registry.add("action", "grasp", factory="tcf.actions.grasp:create", config=GraspKindConfig,
                 description="top grasp across the first principal axis, into the bin (Sec. 5.2, Alg. 3)")
    registry.add("action", "push", factory="tcf.actions.push:create", config=PushKindConfig,
                 description="closed-gripper push along dir1..dir4 until the grasp is free (Sec. 5.1, Alg. 4)")
