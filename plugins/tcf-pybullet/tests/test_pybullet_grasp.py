"""Physical interaction (tcf.testing.panda_contract) on PyBullet, and its constraint grasps."""

from __future__ import annotations

import pytest
from pybullet_helpers import PybulletPanda

from tcf.testing.panda_contract import BOX, PandaGraspContract, one_box_scene
from tcf_pybullet.config import PybulletConfig

pytestmark = pytest.mark.pybullet


class TestPybulletGrasp(PybulletPanda, PandaGraspContract):
    """PandaGraspContract on a fresh PyBullet backend (default config: friction grasps) per test."""

    def test_default_grasp_is_by_friction(self) -> None:
        assert PybulletConfig().grasp_mode == "friction"

    def test_constraint_grasp_lifts_box_and_releases(self) -> None:
        robot = self.make_robot(grasp_mode="constraint")
        try:
            robot.load_scene(one_box_scene(BOX))
            _, before, after = self.grasp_and_lift(robot)
            assert after[2] - before[2] == pytest.approx(0.20, abs=0.005)
            robot.set_gripper(robot.arm.gripper.opening_width)
            robot.step(1.0)
            assert robot.object_poses()["o0"].translation[2] == pytest.approx(BOX / 2, abs=0.01), "not released"
        finally:
            robot.close()

    def test_two_instances_have_their_own_clients(self) -> None:
        a, b = self.make_robot(), self.make_robot()
        try:
            assert a.client_id != b.client_id
        finally:
            a.close()
            b.close()
