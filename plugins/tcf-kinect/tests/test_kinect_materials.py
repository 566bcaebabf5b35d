"""Material effects of the simulated Kinect (tcf_kinect.materials): transparent bodies are seen
through, specular bodies lose depth near the projector's mirror direction, the effects switched
off give the old output, and the same seed gives the same capture.

The geometry helpers are checked in closed form; the effects on the PyBullet backend (skipped
only when tcf_pybullet is not installed). Frames: ``world`` (z up, m), camera frames OpenCV.
"""

from __future__ import annotations

import math
from typing import Iterator

import numpy as np
import pytest

from tcf.camera import CameraSpec, Intrinsics
from tcf.pose import Pose
from tcf.registry import BuildContext, discover
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_kinect.config import KinectConfig
from tcf_kinect.materials import mirror_angle, surface_normals, table_plane_depth
from tcf_kinect.sensor import KinectSensor, mount_pose


def _kinect(seed: int = 0, **changes: object) -> KinectSensor:
    return discover().create("sensor", KinectConfig(**changes), BuildContext(seed=seed))


# --- geometry, closed form ------------------------------------------------------------------
K = Intrinsics.from_fov(160, 120, 58.5, 46.6)


def _plane_depth(normal: np.ndarray, distance: float) -> np.ndarray:
    """z-depth (m) of the plane n . X = -distance (camera frame) seen by K."""
    u = (np.arange(K.width) - K.cx) / K.fx
    v = (np.arange(K.height) - K.cy) / K.fy
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], 1.0), axis=-1)
    return (-distance / (rays @ normal)).astype(np.float32)


def test_normals_of_a_tilted_plane() -> None:
    n = np.array([0.3, -0.2, -1.0])
    n /= np.linalg.norm(n)
    normals = surface_normals(_plane_depth(n, 0.8), K)
    np.testing.assert_allclose(normals[2:-2, 2:-2].reshape(-1, 3) @ n, 1.0, atol=1e-4)


def test_mirror_angle_is_zero_where_the_normal_bisects_projector_and_camera() -> None:
    """A plane through the optical axis at 0.8 m whose normal bisects the directions to the
    camera and to a projector 7.5 cm along x: the highlight is at the image centre."""
    x0 = np.array([0.0, 0.0, 0.8])
    projector = np.array([0.075, 0.0, 0.0])
    to_cam, to_proj = -x0 / np.linalg.norm(x0), (projector - x0) / np.linalg.norm(projector - x0)
    n = (to_cam + to_proj) / np.linalg.norm(to_cam + to_proj)
    depth = _plane_depth(n, -float(n @ x0))
    angle = mirror_angle(depth, surface_normals(depth, K), K, projector)
    centre = np.unravel_index(np.nanargmin(angle), angle.shape)
    assert np.nanmin(angle) < math.radians(1.0)
    assert abs(centre[0] - K.cy) <= 1.5 and abs(centre[1] - K.cx) <= 1.5, centre
    assert np.nanmax(angle) > math.radians(10.0)  # and it grows away from it


def test_table_plane_depth_matches_the_rendered_table() -> None:
    """The table plane's depth along each ray equals the analytic renderer's table depth."""
    from kinect_analytic_world import AnalyticWorld

    cfg = KinectConfig()
    camera = CameraSpec(Intrinsics.from_fov(cfg.width, cfg.height, cfg.fov_deg, cfg.fov_vertical_deg),
                        mount_pose(cfg), cfg.clip_near, cfg.clip_far)
    world = AnalyticWorld()
    world.load_scene(SceneSpec("empty", TableSpec(), BinSpec(), []))
    frame = world.render(camera)
    table = frame.segmentation == [b for b, n in frame.body_names.items() if n == "table"][0]
    plane = table_plane_depth(camera, TableSpec())
    np.testing.assert_allclose(plane[table], frame.depth[table], rtol=1e-5)


# --- effects on the PyBullet backend ---------------------------------------------------------
CYLINDER = ObjectSpec("cyl", "cylinder", [0.07, 0.07, 0.20], [0.52, 0.0, 0.10], color=[0.3, 0.6, 0.9, 1.0])
BLOCK = ObjectSpec("blk", "box", [0.05, 0.05, 0.05], [0.60, 0.08, 0.025])


def _scene(*objects: ObjectSpec) -> SceneSpec:
    return SceneSpec("kinect-materials", TableSpec(), BinSpec(), list(objects))


def _with(obj: ObjectSpec, **changes: object) -> ObjectSpec:
    import dataclasses

    return dataclasses.replace(obj, **changes)


@pytest.fixture(scope="module")
def robot() -> Iterator[object]:
    """One PyBullet world for the module; every test loads its own scene."""
    pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
    registry = discover()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    yield robot
    robot.close()


def _body_mask(frame, name: str) -> np.ndarray:  # type: ignore[no-untyped-def]
    return frame.segmentation == [b for b, n in frame.body_names.items() if n == name][0]


def _points_inside_cylinder(capture, obj: ObjectSpec, above: float = 0.01) -> int:  # type: ignore[no-untyped-def]
    """Cloud points inside the cylinder's volume, more than ``above`` (m) over the table."""
    xyz = capture.cloud.xyz[capture.cloud.finite_mask()]
    r = np.hypot(xyz[:, 0] - obj.position[0], xyz[:, 1] - obj.position[1])
    return int(np.sum((r < obj.size[0] / 2.0) & (xyz[:, 2] > above) & (xyz[:, 2] < obj.size[2] + 0.01)))


@pytest.mark.pybullet
@pytest.mark.render
def test_transparent_cylinder_is_seen_through(robot) -> None:  # type: ignore[no-untyped-def]
    """A transparent cylinder leaves no point in its volume: its pixels read the table behind it
    (z = 0) or nothing; a diffuse one of the same shape fills its volume with points."""
    robot.load_scene(_scene(_with(CYLINDER, material="diffuse"), BLOCK))
    diffuse = _kinect(1).capture(robot)
    robot.load_scene(_scene(_with(CYLINDER, material="transparent"), BLOCK))
    clear = _kinect(1).capture(robot)
    assert _points_inside_cylinder(diffuse, CYLINDER) > 3000
    assert _points_inside_cylinder(clear, CYLINDER) == 0

    pixels = _body_mask(clear.truth, "cyl")
    assert clear.truth.body_materials[[b for b, n in clear.truth.body_names.items() if n == "cyl"][0]] == "transparent"
    z = clear.cloud.xyz.reshape(*pixels.shape, 3)[..., 2][pixels]
    valid = np.isfinite(z)
    # About 1 - transparent_invalid_prob (0.2) of the pixels see the table, minus edge losses.
    assert 0.65 < valid.mean() < 0.85, valid.mean()
    assert np.all(np.abs(z[valid]) < 0.01), np.nanmax(np.abs(z))
    # The depth error against the truth (the cylinder's surface) is the cylinder's depth.
    assert np.nanmedian(clear.depth[pixels] - clear.truth.depth[pixels]) > 0.1


@pytest.mark.pybullet
@pytest.mark.render
def test_transparent_modes(robot) -> None:  # type: ignore[no-untyped-def]
    """``invalid``: no depth on the cylinder; ``opaque``: the output of a diffuse cylinder."""
    robot.load_scene(_scene(_with(CYLINDER, material="transparent"), BLOCK))
    invalid = _kinect(2, transparent_mode="invalid").capture(robot)
    pixels = _body_mask(invalid.truth, "cyl")
    assert np.isnan(invalid.depth[pixels]).all()
    assert _points_inside_cylinder(invalid, CYLINDER) == 0
    opaque = _kinect(2, transparent_mode="opaque").capture(robot)
    robot.load_scene(_scene(_with(CYLINDER, material="diffuse"), BLOCK))
    diffuse = _kinect(2).capture(robot)
    np.testing.assert_array_equal(opaque.depth, diffuse.depth)


def _mirror_cylinder() -> ObjectSpec:
    """A cylinder lying on the table whose axis is horizontal and perpendicular to the bisector
    of the directions to the camera and to the projector at its centre, so that one line of its
    surface faces the bisector: the mirror direction of the projector there is the camera."""
    cfg = KinectConfig()
    cam = mount_pose(cfg)
    centre = np.array([0.52, 0.0, 0.03])
    projector = cam.apply(np.array([[cfg.projector_side * cfg.baseline, 0.0, 0.0]]))[0]
    bis = (cam.translation - centre) / np.linalg.norm(cam.translation - centre)
    bis += (projector - centre) / np.linalg.norm(projector - centre)
    axis = np.cross(bis, [0.0, 0.0, 1.0])
    yaw = math.atan2(axis[1], axis[0])
    # roll pi/2 turns the cylinder's z axis onto world -y; then yaw turns -y onto `axis`.
    return ObjectSpec("cyl", "cylinder", [0.06, 0.06, 0.14], centre.tolist(), [math.pi / 2, 0.0, yaw + math.pi / 2],
                      color=[0.7, 0.7, 0.75, 1.0])


@pytest.mark.pybullet
@pytest.mark.render
def test_specular_cylinder_loses_depth_near_the_mirror_direction(robot) -> None:  # type: ignore[no-untyped-def]
    """Along the line where the camera sees the projector's reflection (mirror angle under the
    10 deg lobe) a specular cylinder reads nothing; a diffuse one of the same shape keeps it."""
    cyl = _mirror_cylinder()
    cfg = {"specular_max_incidence_deg": 90.0}  # the highlight alone
    robot.load_scene(_scene(_with(cyl, material="diffuse")))
    diffuse = _kinect(3, **cfg).capture(robot)
    robot.load_scene(_scene(_with(cyl, material="specular")))
    shiny = _kinect(3, **cfg).capture(robot)
    sensor = _kinect(3, **cfg)

    truth = shiny.truth
    pixels = _body_mask(truth, "cyl")
    angle = mirror_angle(truth.depth, surface_normals(truth.depth, sensor.intrinsics), sensor.intrinsics,
                         sensor.projector_position)
    near = pixels & (angle < math.radians(cfg_lobe := KinectConfig().specular_lobe_deg))
    far = pixels & (angle > math.radians(2 * cfg_lobe))
    assert near.sum() > 100, near.sum()  # the highlight is in view
    assert np.isnan(shiny.depth[near]).all()
    assert np.isfinite(diffuse.depth[near]).mean() > 0.9
    # Away from the highlight the specular cylinder is measured as the diffuse one is.
    assert abs(np.isfinite(shiny.depth[far]).mean() - np.isfinite(diffuse.depth[far]).mean()) < 0.05

    # With the grazing-incidence limit (default 70 deg) its silhouette band goes too.
    grazing = _kinect(3).capture(robot)
    assert np.isfinite(grazing.depth[pixels]).mean() < np.isfinite(shiny.depth[pixels]).mean() - 0.05


@pytest.mark.pybullet
@pytest.mark.render
def test_effects_off_reproduce_the_old_output(robot) -> None:  # type: ignore[no-untyped-def]
    """``materials=false`` on a scene with transparent and specular bodies gives exactly the
    capture of the same scene with every body diffuse (the model before the material effects),
    and a diffuse scene's capture does not depend on the switch (no extra draws)."""
    shiny = _with(BLOCK, material="specular")
    robot.load_scene(_scene(_with(CYLINDER, material="transparent"), shiny))
    off = _kinect(4, materials=False).capture(robot)
    robot.load_scene(_scene(CYLINDER, BLOCK))
    plain = _kinect(4).capture(robot)
    plain_off = _kinect(4, materials=False).capture(robot)
    np.testing.assert_array_equal(off.depth, plain.depth)
    np.testing.assert_array_equal(plain_off.depth, plain.depth)
    # The noise is the same stream as before (noise=False: the range-limited truth).
    exact = _kinect(4, noise=False).capture(robot)
    np.testing.assert_array_equal(np.isnan(exact.depth), np.isnan(plain.truth.depth))


@pytest.mark.pybullet
@pytest.mark.render
def test_material_effects_are_deterministic_with_the_seed(robot) -> None:  # type: ignore[no-untyped-def]
    robot.load_scene(_scene(_with(CYLINDER, material="transparent"), _with(BLOCK, material="specular")))
    a = _kinect(5).capture(robot)
    b = _kinect(5).capture(robot)
    c = _kinect(6).capture(robot)
    np.testing.assert_array_equal(a.depth, b.depth)
    pixels = _body_mask(a.truth, "cyl")
    assert not np.array_equal(np.isnan(a.depth[pixels]), np.isnan(c.depth[pixels]))
