"""State generation: object models in, symbolic state and action geometry out (thesis Sec. 4.4).

:func:`generate_state` computes ``on`` (Eq. 4.4.1), ``block_grasp`` (Alg. 3), ``block_push``
with push lengths (Alg. 4) and push costs (Sec. 3.4.3), and the grasp / push actions with
their waypoints (Ch. 5). It knows no engine: collisions go through the
:class:`~tcf.interfaces.collision.CollisionChecker` it is given. Frames: ``world``; units SI.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from tcf.actions import GraspAction, PushAction
from tcf.interfaces.collision import CollisionChecker
from tcf.objects import DIRECTIONS, ObjectModel
from tcf.plane import Plane
from tcf.state.config import StateConfig
from tcf.state.errors import StateError
from tcf.state.poses import grasp_waypoints, push_action
from tcf.state.predicates import OnResult, PushResult, block_grasp, block_push, build_workspace, on_relations
from tcf.symbolic import SymbolicState


@dataclass
class StateResult:
    """The symbolic state of one iteration and the geometry behind it.

    Attributes:
        state: objects, facts (``on``, ``block_grasp``, ``block_push``) and push costs.
        grasps: object -> its grasp action (waypoints post_grasp, approach, grasp).
        pushes: (object, direction) -> push action (waypoints pre_push .. post_push, length,
            cost, predicted grasp at the final place).
        push_lengths: (object, direction) -> length (m), a multiple of ``push_step``.
        push_costs: (object, direction) -> cost (int >= 1).
        timings: seconds per family: ``setup`` (shapes, poses, broad phase), ``on``,
            ``block_grasp``, ``block_push``, ``actions``, ``total``.
        narrow_phase_queries: collision-checker calls (collide / distance), all families.
        queries: the same per family.
        on: the ``on`` computation's counts, areas and densities.
        push_results: (object, direction) -> the Alg. 4 result (blockers, d_min, exhausted).
        exhausted: pushes along which the object never became graspable within ``max_push_length``.
    """

    state: SymbolicState
    grasps: dict[str, GraspAction]
    pushes: dict[tuple[str, str], PushAction]
    push_lengths: dict[tuple[str, str], float]
    push_costs: dict[tuple[str, str], int]
    timings: dict[str, float]
    narrow_phase_queries: int
    queries: dict[str, int] = field(default_factory=dict)
    on: OnResult | None = None
    push_results: dict[tuple[str, str], PushResult] = field(default_factory=dict)
    exhausted: set[tuple[str, str]] = field(default_factory=set)

    def to_dict(self) -> dict:
        """JSON-friendly summary for traces: the state file form plus lengths (m), timings (s), queries."""
        out = self.state.to_dict()
        out["push_lengths"] = {f"{o} {d}": float(v) for (o, d), v in sorted(self.push_lengths.items())}
        out["exhausted"] = sorted(f"{o} {d}" for o, d in self.exhausted)
        out["timings"] = {k: float(v) for k, v in self.timings.items()}
        out["narrow_phase_queries"] = int(self.narrow_phase_queries)
        return out

    def shove_facts(self) -> set[tuple[str, ...]]:
        """The ``block_push`` facts only the approach test set (the push would shove that blocker along)."""
        names = self.state.objects
        return {("block_push", names[b], o, d) for (o, d), r in self.push_results.items() for b in r.shoved}

    def allowing_shoves(self) -> StateResult:
        """This result with the :meth:`shove_facts` taken out: Alg. 4's state (pushing pose only)."""
        state = self.state
        relaxed = SymbolicState(list(state.objects), state.facts - self.shove_facts(), dict(state.push_costs),
                                None if state.goal is None else list(state.goal))
        return replace(self, state=relaxed)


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
    if objects and np.median(table.signed_distance(np.array([o.centroid for o in objects]))) < 0.0:
        raise StateError(
            "the table plane's normal points down (the objects are below it)",
            "pass the table with its normal pointing up (Plane.flipped())",
        )


def generate_state(
    objects: list[ObjectModel],
    table: Plane,
    checker: CollisionChecker | Any,  # any object with convex / collide / distance
    cfg: StateConfig | None = None,
) -> StateResult:
    """Compute the symbolic state and the candidate actions of ``objects`` on ``table``.

    Args:
        objects: world-frame object models (labels unique, ``o0..oN``).
        table: the table plane in ``world``, normal pointing up.
        checker: a collision backend (``convex``, ``collide``, ``distance``).
        cfg: thresholds, steps and gripper (thesis defaults when None).

    Raises:
        StateError: duplicate labels, a degenerate object model, frames that differ, or a
            table normal pointing down.
    """
    cfg = cfg or StateConfig()
    t_start = time.perf_counter()
    _check_inputs(objects, table)
    timings: dict[str, float] = {}

    t0 = time.perf_counter()
    on = on_relations(objects, table, cfg)
    timings["on"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    ws = build_workspace(objects, table, checker, cfg, on.supports)
    timings["setup"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    grasp_facts = block_grasp(ws)
    timings["block_grasp"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    push_facts, results = block_push(ws)
    timings["block_push"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    grasps = {
        name: GraspAction(name, grasp_waypoints(ws.grasps[i], table, cfg)) for i, name in enumerate(ws.names)
    }
    pushes: dict[tuple[str, str], PushAction] = {}
    for i, (name, obj) in enumerate(zip(ws.names, objects)):
        for d in DIRECTIONS:
            res = results[(name, d)]
            pushes[(name, d)] = push_action(obj, ws.pushes[(i, d)], res.length, res.cost, ws.grasps[i], table, cfg)
    timings["actions"] = time.perf_counter() - t0

    costs = {key: r.cost for key, r in results.items()}
    state = SymbolicState(objects=list(ws.names), facts=on.facts | grasp_facts | push_facts, push_costs=dict(costs))
    timings["total"] = time.perf_counter() - t_start
    queries = dict(ws.queries)
    return StateResult(
        state=state,
        grasps=grasps,
        pushes=pushes,
        push_lengths={key: r.length for key, r in results.items()},
        push_costs=costs,
        timings=timings,
        narrow_phase_queries=sum(queries.values()),
        queries=queries,
        on=on,
        push_results=results,
        exhausted={key for key, r in results.items() if r.exhausted},
    )
