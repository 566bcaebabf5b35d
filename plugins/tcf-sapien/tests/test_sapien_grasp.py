"""Physical interaction (tcf.testing.panda_contract) in SAPIEN, and its coupled fingers."""

from __future__ import annotations

import pytest
from sapien_helpers import SapienPanda

from tcf.testing.panda_contract import BOX, PandaGraspContract, one_box_scene

pytestmark = pytest.mark.sapien


class TestSapienGrasp(SapienPanda, PandaGraspContract):
    """PandaGraspContract on a fresh SAPIEN backend (physics only) per test."""

    push_tolerance = 0.006  # PhysX leaves the pushed box up to 6 mm from the fingers' front face

    def test_fingers_are_coupled_and_limited_to_the_opening(self, robot) -> None:
        """The fingers move together (the URDF's mimic joint) and open to opening_width at most."""
        robot.load_scene(one_box_scene(BOX, xy=(0.6, 0.2)))
        assert robot.set_gripper(1.0) == pytest.approx(robot.arm.gripper.opening_width, abs=0.001)
        robot.set_gripper(0.03)
        q = robot.articulation.get_qpos()[-2:]
        assert q[0] == pytest.approx(q[1], abs=2e-4)
        assert robot.gripper_width() == pytest.approx(0.03, abs=0.001)
