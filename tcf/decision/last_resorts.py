"""What the loop tries when the strategy finds no feasible action: the last resorts, in order.

``loop.last_resorts`` lists them (``[shove, tipping]`` under ``rules=tcf``, none under
``rules=thesis``). :func:`decide_with_last_resorts` decides once; then, while the decision
has no feasible action, each last resort whose condition holds decides again with one rule
relaxed. The relaxations add up: a later one decides with the earlier ones still in effect,
and all are undone when the iteration's decision is made. The decisions they replace are
kept (the loop counts them and traces them under the resort's ``key``).

* ``shove`` (:class:`ShoveFallback`, trace key ``shove_fallback``): the cluster is
  deadlocked (no plan) and some pushes are blocked only by neighbours they would shove along:
  the gripper's approach meets them (``state.push_approach_step``), or the pushed object runs
  into them (Alg. 4's moved-object test): decide again with those shoves allowed (they move
  the cluster; the next picture may show it apart, Fig. 7.2). A shove that would leave a
  shoved neighbour near the table's edge is still rejected (the ``table_edge`` check).
* ``tipping`` (:class:`TippingFallback`, trace key ``tipping_fallback``): the ``tipping``
  pre-check (:mod:`tcf.decision.checks`) rejected pushes that may tip their object: decide
  again with it allowed (a toppled box may still be graspable; a merged stack loses its top box).

A new last resort is one :class:`LastResort` subclass in :data:`LAST_RESORTS` and its name in
``loop.last_resorts``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from typing import TYPE_CHECKING, ClassVar

from tcf.decision.checks import PhysicalChecks
from tcf.errors import ConfigError
from tcf.interfaces.strategy import FEASIBLE, NO_PLAN, REACHABILITY_TIMEOUT, Decision

if TYPE_CHECKING:
    from tcf.state.generator import StateResult

#: ``decide(state_result, subdir)``: one strategy decision, planner files under ``subdir`` ("" first).
Decide = Callable[["StateResult", str], Decision]


class LastResort(ABC):
    """One last resort: when it applies, and the relaxed problem it decides again on.

    ``name`` is its ``loop.last_resorts`` entry, ``key`` the trace record of the decision it
    supersedes, ``subdir`` the folder (under ``iter_NN/``) of its decision's planner files.
    """

    name: ClassVar[str]
    key: ClassVar[str]
    subdir: ClassVar[str]

    @abstractmethod
    def applies(self, decision: Decision, state: StateResult, checks: PhysicalChecks) -> bool:
        """Whether to decide again after ``decision`` (not feasible) on ``state`` with ``checks``."""

    @abstractmethod
    def relax(self, state: StateResult, checks: PhysicalChecks, stack: ExitStack) -> StateResult:
        """The state to decide again on; a relaxation of ``checks`` is entered on ``stack`` (undone with it)."""


class ShoveFallback(LastResort):
    """No plan, and some pushes are blocked only by neighbours they would shove along: allow those shoves."""

    name = "shove"
    key = "shove_fallback"
    subdir = "shoving_allowed"

    def applies(self, decision: Decision, state: StateResult, checks: PhysicalChecks) -> bool:
        return decision.status == NO_PLAN and bool(state.shove_facts())

    def relax(self, state: StateResult, checks: PhysicalChecks, stack: ExitStack) -> StateResult:
        return state.allowing_shoves()


class TippingFallback(LastResort):
    """The ``tipping`` pre-check rejected some push: allow pushes that may tip their object."""

    name = "tipping"
    key = "tipping_fallback"
    subdir = "tipping_allowed"

    def applies(self, decision: Decision, state: StateResult, checks: PhysicalChecks) -> bool:
        return checks.rejected["tipping"] > 0

    def relax(self, state: StateResult, checks: PhysicalChecks, stack: ExitStack) -> StateResult:
        stack.enter_context(checks.allowing("tipping"))
        return state


#: The known last resorts by name (the names of ``loop.last_resorts``).
LAST_RESORTS: dict[str, type[LastResort]] = {r.name: r for r in (ShoveFallback, TippingFallback)}


def build_last_resorts(names: Sequence[str]) -> list[LastResort]:
    """The last resorts called ``names`` (``loop.last_resorts``), in that order."""
    names = list(names)
    unknown = [n for n in names if n not in LAST_RESORTS]
    if unknown or len(set(names)) != len(names):
        raise ConfigError(f"loop.last_resorts={names}: "
                          + (f"unknown last resort(s) {unknown}" if unknown else "a last resort twice"),
                          f"list each of {sorted(LAST_RESORTS)} at most once, in the order to try them "
                          "(loop.last_resorts=[] for none)")
    return [LAST_RESORTS[n]() for n in names]


def decide_with_last_resorts(decide: Decide, state: StateResult, checks: PhysicalChecks,
                             last_resorts: Sequence[LastResort]) -> tuple[Decision, list[tuple[str, Decision]]]:
    """Decide on ``state``, then, while nothing is feasible, with each last resort that applies, in order.

    ``checks`` is the reachability checker the decisions use (its rejections and relaxations
    are the tipping resort's). Returns the final decision and the superseded ones as ``(key, decision)``.
    """
    superseded: list[tuple[str, Decision]] = []
    decision = decide(state, "")
    with ExitStack() as stack:
        for resort in last_resorts:
            if decision.status in (FEASIBLE, REACHABILITY_TIMEOUT):  # a check out of time: deciding again cannot help
                break
            if not resort.applies(decision, state, checks):
                continue
            superseded.append((resort.key, decision))
            state = resort.relax(state, checks, stack)
            decision = decide(state, resort.subdir)
    return decision, superseded
