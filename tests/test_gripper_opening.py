"""The gripper's opening: the state's model of it, the robot's, and what the executor opens to.

``state.gripper.opening_width`` is how wide the state's open-gripper model is and how wide the
executor opens the fingers (grasp, release, after a push), so the fingers never go where the
collision checks did not look; null is the robot's own opening (the Panda hand: 8 cm).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tcf.errors import ConfigError
from tcf.execution import Executor, ExecutionParams
from tcf.gripper import GripperParams
from tcf.state.config import StateConfig


def test_null_opening_is_the_robots_measured_one_then_the_configured_one() -> None:
    cfg = StateConfig(gripper=GripperParams(opening_width=None))
    robot = GripperParams(opening_width=0.08, closing_point_to_tip=0.0089)
    assert cfg.with_robot_tool(robot).gripper.opening_width == pytest.approx(0.08)
    assert cfg.with_robot_tool(robot).gripper.closing_point_to_tip == pytest.approx(0.0089)
    assert cfg.with_robot_tool(None, robot_opening=0.075).gripper.opening_width == pytest.approx(0.075)
    with pytest.raises(ConfigError, match=r"state.gripper.opening_width is null.*no robot"):
        cfg.with_robot_tool(None)


def test_a_given_opening_stays_whatever_the_robot_opens() -> None:
    cfg = StateConfig(gripper=GripperParams(opening_width=0.07))
    assert cfg.with_robot_tool(GripperParams(opening_width=0.08)).gripper.opening_width == pytest.approx(0.07)
    assert cfg.with_robot_tool(None) is cfg


class RecordingRobot:
    """A robot that records the widths the fingers are sent to; an empty hand closes fully."""

    def __init__(self, opening: float) -> None:
        self.arm = SimpleNamespace(gripper=GripperParams(opening_width=opening), lower=-np.ones(7), upper=np.ones(7))
        self.widths: list[float] = []

    def set_gripper(self, width: float) -> float:
        self.widths.append(width)
        return min(width, self.arm.gripper.opening_width)

    def step(self, seconds: float) -> None:
        pass


def test_the_executor_opens_as_wide_as_the_state_model_not_the_robot() -> None:
    robot = RecordingRobot(opening=0.08)
    executor = Executor(robot, reachability=None, params=ExecutionParams(), opening=0.07)  # type: ignore[arg-type]
    executor.release(np.zeros(7), segments=[])
    opened = [w for w in robot.widths if w > 0]
    assert opened and all(w == pytest.approx(0.07) for w in opened)
    assert Executor(RecordingRobot(0.08), reachability=None).opening == pytest.approx(0.08)  # type: ignore[arg-type]


@pytest.mark.pybullet
def test_an_opening_wider_than_the_robot_is_one_line_naming_the_key(tcf_cli, tmp_path) -> None:
    out = tcf_cli("tcf", "state.gripper.opening_width=0.09", "loop.max_iterations=1", f"hydra.run.dir={tmp_path}")
    assert out.returncode != 0
    last = out.stderr.strip().splitlines()[-1]
    assert last.startswith("tcf: error: state.gripper.opening_width (0.09 m) is wider than robot pybullet opens (0.08 m)")
    assert "fix:" in last


class MovingRobot(RecordingRobot):
    """A RecordingRobot that also moves: events in order ("move", joints) / ("grip", width)."""

    def __init__(self, opening: float) -> None:
        super().__init__(opening)
        self.q = np.zeros(7)
        self.events: list[tuple[str, object]] = []

    def set_gripper(self, width: float) -> float:
        self.events.append(("grip", width))
        return 0.0  # an empty hand closes fully

    def joint_positions(self) -> np.ndarray:
        return self.q.copy()

    def execute_trajectory(self, waypoints: np.ndarray, duration: float) -> SimpleNamespace:
        self.q = np.asarray(waypoints[-1], float)
        self.events.append(("move", tuple(self.q)))
        return SimpleNamespace(reached=True, final_error=0.0, duration=duration, message="")


def test_a_low_release_rises_before_it_closes_to_check_the_hand_is_empty() -> None:
    """Released 2 cm over the pile, the object is still between the fingertips: closing there
    grasped it again. The check closes only after the arm rose to ``check_from``."""
    robot = MovingRobot(opening=0.08)
    executor = Executor(robot, reachability=None, params=ExecutionParams(), opening=0.07)  # type: ignore[arg-type]
    low, above = np.full(7, 0.1), np.full(7, 0.2)
    segments: list[dict] = []
    executor.release(low, segments, check_from=above)
    first_close = robot.events.index(("grip", 0.0))
    assert ("move", tuple(above)) in robot.events[:first_close]
    assert [s["segment"] for s in segments] == ["raise", "release_check"]
    # without check_from (the thesis's drop from drop_height) it checks where it let go
    robot = MovingRobot(opening=0.08)
    Executor(robot, reachability=None, opening=0.07).release(low, [])  # type: ignore[arg-type]
    assert not any(kind == "move" for kind, _ in robot.events)
