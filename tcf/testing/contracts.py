"""The contract suites every backend of a kind must pass (one module per kind).

A backend's tests subclass the suite of its kind and provide its fixtures, e.g.::

    from tcf.testing.contracts import RobotContract

    class TestMyRobot(RobotContract):
        @pytest.fixture
        def robot(self):
            ...
"""

from tcf.testing.collision_contract import CollisionContract
from tcf.testing.planner_contract import PlannerContract
from tcf.testing.robot_contract import RobotContract
from tcf.testing.sensor_contract import SensorContract

__all__ = ["PlannerContract", "CollisionContract", "RobotContract", "SensorContract"]
