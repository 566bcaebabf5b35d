"""The ``predictor`` plugin interface: what an action will do to the table, before it is executed.

A predictor looks ahead at the chosen first action (after its kind's physical pre-checks,
before the reachability plugin): it gets only what perception knows (the object models, the
table plane and outline, the gripper's geometry) and the action's waypoints, never the robot
backend's ground truth, and answers with a :class:`Prediction`. A predicted loss, topple or
"target still where it was" makes the action infeasible, as an unreachable one is (Sec. 3.5):
the decision backtracks with the kind's ``ik_unfeasible_*`` fact and replans.

Frames and units: ``world``, metres, seconds.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tcf.actions import Action
    from tcf.decision.checks import CheckScene
    from tcf.gripper import GripperParams

#: Outcome classes, in the order they are reported (the first that applies).
OUTCOMES = ("off_table", "toppled", "not_moved", "neighbour_moved", "as_planned")
#: The classes that make an action infeasible.
FAILURES = ("off_table", "toppled", "not_moved")


@dataclass
class Prediction:
    """What a predictor expects an action to do.

    Attributes:
        outcome: one of :data:`OUTCOMES`.
        moved: object -> predicted horizontal displacement (m) of every object that moves over 5 mm.
        off_table: objects predicted to leave the table (not counting a grasp's target).
        toppled: objects predicted to tip over (tilt over 30 degrees).
        time: wall-clock seconds the prediction took.
    """

    outcome: str = "as_planned"
    moved: dict[str, float] = field(default_factory=dict)
    off_table: list[str] = field(default_factory=list)
    toppled: list[str] = field(default_factory=list)
    time: float = 0.0

    @property
    def fails(self) -> bool:
        """True when the action should not be executed."""
        return self.outcome in FAILURES

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly form."""
        return dict(self.__dict__)


class Predictor(ABC):
    """Predicts the outcome of one action from the perceived scene only."""

    @abstractmethod
    def predict(self, action: Action, scene: CheckScene, gripper: GripperParams) -> Prediction | None:
        """The prediction for ``action`` in ``scene`` (world, m), or None when it has nothing to say
        about this action (e.g. a kind it does not simulate)."""
