"""The ``grasp`` kind (thesis Sec. 3.4, 4.4 Alg. 3, 5.2): a top grasp across the first principal axis.

Symbolic: ``(grasp ?o)``, cost 1. Blocked by ``(on ?x ?o)`` (something stands on o) and
``(block_grasp ?x ?o)`` (x is in the open gripper's way, Alg. 3), and by
``(ik_unfeasible_grasp ?o)``. Effect: ``(removed ?o)``, and o's facts about others
(``on``, ``block_grasp``, ``block_push`` with o first) are gone. Geometry: post-grasp (30 cm
above), approach (10 cm back along the approach axis), grasp (:mod:`tcf.state.poses`).
Execution: open, approach, close, lift, carry to the bin, lower over the pile's lowest spot
(:meth:`tcf.execution.Executor.release_configurations`), release, raise, home.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from tcf.actions.base import Action, ActionKind, KindOutput
from tcf.domain import ActionSchema, Predicate
from tcf.errors import RobotError
from tcf.registry import BuildContext

if TYPE_CHECKING:
    from tcf.execution import Executor, Outcome
    from tcf.interfaces.reachability import ReachabilityResult
    from tcf.state.predicates import Workspace

GRASP_SCHEMA = ActionSchema.make(
    "grasp", "?o - obj",
    forbidden=["(on ?x ?o)", "(block_grasp ?x ?o)"],
    adds=["(removed ?o)"],
    deletes=["(on ?o ?x)", "(block_grasp ?o ?x)", "(block_push ?o ?x ?e)"],
    unreachable="ik_unfeasible_grasp",
    cost=1,
    predicates=(
        Predicate("block_grasp", ("obj", "obj"), "(block_grasp a b): a prevents grasping b (Alg. 3)"),
        Predicate("ik_unfeasible_grasp", ("obj",), "no IK solution for grasping the object (Sec. 3.5)"),
    ),
    doc="grasp the object from above and drop it into the bin",
)


@dataclass
class GraspAction(Action):
    """Grasp ``obj`` from above: post-grasp (30 cm above), approach (10 cm back), grasp."""

    def __post_init__(self) -> None:
        self.kind = "grasp"


@dataclass
class GraspKindConfig:
    """The ``grasp`` kind: its geometry is set by ``state.*`` (grasp clearance, depth, approach)."""

    name: str = "grasp"


class GraspKind(ActionKind):
    """Thesis grasps: Alg. 3's ``block_grasp`` facts and the grasp waypoints of every object."""

    schema = GRASP_SCHEMA

    def generate(self, ws: Workspace) -> KindOutput:
        """``block_grasp`` facts (Alg. 3) and one grasp per object."""
        from tcf.state.poses import grasp_waypoints_many
        from tcf.state.predicates import block_grasp

        facts = block_grasp(ws)
        actions = {(name,): GraspAction(name, waypoints)
                   for name, waypoints in zip(ws.names, grasp_waypoints_many(ws.grasps, ws.table, ws.cfg))}
        return KindOutput(facts=facts, actions=actions, queries=ws.queries.get("block_grasp", 0))

    def checks(self) -> tuple[str, ...]:
        """Too wide for the open gripper; too shallow a hold."""
        return ("grasp_width", "grip_depth")

    def execute(self, executor: Executor, action: Action, reach: ReachabilityResult,
                segments: list[dict[str, Any]], target: str | None) -> dict[str, Any]:
        """Grasp, lift, drop into the bin, go home; ``gripper_width``: the closed width (m)."""
        from tcf.faults import slip_configuration

        p, robot = executor.params, executor.robot
        path, q = executor.by_label(reach)
        for need in ("post_grasp", "approach", "grasp"):
            if need not in q:
                raise RobotError(f"cannot execute {action.pddl}: the reachability result has no {need!r} solution")
        above, low = executor.release_configurations(action)
        executor.move("to_post_grasp", path + [q["post_grasp"]], p.joint_speed, segments)
        executor.move("to_approach", [q["approach"]], p.joint_speed, segments)
        robot.set_gripper(executor.opening)
        executor.move("to_grasp", [q["grasp"]], p.contact_joint_speed, segments)
        width = robot.set_gripper(0.0)
        slip = slip_configuration(executor.faults, q["grasp"], q["post_grasp"])
        if slip is not None:  # injected fault: the grip fails early in the lift (Fig. 7.3)
            executor.move("lift_until_slip", [slip], p.contact_joint_speed, segments)
            robot.set_gripper(executor.opening)
            robot.step(p.release_time)
        executor.move("lift", [q["post_grasp"]], p.contact_joint_speed, segments)
        # Carried slower: a friction grasp of a wide object slips when the hand swings fast.
        executor.move("to_drop", [above], p.carry_joint_speed, segments)
        if low is None:  # the thesis's drop from drop_height
            executor.release(above, segments)
        else:  # lowered over the pile's lowest spot, released, raised again (then checked empty)
            executor.move("lower", [low], p.contact_joint_speed, segments)
            executor.release(low, segments, check_from=above)
        executor.move("home", [np.asarray(robot.arm.home, float)], p.joint_speed, segments)
        return {"gripper_width": float(width)}

    def judge(self, action: Action, outcome: Outcome, moved: np.ndarray, place: str) -> None:
        """``in_bin``, ``slipped`` (still on the table) or ``lost``."""
        outcome.result = {"bin": "in_bin", "table": "slipped"}.get(place, "lost")


def create(cfg: GraspKindConfig, ctx: BuildContext | None = None) -> GraspKind:
    """Factory of ``action/grasp``."""
    return GraspKind()
