"""Errors people can act on (tcf.testing.panda_contract), and SAPIEN's own: no Vulkan driver, rendering off."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from sapien_helpers import SapienPanda

from tcf.errors import RobotError
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.testing.panda_contract import PandaErrorContract

pytestmark = pytest.mark.sapien


def test_no_vulkan_driver_names_the_icd_files_and_the_fix() -> None:
    """With the Vulkan loader pointed at no driver, creating the backend says what to install."""
    code = (
        "from tcf_sapien.backend import create\n"
        "from tcf_sapien.config import SapienConfig\n"
        "from tcf.errors import RobotError\n"
        "try:\n    create(SapienConfig())\nexcept RobotError as e:\n    print(e)\n"
    )
    env = dict(os.environ, VK_ICD_FILENAMES="/nonexistent/no_driver.json")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    message = out.stdout
    assert "renderer cannot start" in message, out.stdout + out.stderr
    assert "/nonexistent/no_driver.json" in message and "ICD" in message
    assert "mesa-vulkan-drivers" in message and "make system" in message and "robot.render=false" in message


class TestSapienErrors(SapienPanda, PandaErrorContract):
    """PandaErrorContract on a fresh SAPIEN backend (physics only) per test."""

    def test_render_off_says_so(self, robot) -> None:
        from tcf.testing.robot_contract import down_camera

        robot.load_scene(SceneSpec("errors", TableSpec(), BinSpec(), [ObjectSpec("o0")]))
        with pytest.raises(RobotError, match="render"):
            robot.render(down_camera())
