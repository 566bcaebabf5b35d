"""The SAPIEN backend's ArmModel is the PyBullet backend's: same URDF, joints, limits, home, tool and gripper.

Reachability plugins (pinocchio, OMPL) read ``robot.arm``; with the same model they plan the
same motions whichever backend executes them.
"""

from __future__ import annotations

from dataclasses import asdict

import numpy as np
import pytest

from tcf_sapien.backend import create
from tcf_sapien.config import DEFAULT_HOME, SapienConfig

pytestmark = pytest.mark.sapien


@pytest.fixture(scope="module")
def arms():
    pytest.importorskip("tcf_pybullet")
    from tcf_pybullet.backend import create as create_pybullet
    from tcf_pybullet.config import DEFAULT_HOME as PYBULLET_HOME
    from tcf_pybullet.config import PybulletConfig

    assert DEFAULT_HOME == PYBULLET_HOME
    pb = create_pybullet(PybulletConfig())
    sp = create(SapienConfig(render=False))
    try:
        yield pb.arm, sp.arm
    finally:
        pb.close()
        sp.close()


def test_same_urdf_joints_limits_home(arms) -> None:
    pb, sp = arms
    assert sp.urdf_path == pb.urdf_path
    assert sp.joint_names == pb.joint_names and sp.ee_link == pb.ee_link == "panda_hand"
    np.testing.assert_array_equal(sp.lower, pb.lower)
    np.testing.assert_array_equal(sp.upper, pb.upper)
    np.testing.assert_array_equal(sp.home, pb.home)


def test_same_tool_frame_and_gripper(arms) -> None:
    """Measured from each engine's hulls of the same meshes: equal within 0.2 mm."""
    pb, sp = arms
    assert (sp.tool_offset.frame, sp.tool_offset.child) == (pb.tool_offset.frame, pb.tool_offset.child)
    np.testing.assert_allclose(sp.tool_offset.rotation, pb.tool_offset.rotation, atol=1e-9)
    np.testing.assert_allclose(sp.tool_offset.translation, pb.tool_offset.translation, atol=2e-4)
    g_pb, g_sp = asdict(pb.gripper), asdict(sp.gripper)
    for key, value in g_pb.items():
        assert g_sp[key] == pytest.approx(value, abs=2e-4), key


def test_home_tool_pose_matches_pybullet() -> None:
    """Forward kinematics agree: the tool frame at home is the same pose in both engines."""
    pytest.importorskip("tcf_pybullet")
    from tcf_pybullet.backend import create as create_pybullet
    from tcf_pybullet.config import PybulletConfig

    pb, sp = create_pybullet(PybulletConfig()), create(SapienConfig(render=False))
    try:
        a, b = pb.tool_pose(), sp.tool_pose()
        assert np.linalg.norm(a.translation - b.translation) < 5e-4
        assert np.allclose(a.rotation, b.rotation, atol=1e-3)
    finally:
        pb.close()
        sp.close()
