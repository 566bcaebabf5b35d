"""The typed error of state generation (a :class:`tcf.errors.TcfError`)."""

from __future__ import annotations

from tcf.errors import TcfError


class StateError(TcfError):
    """The object models cannot be turned into a symbolic state (labels, degenerate models, frames)."""
