"""The ``push`` kind (thesis Sec. 3.4, 4.4 Alg. 4, 5.1): a closed-gripper push along a principal direction.

Symbolic: ``(push ?o ?d)`` at cost ``(push-cost ?o ?d)`` (Sec. 3.4.3, from the pushing
pose's clearance). Blocked by ``(block_push ?x ?o ?d)`` (Alg. 4: x is hit by the pushed
object or the gripper; in a deadlock the ``shove`` last resort allows the pushes whose only
blockers would be shoved along), by anything on o or o standing on anything, and by
``(ik_unfeasible_dir ?o ?d)``. Effect: every ``block_push`` and ``block_grasp`` fact with o
in either place is gone (o is moved clear). Geometry: pre-push (30 cm above), pushing pose
(5 cm behind the object), midway, end, post-push; the push length is the shortest multiple
of ``state.push_step`` that frees the grasp (Alg. 4), and the grasp at the predicted final
place is checked for reach too. Execution: close, down to the pushing pose, push, up, home.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from tcf.actions.base import Action, ActionKind, KindOutput
from tcf.domain import ActionSchema, Predicate
from tcf.errors import RobotError
from tcf.objects import DIRECTIONS
from tcf.pose import Pose
from tcf.registry import BuildContext

if TYPE_CHECKING:
    from tcf.execution import Executor, Outcome
    from tcf.interfaces.reachability import ReachabilityResult
    from tcf.state.predicates import Workspace

PUSH_SCHEMA = ActionSchema.make(
    "push", "?o - obj ?d - direction",
    forbidden=["(block_push ?x ?o ?d)", "(on ?x ?o)", "(on ?o ?x)"],
    deletes=["(block_push ?o ?x ?e)", "(block_push ?x ?o ?e)", "(block_grasp ?o ?x)", "(block_grasp ?x ?o)"],
    unreachable="ik_unfeasible_dir",
    cost=None,
    cost_function="push-cost",
    predicates=(
        Predicate("block_push", ("obj", "obj", "direction"), "(block_push a b d): a prevents pushing b along d (Alg. 4)"),
        Predicate("ik_unfeasible_dir", ("obj", "direction"), "no IK solution for pushing the object along d"),
    ),
    doc="push the object along one of its principal directions until its grasp is free",
    clears=True,
)


@dataclass
class PushAction(Action):
    """Push ``obj`` along ``direction`` by ``length`` (m) at symbolic ``cost``.

    Waypoints: pre-push (30 cm above), pushing pose (closed gripper 5 cm behind the object),
    midway, end, post-push (30 cm above the end). ``predicted_grasp``: the grasp's waypoints
    (post-grasp, approach, grasp) at the object's predicted final place (checked for reach, Sec. 3.5).
    """

    direction: str = "dir1"
    length: float = 0.0
    cost: int = 1
    predicted_grasp: list[tuple[str, Pose]] = field(default_factory=list)
    # (object, its predicted centroid, m, world) for every neighbour the push would shove along
    # (blocked unless the shove last resort allows it; the table-edge check tests these places too).
    shoved: list[tuple[str, np.ndarray]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.kind = "push"
        self.args = (self.direction,)
        self.predicted = self.predicted_grasp

    def unit_vector(self) -> np.ndarray:
        """The push's direction in ``world`` (unit (3,)): from the pushing pose to the end pose."""
        poses = dict(self.waypoints)
        d = np.asarray(poses["end"].translation, float) - np.asarray(poses["pushing"].translation, float)
        return d / max(float(np.linalg.norm(d)), 1e-9)


@dataclass
class PushKindConfig:
    """The ``push`` kind: its geometry is set by ``state.*`` (push step, pushing distance, costs)."""

    name: str = "push"


class PushKind(ActionKind):
    """Thesis pushes: Alg. 4's ``block_push`` facts, lengths and costs along dir1..dir4."""

    schema = PUSH_SCHEMA

    def generate(self, ws: Workspace) -> KindOutput:
        """``block_push`` facts, one push per object and direction (length, cost, predicted grasp).

        ``info``: ``results`` ((object, direction) -> Alg. 4's :class:`PushResult`).
        """
        from tcf.state.poses import push_actions
        from tcf.state.predicates import block_push

        facts, results = block_push(ws)
        keys = [(i, name, d) for i, name in enumerate(ws.names) for d in DIRECTIONS]
        res = [results[(name, d)] for _, name, d in keys]
        made = push_actions([ws.objects[i] for i, _, _ in keys], [ws.pushes[(i, d)] for i, _, d in keys],
                            [r.length for r in res], [r.cost for r in res], [ws.grasps[i] for i, _, _ in keys],
                            ws.table, ws.cfg)
        actions: dict[tuple[str, ...], Action] = {}
        for (i, name, d), push, r in zip(keys, made, res):
            vec = ws.pushes[(i, d)].vector
            push.shoved = [(ws.names[b], np.asarray(ws.objects[b].centroid, float) + dist * vec)
                           for b, dist in r.shoves().items()]
            actions[(name, d)] = push
        return KindOutput(facts=facts, actions=actions, costs={key: r.cost for key, r in results.items()},
                          info={"results": results}, queries=ws.queries.get("block_push", 0))

    def checks(self) -> tuple[str, ...]:
        """Tipping the object over; leaving it near the table's edge; the predictor's look-ahead."""
        return ("tipping", "table_edge", "prediction")

    def execute(self, executor: Executor, action: Action, reach: ReachabilityResult,
                segments: list[dict[str, Any]], target: str | None) -> dict[str, Any]:
        """Closed gripper: pre_push, down to the pushing pose, push through midway to end, up, home.

        Injected push faults (``target``'s final pose, a brushed neighbour) act once the
        gripper is up at ``post_push``, clear of the objects.
        """
        from tcf.faults import after_push
        from tcf.sanity import check_world

        assert isinstance(action, PushAction)
        p, robot = executor.params, executor.robot
        path, q = executor.by_label(reach)
        for need in ("pre_push", "pushing", "midway", "end", "post_push"):
            if need not in q:
                raise RobotError(f"cannot execute {action.pddl}: the reachability result has no {need!r} solution")
        robot.set_gripper(0.0)
        executor.move("to_pre_push", path + [q["pre_push"]], p.joint_speed, segments)
        executor.move("to_pushing", [q["pushing"]], p.contact_joint_speed, segments)
        executor.move("push", [q["midway"], q["end"]], p.contact_joint_speed, segments)
        executor.move("to_post_push", [q["post_push"]], p.contact_joint_speed, segments)
        if executor.faults is not None:
            after_push(robot, executor.faults, target, action.unit_vector())
            if executor.workspace is not None:
                check_world(robot, executor.workspace, f"after the injected push faults of {action.pddl}")
        executor.move("home", [np.asarray(robot.arm.home, float)], p.joint_speed, segments)
        robot.set_gripper(executor.opening)
        return {}

    def judge(self, action: Action, outcome: Outcome, moved: np.ndarray, place: str) -> None:
        """``moved`` / ``not_moved`` / ``lost``, with ``along`` (m moved along the push) and ``expected``."""
        assert isinstance(action, PushAction)
        outcome.along = round(float(moved @ action.unit_vector()), 4)
        outcome.expected = round(float(action.length), 4)
        super().judge(action, outcome, moved, place)


def create(cfg: PushKindConfig, ctx: BuildContext | None = None) -> PushKind:
    """Factory of ``action/push``."""
    return PushKind()
