"""Layered pictures (tcf_pybullet.layers) are the pictures of one full TinyRenderer call, bit for bit.

``PybulletRobot.render`` draws the table, the bin and the arm's base once per camera and per
picture only the rest, leaving out the arm links outside the view; here every picture it returns
is compared with one plain ``p.getCameraImage`` of the whole world (nothing hidden) on the same
camera: clutter and packed scenes, a mesh object, transparent and specular bodies, the arm at home
(out of view) and in random poses over the table (links partly in view), before and after the
objects moved. The renderer's counters show that the layers were used (not one full render each).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Iterator

import numpy as np
import pybullet as p
import pytest

from tcf.camera import CameraSpec, Intrinsics
from tcf.pose import Pose
from tcf.scenes.resolve import resolve_scene
from tcf.scenes.spec import ObjectSpec, SceneSpec
from tcf_pybullet.backend import PybulletRobot, create, linearize_depth, opengl_projection_matrix, opengl_view_matrix
from tcf_pybullet.config import PybulletConfig
from tcf_pybullet.layers import TIE_ULPS, _Picture, composite, outside_view

pytestmark = [pytest.mark.pybullet, pytest.mark.render]

#: The simulated Kinect's camera (tcf_kinect's defaults): 640x480 at the thesis's mount pose.
KINECT = CameraSpec(Intrinsics.from_fov(640, 480, 58.5, 46.6),
                    Pose.look_at([0.9014760, -0.0594, 0.725172], [0.52, 0.0, 0.0], [-1.0, 0.0, 0.0], child="kinect"),
                    near=0.05, far=6.0, name="kinect")
#: A wide view from the side that sees the whole arm.
OVERVIEW = CameraSpec(Intrinsics.from_fov(320, 240, 70.0, 55.0),
                      Pose.look_at([0.5, -1.4, 0.9], [0.4, 0.0, 0.3], [0.0, 0.0, 1.0], child="overview"),
                      near=0.05, far=6.0, name="overview")


def plain_render(robot: PybulletRobot, camera: CameraSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb, depth m, segmentation) of one ``p.getCameraImage`` of the whole world, converted as
    ``PybulletRobot.render`` converts its picture."""
    k = camera.intrinsics
    view = opengl_view_matrix(camera.pose)
    proj = opengl_projection_matrix(k.fx, k.fy, k.cx, k.cy, k.width, k.height, camera.near, camera.far)
    _, _, rgba, zbuf, seg = p.getCameraImage(k.width, k.height, viewMatrix=view.T.reshape(-1).tolist(),
                                             projectionMatrix=proj.T.reshape(-1).tolist(),
                                             renderer=p.ER_TINY_RENDERER, shadow=0,
                                             physicsClientId=robot.client_id)
    seg = np.asarray(seg, dtype=np.int32).reshape(k.height, k.width)
    zbuf = np.asarray(zbuf, dtype=np.float64).reshape(k.height, k.width)
    depth = linearize_depth(zbuf, camera.near, camera.far)
    depth[(seg < 0) | (zbuf >= 1.0)] = np.nan
    return np.asarray(rgba, dtype=np.uint8).reshape(k.height, k.width, 4)[..., :3], depth.astype(np.float32), seg


def assert_same_picture(robot: PybulletRobot, camera: CameraSpec) -> None:
    """``robot.render(camera)`` equals the plain full render, every pixel of rgb, depth and segmentation."""
    frame = robot.render(camera)
    rgb, depth, seg = plain_render(robot, camera)
    assert np.array_equal(frame.segmentation, seg), f"{int((frame.segmentation != seg).sum())} segmentation pixels differ"
    assert np.array_equal(frame.rgb, rgb), f"{int((frame.rgb != rgb).any(axis=-1).sum())} colour pixels differ"
    assert np.array_equal(frame.depth, depth, equal_nan=True)


def write_octahedron(path: Path) -> Path:
    """A closed unit octahedron mesh (.obj) centred on its origin."""
    verts = [(0.5, 0, 0), (-0.5, 0, 0), (0, 0.5, 0), (0, -0.5, 0), (0, 0, 0.5), (0, 0, -0.5)]
    faces = [(1, 3, 5), (3, 2, 5), (2, 4, 5), (4, 1, 5), (3, 1, 6), (2, 3, 6), (4, 2, 6), (1, 4, 6)]
    path.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in verts) + "".join(f"f {a} {b} {c}\n" for a, b, c in faces))
    return path


def scenes(tmp: Path) -> dict[str, SceneSpec]:
    """Scenes with every kind of body: generated clutter and packed tables, a mesh object, a
    transparent and a specular object (tcf_kinect's material effects render them again)."""
    clutter = resolve_scene({"generator": "clutter", "num_objects": 6, "seed": 3})
    packed = resolve_scene({"generator": "packed", "num_objects": 10, "seed": 1})
    mesh = ObjectSpec(name="gem", shape="mesh", mesh=str(write_octahedron(tmp / "gem.obj")), size=[0.06, 0.06, 0.06],
                      position=[0.47, 0.12, 0.03], color=[0.3, 0.7, 0.4, 1.0])
    objects = list(clutter.objects)
    materials = [dataclasses.replace(objects[0], material="transparent"),
                 dataclasses.replace(objects[1], material="specular")] + objects[2:]
    return {"clutter": clutter, "packed": packed,
            "mesh": dataclasses.replace(clutter, name="mesh", objects=objects[:3] + [mesh]),
            "materials": dataclasses.replace(clutter, name="materials", objects=materials)}


@pytest.fixture(scope="module")
def scene_set(tmp_path_factory: pytest.TempPathFactory) -> dict[str, SceneSpec]:
    return scenes(tmp_path_factory.mktemp("layers"))


@pytest.fixture(scope="module")
def world() -> Iterator[PybulletRobot]:
    """One PyBullet backend for the module; every test loads its own scene."""
    backend = create(PybulletConfig())
    yield backend
    backend.close()


@pytest.mark.parametrize("name", ["clutter", "packed", "mesh", "materials"])
def test_layered_pictures_equal_one_full_render(world: PybulletRobot, scene_set: dict[str, SceneSpec], name: str) -> None:
    world.load_scene(scene_set[name])
    peel = dataclasses.replace(KINECT, near=0.75, name="peel")  # tcf_kinect's render behind a transparent body
    for camera in (KINECT, OVERVIEW, peel):
        for _ in range(3):  # the static and the dynamic layer, then the dynamic one only
            assert_same_picture(world, camera)
    world.step(0.5)  # the objects settle a little further; the static layer stays
    assert_same_picture(world, KINECT)
    rng = np.random.default_rng(7)
    for _ in range(3):  # the arm over the table: some links in the Kinect's view, some not
        q = np.clip(world.arm.home + rng.normal(0.0, 0.5, 7), world.arm.lower, world.arm.upper)
        for j, qj in zip(world._arm_idx, q):
            p.resetJointState(world.robot_body, j, float(qj), physicsClientId=world.client_id)
        assert_same_picture(world, KINECT)
        assert_same_picture(world, OVERVIEW)
    stats = world._renderer.stats
    # the layers were used (a full picture only where two layers' fragments nearly tie)
    assert stats["static"] == 3 and stats["dynamic"] == 16 and stats["full"] <= 8, stats


def test_a_picture_leaves_every_colour_as_it_was(world: PybulletRobot, scene_set: dict[str, SceneSpec]) -> None:
    world.load_scene(scene_set["clutter"])
    c = {"physicsClientId": world.client_id}
    colours = lambda: [p.getVisualShapeData(p.getBodyUniqueId(i, **c), **c) for i in range(p.getNumBodies(**c))]  # noqa: E731
    before = colours()
    for _ in range(3):
        world.render(KINECT)
    assert colours() == before


def test_the_arm_at_home_is_left_out_of_the_kinect_picture(world: PybulletRobot, scene_set: dict[str, SceneSpec]) -> None:
    """At home every arm link but the base is out of the Kinect's view (tcf.loop captures there):
    none is drawn; the side view sees them all."""
    world.load_scene(scene_set["clutter"])
    world.render(KINECT)
    renderer = world._renderer
    k = KINECT.intrinsics
    mvp = opengl_projection_matrix(k.fx, k.fy, k.cx, k.cy, k.width, k.height, KINECT.near, KINECT.far) @ opengl_view_matrix(KINECT.pose)
    links = p.getNumJoints(world.robot_body, physicsClientId=world.client_id)
    assert renderer._arm_links_out_of_view(mvp, k.width, k.height) == set(range(links)) - {7, 11}  # 7, 11: no visual
    o = OVERVIEW.intrinsics
    mvp = opengl_projection_matrix(o.fx, o.fy, o.cx, o.cy, o.width, o.height, OVERVIEW.near, OVERVIEW.far) @ opengl_view_matrix(OVERVIEW.pose)
    assert renderer._arm_links_out_of_view(mvp, o.width, o.height) == set()


def test_shadows_are_drawn_whole() -> None:
    """With TinyRenderer's shadows a fragment's colour depends on every body: no layers."""
    backend = create(PybulletConfig(render_shadow=True))
    try:
        backend.load_scene(resolve_scene({"generator": "clutter", "num_objects": 3, "seed": 0}))
        for _ in range(3):
            backend.render(KINECT)
        assert backend._renderer.stats == {"full": 3, "static": 0, "dynamic": 0}
    finally:
        backend.close()


def test_composite_takes_the_nearer_fragment_and_leaves_near_ties_to_a_full_picture() -> None:
    """Per pixel the smaller OpenGL depth; None when both layers have a fragment at a pixel within
    TIE_ULPS float32 steps (PyBullet's depth conversion may have swapped their order)."""
    def picture(z: list[float], seg: list[int], value: int) -> _Picture:
        rgb = np.full((1, len(z), 3), value, dtype=np.uint8)
        return _Picture(rgb, np.asarray([z], dtype=np.float32), np.asarray([seg], dtype=np.int32))

    static = picture([0.5, 0.5, 1.0, 0.5], [1, 1, -1, 2], 10)
    dynamic = picture([0.4, 0.6, 0.7, 1.0], [3, 3, 4, -1], 20)
    out = composite(static, dynamic)
    assert out.seg.tolist() == [[3, 1, 4, 2]]
    assert out.zbuf[0].tolist() == pytest.approx([0.4, 0.5, 0.7, 0.5])
    assert out.rgb[0, :, 0].tolist() == [20, 10, 20, 10]
    near = np.float32(0.5).view(np.int32) + TIE_ULPS
    for z in (0.5, float(np.array(near, np.int32).view(np.float32))):  # a tie, and TIE_ULPS steps behind
        assert composite(static, picture([0.4, 0.6, 0.7, z], [3, 3, 4, 5], 20)) is None
    far = float(np.array(near + 1, np.int32).view(np.float32))
    assert composite(static, picture([0.4, 0.6, 0.7, far], [3, 3, 4, 5], 20)).seg.tolist() == [[3, 1, 4, 2]]


def test_outside_view_needs_every_corner_beyond_one_side() -> None:
    # clip coordinates (x, y, z, w) of a 100 x 100 image: |x|, |y| <= w is inside
    inside = np.array([[0.0, 0.0, 0.5, 1.0]])
    assert not outside_view(inside, 100, 100)
    boxes = np.array([[0.0, 0.0, 0.5, 1.0], [-1.2, 0.0, 0.5, 1.0], [-1.3, 0.2, 0.5, 1.0]])  # boxes of 1 and 2 points
    assert outside_view(boxes, 100, 100, starts=[0, 1]).tolist() == [False, True]
    left = np.array([[-1.2, 0.0, 0.5, 1.0], [-2.0, 3.0, 0.5, 1.0]])
    assert outside_view(left, 100, 100)
    straddling = np.array([[-1.2, 0.0, 0.5, 1.0], [1.2, 0.0, 0.5, 1.0]])  # left and right of the view: spans it
    assert not outside_view(straddling, 100, 100)
    within_margin = np.array([[-1.05, 0.0, 0.5, 1.0]])  # 2.5 px left of the image: kept (4 px margin)
    assert not outside_view(within_margin, 100, 100)
    behind = np.array([[0.0, 0.0, -0.5, -1.0], [0.1, 0.0, -0.2, -0.3]])
    assert outside_view(behind, 100, 100)


def opengl_depth(z_clip: np.ndarray, near: float, far: float) -> np.ndarray:
    """PyBullet's conversion of TinyRenderer's depth to the returned OpenGL depth, with its C types
    (TinyRendererVisualShapeConverter::copyCameraImageData: float numerator, double denominator,
    float result; the clip planes as the converter derives them from the float projection matrix)."""
    f32 = np.float32
    p10, p14 = f32(-(far + near) / (far - near)), f32(-2.0 * far * near / (far - near))
    n, f = f32(p14 / (p10 - f32(1))), f32(p14 / (p10 + f32(1)))
    num = f * (n + z_clip)
    den = (2.0 * np.float64(f)) * np.float64(n) + np.float64(f * z_clip) - np.float64(n * z_clip)
    return (np.float64(num) / den).astype(np.float32)


def test_the_tie_band_is_wider_than_the_depth_conversions_inversions() -> None:
    """Over every float32 clip depth of the Kinect's working range (0.5-1.2 m at its 0.05-6 m clip
    planes), two fragments in one order come out of PyBullet's conversion at most 3 float32 steps
    in the other order, inside composite's TIE_ULPS band (where a full picture decides)."""
    first, last = np.float32(0.4).view(np.int32), np.float32(1.2).view(np.int32)
    worst, running = 0, -1
    for start in range(int(first), int(last), 1 << 22):
        z = np.arange(start, min(start + (1 << 22), int(last)), dtype=np.int32).view(np.float32)
        y = opengl_depth(z, 0.05, 6.0).view(np.int32).astype(np.int64)
        peak = np.maximum.accumulate(np.maximum(y, running))  # the largest depth of any nearer fragment
        worst, running = max(worst, int((peak - y).max())), int(peak[-1])
    assert 0 < worst < TIE_ULPS, worst
