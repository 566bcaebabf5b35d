"""Action kinds: each kind owns its schema, predicates, geometry, checks, execution and judgement.

The built-in kinds are the thesis's :mod:`tcf.actions.grasp` and :mod:`tcf.actions.push`;
plugins add more (kind ``action``). A run uses the kinds listed in ``actions``
(:func:`tcf.actions.kinds.build_kinds`). See :mod:`tcf.actions.base`.
"""

from tcf.actions.base import Action, ActionKind, KindOutput
from tcf.actions.grasp import GraspAction
from tcf.actions.push import PushAction

__all__ = ["Action", "ActionKind", "GraspAction", "KindOutput", "PushAction"]
