"""State generation: object models in, symbolic state and action geometry out (thesis Sec. 4.4).

:func:`generate_state` computes ``on`` (Eq. 4.4.1), ``block_grasp`` (Alg. 3), ``block_push``
with push lengths (Alg. 4) and push costs (Sec. 3.4.3), and the grasp / push actions with
their waypoints (Ch. 5). It knows no engine: collisions go through the
:class:`~tcf.interfaces.collision.CollisionChecker` it is given. Frames: ``world``; units SI.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable

import numpy as np

from tcf.actions import Action, KindOutput
from tcf.actions.kinds import ActionKinds, thesis_kinds
from tcf.interfaces.collision import CollisionChecker
from tcf.objects import ObjectModel
from tcf.plane import Plane
from tcf.state.config import StateConfig
from tcf.state.errors import StateError
from tcf.state.predicates import OnResult, PushResult, build_workspace, on_relations
from tcf.stats import median
from tcf.symbolic import SymbolicState


@dataclass
class StateResult:
    """The symbolic state of one iteration and the geometry behind it.

    Attributes:
        state: objects, facts (``on`` and every kind's blocking facts), costs and the domain.
        actions: plan text (``(push o0 dir1)``) -> the geometric action (waypoints in ``world``).
        outputs: kind name -> what that kind generated (:class:`tcf.actions.KindOutput`).
        timings: seconds per family: ``setup`` (shapes, poses, broad phase), ``on``, one per
            kind's blocking predicate (``block_grasp``, ``block_push``, ...), ``total``.
        narrow_phase_queries: collision-checker calls (collide / distance), all families.
        queries: the same per family.
        on: the ``on`` computation's counts, areas and densities.

    The built-in kinds' results are read through ``grasps``, ``pushes``, ``push_lengths``,
    ``push_costs``, ``push_results`` and ``exhausted`` (empty when the kind is not chosen).
    """

    state: SymbolicState
    actions: dict[str, Action]
    outputs: dict[str, KindOutput] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)
    narrow_phase_queries: int = 0
    queries: dict[str, int] = field(default_factory=dict)
    on: OnResult | None = None

    def of_kind(self, kind: str) -> dict[tuple[str, ...], Action]:
        """Ground arguments (object first) -> action, for one kind."""
        out = self.outputs.get(kind)
        return dict(out.actions) if out is not None else {}

    @property
    def grasps(self) -> dict[str, Action]:
        """object -> its grasp action (waypoints post_grasp, approach, grasp)."""
        return {args[0]: a for args, a in self.of_kind("grasp").items()}

    @property
    def pushes(self) -> dict[tuple[str, str], Action]:
        """(object, direction) -> push action (waypoints pre_push .. post_push, length, cost, predicted grasp)."""
        return self.of_kind("push")  # type: ignore[return-value]

    @property
    def push_results(self) -> dict[tuple[str, str], PushResult]:
        """(object, direction) -> the Alg. 4 result (blockers, d_min, exhausted, shoved)."""
        out = self.outputs.get("push")
        return dict(out.info.get("results", {})) if out is not None else {}

    @property
    def push_lengths(self) -> dict[tuple[str, str], float]:
        """(object, direction) -> length (m), a multiple of ``push_step``."""
        return {key: float(a.length) for key, a in self.pushes.items()}  # type: ignore[attr-defined]

    @property
    def push_costs(self) -> dict[tuple[str, str], int]:
        """(object, direction) -> cost (int >= 1)."""
        return dict(self.state.push_costs)

    @property
    def exhausted(self) -> set[tuple[str, str]]:
        """Pushes along which the object never became graspable within ``max_push_length``."""
        return {key for key, r in self.push_results.items() if r.exhausted}

    def to_dict(self) -> dict:
        """JSON-friendly summary for traces: the state file form plus lengths (m), timings (s), queries."""
        out = self.state.to_dict()
        out["push_lengths"] = {f"{o} {d}": float(v) for (o, d), v in sorted(self.push_lengths.items())}
        out["exhausted"] = sorted(f"{o} {d}" for o, d in self.exhausted)
        out["timings"] = {k: float(v) for k, v in self.timings.items()}
        out["narrow_phase_queries"] = int(self.narrow_phase_queries)
        return out

    def shove_facts(self) -> set[tuple[str, ...]]:
        """The ``block_push`` facts of blockers the push would shove along: found by the gripper's
        approach to the object, or the object runs into them (and nothing else of the push hits them)."""
        names = self.state.objects
        return {("block_push", names[b], o, d) for (o, d), r in self.push_results.items() for b in r.shoves()}

    def allowing_shoves(self) -> StateResult:
        """This result with the :meth:`shove_facts` taken out: pushes that shove their blockers along allowed."""
        return replace(self, state=self.state.copy(facts=self.state.facts - self.shove_facts()))


def _check_inputs(objects: list[ObjectModel], table: Plane) -> None:
    names = [o.name for o in objects]
    if len(set(names)) != len(names):
        raise StateError(f"object names are not unique: {names}", "label the objects o0..oN afresh (DESIGN.md)")
    for o in objects:
        if len(o.hull_vertices) < 4:
            raise StateError(
                f"object {o.name} has {len(o.hull_vertices)} hull vertices; a convex collision model needs 4+",
                "drop segments this small before state generation",
            )
        if o.frame != table.frame:
            raise StateError(
                f"object {o.name} is in frame {o.frame!r}, the table in {table.frame!r}",
                "give the state generator object models and the table plane in one frame (world)",
            )
    if objects and median(table.signed_distance(np.array([o.centroid for o in objects]))) < 0.0:
        raise StateError(
            "the table plane's normal points down (the objects are below it)",
            "pass the table with its normal pointing up (Plane.flipped())",
        )


def generate_state(
    objects: list[ObjectModel],
    table: Plane,
    checker: CollisionChecker,
    cfg: StateConfig | None = None,
    kinds: ActionKinds | None = None,
    clock: Callable[[], float] = time.perf_counter,
) -> StateResult:
    """Compute the symbolic state and the candidate actions of ``objects`` on ``table``.

    Args:
        objects: world-frame object models (labels unique, ``o0..oN``).
        table: the table plane in ``world``, normal pointing up.
        checker: a collision backend (``convex``, ``collide``, ``distance``).
        cfg: thresholds, steps and gripper (thesis defaults when None).
        kinds: the action kinds to generate (the thesis's grasp and push when None); each
            adds its blocking facts, ground actions and costs (:meth:`tcf.actions.ActionKind.generate`).
        clock: what ``timings`` are read from (seconds): wall-clock by default; a benchmark on a
            loaded machine passes ``time.thread_time`` (this thread's CPU time).

    Raises:
        StateError: duplicate labels, a degenerate object model, frames that differ, or a
            table normal pointing down.
    """
    cfg = cfg or StateConfig()
    kinds = kinds or thesis_kinds()
    t_start = clock()
    _check_inputs(objects, table)
    timings: dict[str, float] = {}

    t0 = clock()
    on = on_relations(objects, table, cfg)
    timings["on"] = clock() - t0

    t0 = clock()
    ws = build_workspace(objects, table, checker, cfg, on.supports)
    timings["setup"] = clock() - t0

    facts = set(on.facts)
    outputs: dict[str, KindOutput] = {}
    actions: dict[str, Action] = {}
    push_costs: dict[tuple[str, str], int] = {}
    costs: dict[tuple[str, ...], int] = {}
    for kind in kinds:
        t0 = clock()
        out = kind.generate(ws)
        blocking = [p.name for p in kind.schema.predicates if p.name != kind.schema.unreachable]
        family = blocking[0] if blocking else kind.name  # kinds sharing a predicate add up
        timings[family] = timings.get(family, 0.0) + clock() - t0
        outputs[kind.name] = out
        facts |= out.facts
        actions.update({a.pddl: a for a in out.actions.values()})
        if kind.name == "push":  # the thesis's push costs keep their table (SymbolicState.cost_of)
            push_costs = {key: int(c) for key, c in out.costs.items()}  # type: ignore[misc]
        else:
            costs.update({(kind.name, *key): int(c) for key, c in out.costs.items()})

    state = SymbolicState(objects=list(ws.names), facts=facts, push_costs=push_costs, costs=costs,
                          domain=None if kinds is thesis_kinds() else kinds.domain)
    timings["total"] = clock() - t_start
    queries = dict(ws.queries)
    return StateResult(
        state=state,
        actions=actions,
        outputs=outputs,
        timings=timings,
        narrow_phase_queries=sum(queries.values()),
        queries=queries,
        on=on,
    )
