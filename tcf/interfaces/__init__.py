"""The seven swappable parts of tcf, one ``typing.Protocol`` per kind.

A plugin's factory returns an object that satisfies the protocol of its kind; the core
only calls the methods documented here. ``KINDS`` is the list of kinds the registry
knows, which are also the names of the Hydra config groups.
"""

from tcf.interfaces.collision import CollisionChecker
from tcf.interfaces.planner import SymbolicPlanner
from tcf.interfaces.reachability import ObstacleAware, ReachabilityChecker, ReachabilityResult
from tcf.interfaces.robot import ArmModel, RobotBackend, TrajectoryResult
from tcf.interfaces.segmenter import Segmenter
from tcf.interfaces.sensor import Capture, DepthSensor
from tcf.interfaces.strategy import Decision, DecisionProblem, DecisionStrategy

KINDS: dict[str, type] = {
    "sensor": DepthSensor,
    "segmenter": Segmenter,
    "collision": CollisionChecker,
    "planner": SymbolicPlanner,
    "reachability": ReachabilityChecker,
    "robot": RobotBackend,
    "strategy": DecisionStrategy,
}

__all__ = [
    "KINDS",
    "ArmModel",
    "Capture",
    "CollisionChecker",
    "Decision",
    "DecisionProblem",
    "DecisionStrategy",
    "DepthSensor",
    "ObstacleAware",
    "ReachabilityChecker",
    "ReachabilityResult",
    "RobotBackend",
    "Segmenter",
    "SymbolicPlanner",
    "TrajectoryResult",
]
