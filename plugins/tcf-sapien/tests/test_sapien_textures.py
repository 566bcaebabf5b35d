"""robot.textures: SAPIEN paints tcf.textures' procedural images (PyBullet's) on the scene bodies,
for stereo matching, without changing depth or segmentation."""

from __future__ import annotations

import numpy as np
import pytest
import sapien

from tcf.camera import CameraSpec, Intrinsics
from tcf.pose import Pose
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf.textures import TEXTURE_SPAN, body_texture
from tcf_sapien.backend import box_uvs, create, cylinder_uvs
from tcf_sapien.config import SapienConfig

pytestmark = [pytest.mark.sapien, pytest.mark.render]


def _scene() -> SceneSpec:
    box = ObjectSpec("o0", "box", [0.10, 0.06, 0.05], [0.55, 0.05, 0.025], [0.0, 0.0, 0.3], color=[0.8, 0.2, 0.2, 1.0])
    cyl = ObjectSpec("o1", "cylinder", [0.05, 0.05, 0.08], [0.45, -0.12, 0.04], color=[0.2, 0.3, 0.8, 1.0])
    return SceneSpec("textures", TableSpec(), BinSpec(), [box, cyl])


def _camera() -> CameraSpec:
    return CameraSpec(Intrinsics.from_fov(200, 150, 60.0, 47.0), Pose.look_at([0.85, -0.2, 0.7], [0.5, -0.03, 0.0]),
                      near=0.05, far=5.0)


def test_textures_change_colour_only(robot) -> None:
    """Textured (default) and flat pictures: the same depth and segmentation bit for bit, the same
    mean colour per body, and texture (local contrast) on the table and both objects."""
    robot.load_scene(_scene())
    textured = robot.render(_camera())
    flat_robot = create(SapienConfig(textures=False))
    try:
        flat_robot.load_scene(_scene())
        flat = flat_robot.render(_camera())
    finally:
        flat_robot.close()
    assert np.array_equal(textured.depth, flat.depth, equal_nan=True)
    assert np.array_equal(textured.segmentation, flat.segmentation)
    for body, name in textured.body_names.items():
        if name == "robot":
            continue
        mask = textured.segmentation == body
        assert mask.sum() > 100, name
        t, f = textured.rgb[mask].astype(float), flat.rgb[mask].astype(float)
        assert np.abs(t.mean(0) - f.mean(0)).max() < 8.0, f"{name}: mean colour {t.mean(0)} vs flat {f.mean(0)}"
        # Horizontal neighbours inside the body: what block matching sees (flat bodies have some
        # at their face edges, where the shading changes).
        inner = mask[:, 1:] & mask[:, :-1]
        grad = np.abs(np.diff(textured.rgb.astype(float).mean(2), axis=1))[inner]
        grad_flat = np.abs(np.diff(flat.rgb.astype(float).mean(2), axis=1))[inner]
        assert grad.mean() > 2.0 * grad_flat.mean() + 1.0, f"{name}: texture gradient {grad.mean():.2f}, flat {grad_flat.mean():.2f}"


def test_each_body_gets_the_shared_image(robot) -> None:
    """The base-colour texture of every body is tcf.textures' image of it, the one PyBullet loads."""
    scene = _scene()
    robot.load_scene(scene)
    c = robot.cfg
    extents = {"table": max(scene.table.size), "bin": max(scene.bin.size), "o0": 0.10, "o1": 0.08}
    colours = {"table": scene.table.color, "bin": scene.bin.color, "o0": scene.objects[0].color,
               "o1": scene.objects[1].color}
    world = robot.sapien_scene
    for name, extent in extents.items():
        entity = next(e for e in world.entities if e.name == name)
        visual = entity.find_component_by_type(sapien.render.RenderBodyComponent)
        want = body_texture(name, list(colours[name]), extent, seed=c.texture_seed, contrast=c.texture_contrast,
                            feature=c.texture_feature, texel=c.texture_texel, max_size=c.texture_max_size).image()
        for shape in visual.render_shapes:
            got = np.asarray(shape.material.base_color_texture.download())
            assert np.array_equal(got[..., :3], want), name
            assert np.all(got[..., 3] == 255)


def test_box_and_cylinder_texture_coordinates_keep_the_texel_rule() -> None:
    """TEXTURE_SPAN * extent metres span the image on every face, in both directions, and the
    faces of a box lie in distinct tiles of the image."""
    material = sapien.render.RenderMaterial()
    half, extent = np.array([0.05, 0.03, 0.025]), 0.1
    box = sapien.render.RenderShapeBox(half.astype(np.float32), material)
    verts, normals = np.asarray(box.get_vertices()), np.asarray(box.get_vertex_normal())
    uv = box_uvs(verts, normals, half, extent)
    assert uv.min() >= 0.0 and uv.max() <= 1.0
    tiles = set()
    for tri in np.asarray(box.get_triangles()):
        p, t = verts[tri] * half, uv[tri].astype(float)
        edges_m, edges_uv = p[1:] - p[0], t[1:] - t[0]
        # each edge's length in the image is its length on the body over TEXTURE_SPAN * extent
        assert np.allclose(np.linalg.norm(edges_uv, axis=1) * TEXTURE_SPAN * extent,
                           np.linalg.norm(edges_m, axis=1), atol=1e-6)
        tiles.add(tuple(np.floor(t.mean(0) * 4).astype(int)))
    assert len(tiles) == 6

    radius, half_length = 0.025, 0.04
    cyl = sapien.render.RenderShapeCylinder(radius, half_length, material)
    verts, normals = np.asarray(cyl.get_vertices()), np.asarray(cyl.get_vertex_normal())
    uv = cylinder_uvs(verts, normals, radius, half_length, extent)
    assert uv.min() >= 0.0 and uv.max() <= 1.0
    p = verts * [half_length, radius, radius]
    side = np.abs(normals[:, 0]) < 0.5
    # along the axis: metres over the span; around it: arc length (|angle|, mirrored) over the span
    assert np.allclose(uv[side, 1] * TEXTURE_SPAN * extent, p[side, 0] + extent / 2, atol=1e-6)
    arc = radius * np.abs(np.arctan2(p[side, 2], p[side, 1]))
    assert np.allclose(uv[side, 0] * TEXTURE_SPAN * extent, arc, atol=1e-6)
