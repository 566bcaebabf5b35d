"""What every action kind is made of: a ground action with its waypoints, and the kind itself.

An action kind (:class:`ActionKind`, plugin kind ``action``) owns, in one module: its
symbolic schema (:class:`tcf.domain.ActionSchema`: parameters, the predicates that block it,
effect, cost), how its blocking facts and ground actions are generated from the perceived
objects (:meth:`ActionKind.generate`, with the collision checker through the shared
:class:`tcf.state.predicates.Workspace`), the physical pre-checks it needs
(:meth:`ActionKind.checks`), the waypoints the reachability checker verifies
(:attr:`Action.waypoints` and :attr:`Action.predicted`), its execution script on the robot
(:meth:`ActionKind.execute`) and how its outcome is judged from ground truth
(:meth:`ActionKind.judge`). Nothing outside the kind dispatches on its type.

Waypoints are tool-frame poses in ``world`` (see :mod:`tcf.gripper`), in the order the robot
visits them. Lengths are metres, times seconds.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from tcf.domain import GOAL_PREDICATE, ActionSchema, Fact
from tcf.pose import Pose

if TYPE_CHECKING:  # only for annotations: these import the kinds back
    from tcf.execution import Executor, Outcome
    from tcf.interfaces.reachability import ReachabilityResult
    from tcf.state.predicates import Workspace


@dataclass
class Action:
    """A ground action of the plan, with the geometry needed to check and execute it.

    Attributes:
        obj: the object acted on (the first argument).
        waypoints: ``(name, tool pose in world)`` in the order the robot visits them.
        kind: the action kind's name (``grasp``, ``push``, a plugin's).
        args: the arguments after ``obj`` (``("dir1",)`` for a push).
        predicted: waypoints of the action this one prepares, checked for reach from home
            (a push's grasp at the object's predicted place, Sec. 3.5); empty if none.
    """

    obj: str
    waypoints: list[tuple[str, Pose]] = field(default_factory=list)
    kind: str = "action"
    args: tuple[str, ...] = ()
    predicted: list[tuple[str, Pose]] = field(default_factory=list)

    @property
    def pddl(self) -> str:
        """The action as it appears in a plan, e.g. ``(push o1 dir2)``."""
        return "(" + " ".join((self.kind, self.obj, *self.args)) + ")"

    @property
    def ground_args(self) -> tuple[str, ...]:
        """Every argument, the object first."""
        return (self.obj, *self.args)

    def pose(self, name: str) -> Pose:
        """The waypoint called ``name``."""
        return dict(self.waypoints)[name]


@dataclass
class KindOutput:
    """What one kind generated for one state.

    Attributes:
        facts: its blocking facts (e.g. ``block_push``).
        actions: ground arguments (object first) -> the geometric action.
        costs: ground arguments -> cost, for kinds with a per-ground-action cost.
        info: kind-specific results for the trace and the decision (e.g. push lengths).
        queries: narrow-phase collision queries it made.
    """

    facts: set[Fact] = field(default_factory=set)
    actions: dict[tuple[str, ...], Action] = field(default_factory=dict)
    costs: dict[tuple[str, ...], int] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)
    queries: int = 0


class ActionKind(ABC):
    """One kind of action. Subclass it, set :attr:`schema`, and implement the abstract methods.

    A kind is built once per episode (factory ``(cfg, ctx) -> kind``, registered with
    ``registry.add("action", NAME, ...)``) and keeps no state between iterations.
    """

    schema: ClassVar[ActionSchema]

    @property
    def name(self) -> str:
        """The kind's name: its schema's action name."""
        return self.schema.name

    @property
    def removes(self) -> bool:
        """True for a kind that takes its object off the table (a grasp: its schema adds ``(removed ?o)``)."""
        return any(a.predicate == GOAL_PREDICATE and a.args[:1] == self.schema.param_names[:1] for a in self.schema.adds)

    @abstractmethod
    def generate(self, ws: Workspace) -> KindOutput:
        """Blocking facts, ground actions and costs of this kind for the objects of ``ws`` (world frame)."""

    def unreachable_fact(self, action: Action) -> Fact:
        """The ``ik_unfeasible_*`` fact that marks ``action`` unreachable (Sec. 3.5)."""
        return (self.schema.unreachable, *action.ground_args)

    def checks(self) -> tuple[str, ...]:
        """Names of the physical pre-checks (:data:`tcf.decision.checks.CHECKS`) that apply to this kind."""
        return ()

    @abstractmethod
    def execute(self, executor: Executor, action: Action, reach: ReachabilityResult,
                segments: list[dict[str, Any]], target: str | None) -> dict[str, Any]:
        """Run ``action`` on ``executor.robot`` along ``reach`` (segment records go to ``segments``).

        Returns extra :class:`tcf.execution.Outcome` fields (e.g. ``gripper_width``, m).
        """

    def judge(self, action: Action, outcome: Outcome, moved: np.ndarray, place: str) -> None:
        """Set ``outcome.result`` (and kind-specific fields) from the target's ground-truth motion.

        ``moved``: the target's displacement (m, world); ``place``: where it is now
        (``bin``, ``table`` or ``lost``, :func:`tcf.execution.classify`).
        """
        outcome.result = "lost" if place == "lost" else ("moved" if outcome.distance > 0.005 else "not_moved")
