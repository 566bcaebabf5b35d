"""The action kinds of a run: built from their names (``actions: [grasp, push]``) through the registry."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from tcf.actions.base import ActionKind
from tcf.domain import Domain
from tcf.errors import ConfigError

THESIS_KINDS = ("grasp", "push")


class ActionKinds:
    """The chosen kinds in order, by name, and the domain their schemas make."""

    def __init__(self, kinds: Sequence[ActionKind]) -> None:
        self.kinds = tuple(kinds)
        self.by_name = {k.name: k for k in self.kinds}
        self.domain = Domain(tuple(k.schema for k in self.kinds))

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self.kinds)

    def __len__(self) -> int:
        return len(self.kinds)

    @property
    def names(self) -> tuple[str, ...]:
        """The kinds' names in order."""
        return tuple(self.by_name)

    def of(self, action: Any) -> ActionKind:
        """The kind of ``action`` (an :class:`tcf.actions.Action` or its name)."""
        name = action if isinstance(action, str) else action.kind
        try:
            return self.by_name[name]
        except KeyError:
            raise ConfigError(f"action kind {name!r} is not among this run's kinds {list(self.names)}",
                              f"add it to the config's list: actions=[{','.join([*self.names, name])}]") from None


def build_kinds(names: Iterable[str] | None = None, registry: Any = None, ctx: Any = None,
                params: Any = None) -> ActionKinds:
    """The kinds called ``names`` (the thesis's grasp and push when None), built by the registry.

    ``params``: optional mapping name -> that kind's config overrides.
    """
    from tcf.registry import get_registry

    names = list(THESIS_KINDS if names is None else names)
    if not names:
        raise ConfigError("no action kinds chosen (actions=[])", "choose some, e.g. actions=[grasp,push]")
    if len(set(names)) != len(names):
        raise ConfigError(f"an action kind is listed twice: actions={names}", "list each kind once")
    registry = registry or get_registry()
    kinds = []
    for name in names:
        cfg = dict((params or {}).get(name, {}) or {})
        cfg["name"] = name
        kinds.append(registry.create("action", cfg, ctx))
    return ActionKinds(kinds)


_THESIS: ActionKinds | None = None


def thesis_kinds() -> ActionKinds:
    """The built-in grasp and push kinds, without the registry (the default of every API)."""
    global _THESIS
    if _THESIS is None:
        from tcf.actions.grasp import GraspKind
        from tcf.actions.push import PushKind

        _THESIS = ActionKinds([GraspKind(), PushKind()])
    return _THESIS
