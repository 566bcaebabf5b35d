"""The ``grasp_turned`` kind: the top grasp turned about its approach axis (beyond the thesis).

The thesis grasp closes across the object's first principal axis. In packed rows and grids
the neighbours touching that pair of faces block it, while the faces along the row may be
free, and a cube fits the opening either way. This kind tries the grasp turned by each of
``yaws`` (rad about the approach axis, in order; default 90 deg, then the two diagonals) where
the object fits the open gripper along the turned closing direction (its hull's extent plus
``width_margin`` within the state gripper's ``opening_width``), and keeps, per object, the
candidate with the fewest blocking objects (the first on a tie).

Symbolic: ``(grasp_turned ?o)``, cost 1. Blocked by ``(on ?x ?o)``, by
``(block_grasp_turned ?x ?o)`` (x is in the turned open gripper's way, the test of Alg. 3),
and by ``(ik_unfeasible_grasp_turned ?o)``; requires the static ``(turnable ?o)`` (some turn
fits the opening: an object none fits has no ``grasp_turned`` action). Effect:
``(removed ?o)``; its facts with o first are gone (:meth:`tcf.domain.Domain.deletes`). Geometry, checks and execution are the grasp's (:mod:`tcf.actions.grasp`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from tcf.actions.base import KindOutput
from tcf.actions.grasp import GraspAction, GraspKind
from tcf.domain import ActionSchema, Predicate
from tcf.errors import ConfigError
from tcf.pose import Pose
from tcf.registry import BuildContext

if TYPE_CHECKING:
    from tcf.state.predicates import Workspace

TURNED_SCHEMA = ActionSchema.make(
    "grasp_turned", "?o - obj",
    forbidden=["(on ?x ?o)", "(block_grasp_turned ?x ?o)"],
    required=["(turnable ?o)"],
    adds=["(removed ?o)"],
    deletes=["(on ?o ?x)"],
    unreachable="ik_unfeasible_grasp_turned",
    cost=1,
    predicates=(
        Predicate("block_grasp_turned", ("obj", "obj"), "(block_grasp_turned a b): a is in the way of b's turned grasp"),
        Predicate("ik_unfeasible_grasp_turned", ("obj",), "no IK solution for the object's turned grasp"),
        Predicate("turnable", ("obj",), "the object fits the open gripper along a turned closing direction"),
    ),
    doc="grasp the object from above with the hand turned about the approach axis, into the bin",
)


@dataclass
class TurnedGraspAction(GraspAction):
    """The grasp of ``obj`` turned by ``yaw`` (rad) about its approach axis."""

    yaw: float = 0.0

    def __post_init__(self) -> None:
        self.kind = "grasp_turned"


@dataclass
class TurnedGraspKindConfig:
    """The ``grasp_turned`` kind (``+action_params.grasp_turned.KEY=VALUE``)."""

    name: str = "grasp_turned"
    # Turns tried about the approach axis (rad), in order of preference: across the other
    # principal axis first, then the diagonals (which only small objects fit).
    yaws: list[float] = field(default_factory=lambda: [math.pi / 2, math.pi / 4, -math.pi / 4])
    width_margin: float = 0.004  # the object's extent plus this must fit the opening (m), as loop.grasp_width_margin


def turned(pose: Pose, yaw: float) -> Pose:
    """``pose`` (tool in world) turned by ``yaw`` (rad) about its own z (the approach axis)."""
    c, s = math.cos(yaw), math.sin(yaw)
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return Pose(np.asarray(pose.rotation, float) @ rz, np.asarray(pose.translation, float), pose.frame, pose.child)


def extent_along(vertices: np.ndarray, axis: np.ndarray) -> float:
    """The extent (m) of ``vertices`` (world) along the unit ``axis`` (world)."""
    s = np.asarray(vertices, float) @ np.asarray(axis, float)
    return float(s.max() - s.min())


class TurnedGraspKind(GraspKind):
    """Turned top grasps: per object the least blocked of the turns that fit the opening."""

    schema = TURNED_SCHEMA

    def __init__(self, cfg: TurnedGraspKindConfig | None = None) -> None:
        cfg = cfg or TurnedGraspKindConfig()
        if not cfg.yaws:
            raise ConfigError("action_params.grasp_turned.yaws is empty", "give at least one turn (rad), e.g. [1.5708]")
        if cfg.width_margin < 0:
            raise ConfigError(f"action_params.grasp_turned.width_margin is {cfg.width_margin}",
                              "give a margin >= 0 (m)")
        self.yaws = tuple(float(y) for y in cfg.yaws)
        self.width_margin = float(cfg.width_margin)

    def candidates(self, ws: Workspace, a: int) -> list[tuple[float, Pose]]:
        """The turns of object ``a``'s grasp that it fits (yaw in rad, pose tool in world), in order."""
        base = ws.grasps[a]
        hull = np.asarray(ws.objects[a].hull_vertices, float)
        room = ws.cfg.gripper.opening_width - self.width_margin
        out = []
        for yaw in self.yaws:
            pose = turned(base, yaw)
            if extent_along(hull, pose.rotation[:, 1]) <= room:
                out.append((yaw, pose))
        return out

    def generate(self, ws: Workspace) -> KindOutput:
        """``block_grasp_turned`` facts and one turned grasp per object that fits a turn."""
        from tcf.state.poses import grasp_waypoints
        from tcf.state.predicates import open_gripper_blockers

        facts: set = set()
        actions = {}
        before = ws.queries.get("block_grasp", 0)
        for a, name in enumerate(ws.names):
            best: tuple[float, Pose, list[int]] | None = None
            for yaw, pose in self.candidates(ws, a):
                blockers = open_gripper_blockers(ws, a, pose)
                if best is None or len(blockers) < len(best[2]):
                    best = (yaw, pose, blockers)
                if not blockers:
                    break
            if best is None:
                continue
            yaw, pose, blockers = best
            facts.add(("turnable", name))
            facts |= {("block_grasp_turned", ws.names[b], name) for b in blockers}
            actions[(name,)] = TurnedGraspAction(name, grasp_waypoints(pose, ws.table, ws.cfg), yaw=yaw)
        queries = ws.queries.get("block_grasp", 0) - before
        ws.queries["block_grasp"] = before  # counted as this kind's, not the thesis grasp's
        ws.queries["block_grasp_turned"] = ws.queries.get("block_grasp_turned", 0) + queries
        return KindOutput(facts=facts, actions=actions, queries=queries,
                          info={"yaws": {n: round(a.yaw, 4) for (n,), a in actions.items()}})


def create(cfg: TurnedGraspKindConfig, ctx: BuildContext | None = None) -> TurnedGraspKind:
    """Factory of ``action/grasp_turned``."""
    return TurnedGraspKind(cfg)
