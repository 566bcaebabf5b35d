"""Entry point ``actions`` of the ``tcf`` plugin group: the thesis's two action kinds and tcf's own."""

from __future__ import annotations

from tcf.actions.grasp import GraspKindConfig
from tcf.actions.grasp_turned import TurnedGraspKindConfig
from tcf.actions.push import PushKindConfig
from tcf.hookspecs import hookimpl


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add ``action/grasp``, ``action/push`` and ``action/grasp_turned``."""
    registry.add("action", "grasp", factory="tcf.actions.grasp:create", config=GraspKindConfig,
                 description="top grasp across the first principal axis, into the bin (Sec. 5.2, Alg. 3)")
    registry.add("action", "push", factory="tcf.actions.push:create", config=PushKindConfig,
                 description="closed-gripper push along dir1..dir4 until the grasp is free (Sec. 5.1, Alg. 4)")
    registry.add("action", "grasp_turned", factory="tcf.actions.grasp_turned:create", config=TurnedGraspKindConfig,
                 description="top grasp turned about the approach (90 deg, diagonals) where the object fits, into the bin")
