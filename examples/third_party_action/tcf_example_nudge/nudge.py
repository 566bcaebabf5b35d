"""The ``nudge`` kind: a short closed-gripper push (``length``, default 1 cm) along dir1..dir4.

Symbolic (:data:`NUDGE_SCHEMA`): ``(nudge ?o ?d)`` at a constant cost (config ``cost``,
default 2; a grasp costs 1, a push ``(push-cost ?o ?d)`` >= 1). Blocked exactly as the push
is: by ``(block_push ?x ?o ?d)`` (Alg. 4: whatever blocks pushing o along d blocks nudging
it, the gripper takes the same pushing pose and path), by anything on o or o standing on
anything, and by its own ``(ik_unfeasible_nudge ?o ?d)`` (Sec. 3.5: the backtracking adds it
when the IK checker finds no solution for this nudge).

Effect: like the push's, every ``block_push`` and ``block_grasp`` fact with o in either
place is deleted. Why this and not less:

- the nudge moves o, so every blocking fact computed from o's old place (who blocks o's
  grasp and pushes, whom o blocks) is stale; tcf re-perceives and regenerates the state after
  every executed action (Sec. 3.6), so the effect only shapes the planner's lookahead;
- the domain is monotone (:mod:`tcf.domain`): an effect deletes facts and never adds one a
  precondition forbids, so a kind cannot say "o is still blocked after the move". The only
  alternatives are deleting o's facts (optimistic, as the push is: the push's length is the
  one that frees the grasp, the nudge's is not) or deleting nothing, and then no optimal plan
  ever contains a nudge (it would change no fact: a dead kind);
- with the push's effect, the planner chooses between a push and a nudge by cost alone: a
  nudge is a cheap small push, taken when the pushes are dear (their pushing pose is close to
  a neighbour, Sec. 3.4.3). When 1 cm did not free the grasp, the next iteration's state
  says so and the planner decides again (nudges repeat while they stay the cheapest).

Geometry and execution are the push kind's (:class:`tcf.actions.push.PushKind`, which this
kind subclasses): the pushing pose of ``ws.pushes`` (thin or wide, ``state.pushing_distance``
behind the object), :func:`tcf.state.poses.push_waypoints` with the nudge's length
(pre_push, pushing, midway, end, post_push; tool poses in ``world``, m), the grasp at the
predicted place (``length`` + ``state.predicted_overshoot`` along the push) for the IK
checker and the table-edge pre-check, the push's physical pre-checks (tipping, table edge),
its execution script and its judgement (``along``, ``expected``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

from tcf.actions.base import Action, KindOutput
from tcf.actions.push import PUSH_SCHEMA, PushAction, PushKind
from tcf.domain import ActionSchema, Predicate
from tcf.errors import ConfigError
from tcf.objects import DIRECTIONS
from tcf.registry import BuildContext

from tcf_example_nudge.plugin import NudgeKindConfig

if TYPE_CHECKING:
    from tcf.state.predicates import Workspace

# The push's own predicate object: the domain merges predicates declared by several kinds only
# when they are equal (name, argument types and doc), and declaring it here too lets a run
# choose the nudge without the push (actions=[grasp,nudge]).
BLOCK_PUSH: Predicate = next(p for p in PUSH_SCHEMA.predicates if p.name == "block_push")

NUDGE_SCHEMA = ActionSchema.make(
    "nudge", "?o - obj ?d - direction",
    forbidden=["(block_push ?x ?o ?d)", "(on ?x ?o)", "(on ?o ?x)"],
    deletes=["(block_push ?o ?x ?e)", "(block_push ?x ?o ?e)", "(block_grasp ?o ?x)", "(block_grasp ?x ?o)"],
    unreachable="ik_unfeasible_nudge",
    cost=NudgeKindConfig.cost,
    predicates=(
        BLOCK_PUSH,
        Predicate("ik_unfeasible_nudge", ("obj", "direction"), "no IK solution for nudging the object along d"),
    ),
    doc="push the object a short way (1 cm) along one of its principal directions",
)


@dataclass
class NudgeAction(PushAction):
    """Nudge ``obj`` along ``direction`` by ``length`` (m): a :class:`PushAction` planned as ``(nudge o d)``.

    Waypoints (tool in ``world``): pre_push, pushing, midway, end, post_push, as a push's;
    ``predicted_grasp``: the grasp at the object's predicted place.
    """

    def __post_init__(self) -> None:
        super().__post_init__()
        self.kind = NUDGE_SCHEMA.name


class NudgeKind(PushKind):
    """Short pushes along dir1..dir4, blocked as pushes are, at a constant cost."""

    schema = NUDGE_SCHEMA

    def __init__(self, length: float = NudgeKindConfig.length, cost: int = NudgeKindConfig.cost) -> None:
        """``length``: how far each nudge moves the object (m); ``cost``: its symbolic cost (int >= 1)."""
        self.length = float(length)
        if cost != NUDGE_SCHEMA.cost:  # this instance's schema: same action, its own cost
            self.schema = dataclasses.replace(NUDGE_SCHEMA, cost=int(cost))  # type: ignore[misc]

    def generate(self, ws: Workspace) -> KindOutput:
        """The push's ``block_push`` facts (Alg. 4) and one nudge per object and direction.

        ``info``: ``length`` (m). ``queries``: the collision queries this kind made (Alg. 4 is
        evaluated again when the push kind runs too: kinds share no results).
        """
        from tcf.state.poses import push_action
        from tcf.state.predicates import block_push

        before = ws.queries.get("block_push", 0)
        facts, _ = block_push(ws)
        queries = ws.queries.get("block_push", 0) - before
        actions: dict[tuple[str, ...], Action] = {}
        for i, (name, obj) in enumerate(zip(ws.names, ws.objects)):
            for d in DIRECTIONS:
                push = push_action(obj, ws.pushes[(i, d)], self.length, int(self.schema.cost or 1), ws.grasps[i],
                                   ws.table, ws.cfg)
                actions[(name, d)] = NudgeAction(push.obj, push.waypoints, direction=d, length=push.length,
                                                 cost=push.cost, predicted_grasp=push.predicted_grasp)
        return KindOutput(facts=facts, actions=actions, info={"length": self.length}, queries=queries)


def create(cfg: NudgeKindConfig, ctx: BuildContext | None = None) -> NudgeKind:
    """Factory of ``action/nudge``; a :class:`ConfigError` names the bad key."""
    if not 0.0 < cfg.length <= 0.1:
        raise ConfigError(f"action_params.nudge.length is {cfg.length} m; a nudge moves the object 0..10 cm",
                          "give e.g. +action_params.nudge.length=0.01 (metres), or use the push for longer moves")
    if isinstance(cfg.cost, bool) or not isinstance(cfg.cost, int) or cfg.cost < 1:
        raise ConfigError(f"action_params.nudge.cost is {cfg.cost!r}; the symbolic cost is a positive integer",
                          "give e.g. +action_params.nudge.cost=2")
    return NudgeKind(cfg.length, cfg.cost)
