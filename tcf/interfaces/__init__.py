"""The seven swappable parts of tcf, one ``typing.Protocol`` per kind.

A plugin's factory returns an object that satisfies the protocol of its kind; the core
only calls the methods documented here. ``KINDS`` is the list of kinds the registry
knows, which are also the names of the Hydra config groups.
"""

from typing import Any

from tcf.lazy import lazy_exports

# Lazy (PEP 562): `import tcf.interfaces.predictor` (what every registry discovery does) does not
# import the robot's, sensor's and segmenter's protocols with the camera, scene and cloud modules.
_exports, __dir__ = lazy_exports(__name__, {
    "collision": ("CollisionChecker",),
    "planner": ("SymbolicPlanner",),
    "reachability": ("ObstacleAware", "ReachabilityChecker", "ReachabilityResult"),
    "robot": ("ArmModel", "RobotBackend", "TrajectoryResult"),
    "segmenter": ("Segmenter",),
    "sensor": ("Capture", "DepthSensor"),
    "strategy": ("Decision", "DecisionProblem", "DecisionStrategy"),
})


def __getattr__(name: str) -> Any:
    """A protocol (imported on first access), or ``KINDS``: kind name -> its protocol."""
    if name == "KINDS":
        kinds: dict[str, type] = {
            "sensor": _exports("DepthSensor"),
            "segmenter": _exports("Segmenter"),
            "collision": _exports("CollisionChecker"),
            "planner": _exports("SymbolicPlanner"),
            "reachability": _exports("ReachabilityChecker"),
            "robot": _exports("RobotBackend"),
            "strategy": _exports("DecisionStrategy"),
        }
        globals()["KINDS"] = kinds
        return kinds
    return _exports(name)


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
