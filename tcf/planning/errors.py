"""Typed errors of planning; all are :class:`tcf.errors.TcfError` (message + fix)."""

from __future__ import annotations

from tcf.errors import InputFileError, TcfError


class PlanningError(TcfError):
    """Base of the planning errors."""


class StateError(PlanningError):
    """A symbolic state is invalid: unknown object or predicate, wrong arity, bad cost, bad goal."""


class StateFileError(InputFileError, StateError):
    """A ``tcf-plan`` state file is missing, not JSON, or holds an invalid state (names the file and key)."""


class PlanParseError(PlanningError):
    """A planner's plan text cannot be mapped back to ``(grasp o)`` / ``(push o d)`` actions."""


class InvalidPlanError(PlanningError):
    """A plan is not executable from its state (or does not reach the goal) under the domain's semantics."""


class PlannerFailedError(PlanningError):
    """The planner crashed or was misconfigured (status ``error``): the message keeps its output's gist."""

    exit_code = 1
