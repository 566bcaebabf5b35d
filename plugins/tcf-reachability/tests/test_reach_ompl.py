"""The ``ompl`` checker: IK goals + a collision-free joint path, checked independently in PyBullet."""

from __future__ import annotations

from typing import Iterator

import numpy as np
import pybullet as p
import pytest
from reach_helpers import box_hull, densify, grasp_action, min_distance, set_arm

pytest.importorskip("ompl")

from tcf.errors import ConfigError  # noqa: E402
from tcf.interfaces.reachability import ReachabilityChecker  # noqa: E402
from tcf.registry import BuildContext  # noqa: E402
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec  # noqa: E402
from tcf_reachability.config import OmplConfig  # noqa: E402
from tcf_reachability.motion import OmplChecker, table_box  # noqa: E402

pytestmark = [pytest.mark.ompl, pytest.mark.pybullet]

BOX = 0.05
# A 8 cm cube where the tool passes halfway along the straight joint-space line from home
# to the post-grasp pose above (0.5, 0, 0.05): the planner has to go around it.
DETOUR_CENTER = np.array([0.268, 0.0, 0.462])
DETOUR = box_hull(tuple(DETOUR_CENTER - 0.04), tuple(DETOUR_CENTER + 0.04))


@pytest.fixture(scope="module")
def scene_robot(reach_robot):  # type: ignore[no-untyped-def]
    """The module's PyBullet backend with one cube on the default table (and the bin)."""
    reach_robot.load_scene(
        SceneSpec("one_box", TableSpec(), BinSpec(), [ObjectSpec("o0", "box", [BOX] * 3, [0.5, 0.0, BOX / 2])])
    )
    return reach_robot


@pytest.fixture(scope="module")
def checker(scene_robot) -> OmplChecker:
    return OmplChecker(OmplConfig(), BuildContext(seed=0, robot=scene_robot))


@pytest.fixture
def detour_body(scene_robot) -> Iterator[int]:
    """The detour cube as a static PyBullet body (for the independent distance check)."""
    c = {"physicsClientId": scene_robot.client_id}
    shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.04] * 3, **c)
    body = p.createMultiBody(0.0, shape, -1, DETOUR_CENTER.tolist(), **c)
    yield body
    p.removeBody(body, **c)


def _object_hull(robot) -> np.ndarray:  # type: ignore[no-untyped-def]
    center = robot.object_poses()["o0"].translation
    return box_hull(tuple(center - BOX / 2), tuple(center + BOX / 2))


def _world_bodies(robot) -> list[int]:  # type: ignore[no-untyped-def]
    c = {"physicsClientId": robot.client_id}
    bodies = [p.getBodyUniqueId(i, **c) for i in range(p.getNumBodies(**c))]
    return [b for b in bodies if b != robot.robot_body]


def test_is_a_reachability_checker_with_set_obstacles(checker) -> None:
    assert isinstance(checker, ReachabilityChecker)
    assert callable(checker.set_obstacles)
    names = [b.name for b in checker.collision.boxes]
    assert names[0] == "table" and "bin floor" in names  # taken from the backend's scene


def test_path_to_pre_grasp_is_collision_free(checker, scene_robot, detour_body) -> None:
    home = scene_robot.arm.home
    checker.set_obstacles([_object_hull(scene_robot), DETOUR])
    try:
        result = checker.check(grasp_action(0.5, 0.0, 0.05), home)
    finally:
        checker.set_obstacles([])
    assert result.feasible, result.reason
    n = result.path_states
    assert n >= 1, "the detour cube should force at least one intermediate state"
    assert result.labels == ["path"] * n + ["post_grasp", "approach", "grasp"]
    goal = result.joint_path[n]
    bodies = _world_bodies(scene_robot)
    try:
        # The straight motion would hit the cube; the planned one keeps clear of everything.
        straight = min(min_distance(scene_robot, detour_body, q) for q in densify([home, goal], 0.02))
        assert straight < 0.0
        for q in densify([home, *result.joint_path[: n + 1]], 0.01):
            assert np.all(q >= scene_robot.arm.lower) and np.all(q <= scene_robot.arm.upper)
            for body in bodies:
                assert min_distance(scene_robot, body, q) > 0.0, f"arm touches body {body} at {q.round(3)}"
    finally:
        set_arm(scene_robot, home)


def test_wall_of_hulls_blocks_the_action(checker, scene_robot) -> None:
    """A wall between the robot and the table (four hulls side by side): the goal is behind it."""
    wall = [box_hull((0.27, y, -0.1), (0.29, y + 0.5, 1.4)) for y in (-1.0, -0.5, 0.0, 0.5)]
    checker.set_obstacles(wall)
    try:
        result = checker.check(grasp_action(0.5, 0.0, 0.05), scene_robot.arm.home)
    finally:
        checker.set_obstacles([])
    assert not result.feasible
    assert result.failed_waypoint == "post_grasp"
    assert "in collision" in result.reason and "obstacle" in result.reason


def test_no_path_within_a_tiny_planning_time(scene_robot) -> None:
    checker = OmplChecker(OmplConfig(planning_time=1e-6), BuildContext(seed=0, robot=scene_robot))
    checker.set_obstacles([DETOUR])
    result = checker.check(grasp_action(0.5, 0.0, 0.05), scene_robot.arm.home)
    assert not result.feasible
    assert result.failed_waypoint == "post_grasp"
    assert result.reason == ("no collision-free path from q_start to 'post_grasp' found within 1e-06 s "
                             "(RRTConnect, reachability.planning_time)")


def test_ik_failure_comes_first(checker, scene_robot) -> None:
    result = checker.check(grasp_action(1.2, 0.0, 0.05), scene_robot.arm.home)
    assert not result.feasible and result.failed_waypoint == "post_grasp"
    assert result.reason.startswith("no IK solution for 'post_grasp'")


def test_start_in_collision_is_reported(checker, scene_robot) -> None:
    # The tool 3 cm below the table top: the fingers are inside the table.
    sol = checker.kinematics.solve(
        grasp_action(0.5, 0.2, -0.03).waypoints[-1][1], scene_robot.arm.home, checker.cfg, np.random.default_rng(0)
    )
    assert sol.success
    result = checker.check(grasp_action(0.5, 0.0, 0.05), sol.q)
    assert not result.feasible
    assert "start configuration is in collision" in result.reason and "table" in result.reason


def test_same_seed_same_path(checker, scene_robot) -> None:
    home = scene_robot.arm.home
    action = grasp_action(0.5, 0.0, 0.05)
    checker.set_obstacles([DETOUR])
    try:
        a = checker.check(action, home)
        checker.check(grasp_action(0.4, -0.2, 0.05), home)  # RNG use in between changes nothing
        b = checker.check(action, home)
    finally:
        checker.set_obstacles([])
    other = OmplChecker(OmplConfig(), BuildContext(seed=0, robot=scene_robot))
    other.set_obstacles([DETOUR])
    c = other.check(action, home)
    for r in (b, c):
        assert r.feasible == a.feasible and r.labels == a.labels
        assert all(np.array_equal(x, y) for x, y in zip(a.joint_path, r.joint_path))


def test_other_planner_by_name(scene_robot) -> None:
    # PRM: about 0.1 s here (plain RRT needs 0.3-1.5 s for this detour: see the benchmark).
    checker = OmplChecker(OmplConfig(planner="PRM", interpolate=True), BuildContext(seed=1, robot=scene_robot))
    checker.set_obstacles([DETOUR])
    result = checker.check(grasp_action(0.5, 0.0, 0.05), scene_robot.arm.home)
    assert result.feasible, result.reason
    # Densified to the validity resolution (0.02 rad, Euclidean in joint space).
    path = [scene_robot.arm.home, *result.joint_path[: result.path_states + 1]]
    assert max(np.linalg.norm(b - a) for a, b in zip(path[:-1], path[1:])) <= 0.02 + 1e-9


def test_unknown_planner_lists_the_available_ones(scene_robot) -> None:
    with pytest.raises(ConfigError, match="RRTConnect"):
        OmplChecker(OmplConfig(planner="NoSuchPlanner"), BuildContext(seed=0, robot=scene_robot))


def test_table_from_config_without_a_scene(scene_robot) -> None:
    class ArmOnly:
        arm = scene_robot.arm
        scene = None

    robot = ArmOnly()
    cfg = OmplConfig(table_center=[0.7, 0.1], table_size=[0.6, 0.8], table_height=0.1)
    checker = OmplChecker(cfg, BuildContext(seed=0, robot=robot))
    assert checker.collision.boxes == [table_box([0.7, 0.1], [0.6, 0.8], 0.1, 0.05)]
    robot.scene = scene_robot.scene  # a scene appears later (load_scene after the build): followed
    checker.check(grasp_action(0.5, 0.0, 0.15), scene_robot.arm.home)
    assert checker.collision.boxes[0] == table_box([0.65, 0.0], [0.8, 1.0], 0.0, 0.05)


def test_set_obstacles_validates_and_pads(checker) -> None:
    with pytest.raises(ValueError, match="hull 0"):
        checker.set_obstacles([np.zeros((4, 2))])
    flat = np.array([[0.5, 0.0, 0.0], [0.6, 0.0, 0.0], [0.5, 0.1, 0.0], [0.6, 0.1, 0.0]])  # a flat top surface
    checker.set_obstacles([flat, np.array([[0.5, 0.3, 0.1]])])  # and a single point
    assert checker.collision.num_obstacles == 2
    checker.set_obstacles([])
    assert checker.collision.num_obstacles == 0
