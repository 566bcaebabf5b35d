"""Layered TinyRenderer pictures: the fixed bodies drawn once per camera, the moving ones per picture.

TinyRenderer (PyBullet's CPU rasteriser) pays per pixel of every triangle's screen box and per
triangle. In the Kinect's 640x480 view of a 5-object clutter the table top alone costs 47 of
the picture's 82 ms of CPU, the Panda's visual meshes (about 60k triangles) 20 ms although at
home only its base is in view, and the objects, the bin and the fixed cost of a picture the
rest (``docs/results.md``, "Decision latency").

Its z-buffer keeps, per pixel, the nearest fragment of all the bodies drawn. That decomposes:
the picture of every body is, pixel by pixel, the nearer of the picture of the *fixed* bodies
(the static layer: the table, the bin and the arm's base, which never move) and the picture of
the others (the dynamic layer: the objects and the arm's moving links). With shadows off a
fragment's colour depends only on its own triangle and the light, so the composite is the same
picture, bit for bit, with one exception handled: PyBullet returns TinyRenderer's internal
depth converted to OpenGL depth by a float formula that is not monotonic, so where the two
layers' fragments come within :data:`TIE_ULPS` float32 steps of each other (an object's edge
touching the table) the returned depths cannot say which one TinyRenderer kept; such a picture
is drawn whole. ``tests/test_pybullet_layers.py`` compares layered and full pictures over
clutter, packed, mesh and material scenes and arm poses in view.

:class:`LayeredRenderer` therefore renders the static layer of a camera the first time it is
asked for (that picture costs one extra fixed cost of a TinyRenderer call, about 7 ms), keeps
it while the fixed bodies keep their poses and colours, and per picture renders only the
dynamic layer (a full picture at a near tie: 18 to 30 % of the Kinect's pictures in the
decision benchmark's episodes). A body is left out of a picture by giving its visual shapes
alpha 0 (TinyRenderer skips those) and its colour back after. An arm link whose visual mesh's
bounding box lies outside the camera's view is left out of every picture: it draws no pixel.

Frames and units: the meshes' bounds are in the URDF link frame (m); cameras are PyBullet's
OpenGL view and projection matrices (row-major 4x4 numpy here, column-major lists to PyBullet).
"""

from __future__ import annotations

import functools
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as p

from tcf.errors import TcfError
from tcf.pose import Pose
from tcf.scenes.geometry import mesh_vertices

#: Pixels of margin around the image when deciding that a link is out of view: TinyRenderer
#: samples pixel centres at integer screen coordinates in float32, so a box that ends within a
#: pixel of the border might still cover one.
VIEW_MARGIN_PX = 4.0
#: PyBullet returns TinyRenderer's depth converted to OpenGL depth in float32 by a formula whose
#: roundings are not monotonic: two fragments whose internal depths are in one order can come out
#: in the other when their returned depths are up to 3 float32 steps apart (measured with the
#: formula of PyBullet's TinyRendererVisualShapeConverter::copyCameraImageData at the Kinect's
#: clip planes); at this many steps or fewer the layers cannot say which fragment was drawn.
TIE_ULPS = 4
#: Static layers kept (one per camera: resolution, view, projection, light); 3.7 MB each at 640x480.
MAX_CACHED_CAMERAS = 8


@functools.lru_cache(maxsize=64)
def mesh_bounds(path: str) -> tuple[tuple[float, ...], tuple[float, ...]] | None:
    """(min, max) corners (mesh units) of the vertices of the .obj or .stl file ``path``; None when
    it cannot be read (the caller then never leaves its link out)."""
    try:
        verts = mesh_vertices(Path(path))
    except (OSError, TcfError):
        return None
    return tuple(verts.min(axis=0)), tuple(verts.max(axis=0))


def shape_corners(shape: tuple) -> np.ndarray | None:
    """(8, 3) corners (m, URDF link frame) of a box around one entry of ``p.getVisualShapeData``;
    None when its geometry is unknown (a mesh file that is not .obj or .stl, a height field, ...)."""
    geom, dims, filename, pos, orn = shape[2], shape[3], shape[4], shape[5], shape[6]
    if geom == p.GEOM_MESH:
        name = filename.decode(errors="replace") if isinstance(filename, bytes) else str(filename)
        bounds = mesh_bounds(name)
        if bounds is None:
            return None
        scale = np.asarray(dims[:3], float)
        a, b = np.asarray(bounds[0]) * scale, np.asarray(bounds[1]) * scale
        lo, hi = np.minimum(a, b), np.maximum(a, b)
    elif geom in (p.GEOM_BOX, p.GEOM_SPHERE, p.GEOM_CYLINDER, p.GEOM_CAPSULE):
        # A cube of half-side the sum of the reported dimensions (extents, radius, length),
        # larger than the primitive whichever way PyBullet reports them.
        hi = np.full(3, float(np.sum(np.abs(np.asarray(dims[:3], float)))))
        lo = -hi
    else:
        return None
    signs = np.array([[sx, sy, sz] for sx in (0, 1) for sy in (0, 1) for sz in (0, 1)], dtype=float)
    corners = lo + signs * (hi - lo)
    return Pose.from_quat(pos, orn).apply(corners)


def outside_view(clip: np.ndarray, width: int, height: int, starts: np.ndarray | None = None,
                 margin_px: float = VIEW_MARGIN_PX) -> np.ndarray:
    """Per box, whether all its points lie beyond one side of the view: behind the camera, or more
    than ``margin_px`` pixels left, right, above or below the image.

    ``clip``: (M, 4) clip coordinates of the boxes' points, box ``k`` from row ``starts[k]`` to
    the next start (one box when ``starts`` is None). Each side is a half-space in clip space: a
    body inside a box whose corners all lie in one has no fragment in the picture.
    """
    x, y, w = clip[:, 0], clip[:, 1], clip[:, 3]
    ax = 1.0 + 2.0 * margin_px / width
    ay = 1.0 + 2.0 * margin_px / height
    beyond = np.stack([w <= 0.0, x < -ax * w, x > ax * w, y < -ay * w, y > ay * w])  # (5 sides, M)
    starts = np.zeros(1, dtype=np.intp) if starts is None else np.asarray(starts, dtype=np.intp)
    return np.logical_and.reduceat(beyond, starts, axis=1).any(axis=0)


@dataclass
class _Picture:
    """One TinyRenderer output: (H, W, 3) uint8 RGB, (H, W) float32 OpenGL depth in [0, 1], (H, W)
    int32 body ids (-1: nothing)."""

    rgb: np.ndarray
    zbuf: np.ndarray
    seg: np.ndarray


def composite(static: _Picture, dynamic: _Picture) -> _Picture | None:
    """The picture of both layers' bodies: per pixel the nearer fragment.

    None when a pixel has fragments of both layers within :data:`TIE_ULPS` float32 steps of each
    other: there PyBullet's depth conversion may have inverted TinyRenderer's order, so only a
    full picture tells which one it drew.
    """
    d_seg = dynamic.seg.reshape(-1)
    idx = np.flatnonzero(d_seg >= 0)  # the dynamic layer's fragments
    d_z, s_z = dynamic.zbuf.reshape(-1)[idx], static.zbuf.reshape(-1)[idx]
    s_seg = static.seg.reshape(-1)[idx]
    # Depths in [0, 1]: their bit patterns order as the values, one apart per float32 step.
    steps = np.abs(d_z.view(np.int32).astype(np.int64) - s_z.view(np.int32))
    if np.any((s_seg >= 0) & (steps <= TIE_ULPS)):
        return None
    take = idx[(d_z < s_z) | (s_seg < 0)]  # nearer, or where the static layer drew nothing
    rgb, zbuf, seg = static.rgb.copy(), static.zbuf.copy(), static.seg.copy()
    rgb.reshape(-1, 3)[take] = dynamic.rgb.reshape(-1, 3)[take]
    zbuf.reshape(-1)[take] = dynamic.zbuf.reshape(-1)[take]
    seg.reshape(-1)[take] = d_seg[take]
    return _Picture(rgb, zbuf, seg)


class LayeredRenderer:
    """TinyRenderer pictures of one PyBullet client, drawn in layers (see the module docstring).

    ``static_bodies()`` (called per picture) names the fixed bodies: (body id, link index)
    pairs whose pose never changes while the scene is loaded (the table, the bin, the arm's
    base link). ``robot`` is the arm's body id: its links are left out of pictures they are not
    in. :meth:`invalidate` drops every static layer (a new world).
    """

    def __init__(self, client: int, robot: int, static_bodies: Any) -> None:
        self._c = {"physicsClientId": client}
        self.robot = robot
        self.static_bodies = static_bodies
        self._layers: OrderedDict[tuple, tuple[tuple, _Picture]] = OrderedDict()
        self._link_corners: dict[int, np.ndarray | None] | None = None
        self.stats = {"full": 0, "static": 0, "dynamic": 0}  # pictures drawn, by kind

    def invalidate(self) -> None:
        """Forget the static layers and the arm's link boxes (the world was rebuilt)."""
        self._layers.clear()
        self._link_corners = None

    # --- the bodies --------------------------------------------------------------------
    def _shapes(self, body: int) -> dict[int, list[tuple]]:
        """link index -> its entries of ``p.getVisualShapeData``."""
        out: dict[int, list[tuple]] = {}
        for shape in p.getVisualShapeData(body, **self._c):
            out.setdefault(int(shape[1]), []).append(shape)
        return out

    def _arm_links_out_of_view(self, mvp: np.ndarray, width: int, height: int) -> set[int]:
        """The arm's links (index >= 0) whose visual boxes lie outside the view."""
        if self._link_corners is None:
            self._link_corners = {}
            for link, shapes in self._shapes(self.robot).items():
                if link < 0:
                    continue
                boxes = [shape_corners(s) for s in shapes]
                self._link_corners[link] = None if any(b is None for b in boxes) else np.vstack(boxes)
        links = [k for k, v in self._link_corners.items() if v is not None]
        if not links:
            return set()
        states = p.getLinkStates(self.robot, links, computeForwardKinematics=True, **self._c)
        # world <- URDF link frame per link (PyBullet's matrix of the quaternion: cheaper than a Pose)
        rotations = np.array([p.getMatrixFromQuaternion(s[5]) for s in states], float).reshape(-1, 3, 3)
        origins = np.array([s[4] for s in states], float)
        corners = np.concatenate([self._link_corners[link] @ rotation.T + origin
                                  for link, rotation, origin in zip(links, rotations, origins)])
        starts = np.cumsum([0] + [len(self._link_corners[link]) for link in links[:-1]])
        out = outside_view(corners @ mvp[:, :3].T + mvp[:, 3], width, height, starts)
        return {link for link, beyond in zip(links, out) if beyond}

    def _set_alpha(self, body: int, links: dict[int, list[tuple]], visible: bool) -> None:
        """Hide (alpha 0) or restore the colour of each link of ``links`` (its shapes share one colour)."""
        for link, shapes in links.items():
            rgba = list(shapes[0][7])
            if not visible:
                rgba[3] = 0.0
            p.changeVisualShape(body, link, rgbaColor=rgba, **self._c)

    @staticmethod
    def _drawn(links: dict[int, list[tuple]]) -> dict[int, list[tuple]] | None:
        """The links of ``links`` that draw something (alpha > 0); None when one of those cannot be
        hidden and restored exactly (its shapes report different colours: PyBullet sets one per link)."""
        out = {}
        for link, shapes in links.items():
            colours = {tuple(s[7]) for s in shapes}
            if len(colours) > 1:
                return None
            if shapes[0][7][3] != 0.0:
                out[link] = shapes
        return out

    # --- pictures ------------------------------------------------------------------------
    def _draw(self, width: int, height: int, view: list[float], proj: list[float], kwargs: dict,
              hidden: dict[int, dict[int, list[tuple]]]) -> _Picture:
        """One ``p.getCameraImage`` with the links of ``hidden`` (body -> link -> shapes) left out."""
        try:
            for body, links in hidden.items():
                self._set_alpha(body, links, False)
            _, _, rgba, zbuf, seg = p.getCameraImage(width, height, viewMatrix=view, projectionMatrix=proj,
                                                    renderer=p.ER_TINY_RENDERER, **kwargs, **self._c)
        finally:
            for body, links in hidden.items():
                self._set_alpha(body, links, True)
        import cv2  # tcf's dependency; dropping the alpha channel is 40x faster than numpy's strided copy

        return _Picture(cv2.cvtColor(np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4), cv2.COLOR_RGBA2RGB),
                        np.asarray(zbuf, dtype=np.float32).reshape(height, width),
                        np.asarray(seg, dtype=np.int32).reshape(height, width))

    def render(self, width: int, height: int, view: np.ndarray, proj: np.ndarray, shadow: bool,
               light_direction: list[float] | None) -> _Picture:
        """The picture of every body for the OpenGL ``view`` and ``proj`` (row-major 4x4), with
        PyBullet's ``shadow`` and ``lightDirection``; the same as one ``p.getCameraImage``."""
        kwargs: dict[str, Any] = {"shadow": int(shadow)}
        if light_direction is not None:
            kwargs["lightDirection"] = [float(v) for v in light_direction]
        view_list = view.T.reshape(-1).tolist()  # column-major
        proj_list = proj.T.reshape(-1).tolist()
        arm = self._shapes(self.robot)
        unseen = self._arm_links_out_of_view(proj @ view, width, height)
        out_of_view = {}
        for link in unseen:  # each on its own: one that cannot be hidden is drawn (it adds no pixel)
            drawn = self._drawn({link: arm[link]}) if link in arm else None
            out_of_view.update(drawn or {})
        layers = None if shadow else self._layers_of(arm)
        if layers is None:
            # Shadows: a fragment's colour depends on every body (the shadow map); no layers.
            self.stats["full"] += 1
            return self._draw(width, height, view_list, proj_list, kwargs, {self.robot: out_of_view})
        static, dynamic = layers
        key = (width, height, tuple(view_list), tuple(proj_list), tuple(sorted(kwargs.items(), key=str)))
        signature = tuple((b, p.getBasePositionAndOrientation(b, **self._c),
                           tuple((k, s[3], s[5], s[6], s[7]) for k, shapes in links.items() for s in shapes))
                          for b, links in static.items())
        cached = self._layers.get(key)
        if cached is None or cached[0] != signature:
            self.stats["static"] += 1
            cached = (signature, self._draw(width, height, view_list, proj_list, kwargs, dynamic))
            self._layers[key] = cached
            while len(self._layers) > MAX_CACHED_CAMERAS:
                self._layers.popitem(last=False)
        self._layers.move_to_end(key)
        hide = dict(static)
        hide[self.robot] = {**static.get(self.robot, {}), **out_of_view}
        self.stats["dynamic"] += 1
        picture = composite(cached[1], self._draw(width, height, view_list, proj_list, kwargs, hide))
        if picture is None:  # a near tie between the layers: one full picture decides
            self.stats["full"] += 1
            picture = self._draw(width, height, view_list, proj_list, kwargs, {self.robot: out_of_view})
        return picture

    def _layers_of(self, arm: dict[int, list[tuple]]) -> tuple[dict, dict] | None:
        """(static, dynamic): body -> link -> shapes of the drawn links of each layer; None when a
        drawn link cannot be hidden exactly (then every picture is drawn whole)."""
        fixed = set(self.static_bodies())
        static: dict[int, dict[int, list[tuple]]] = {}
        dynamic: dict[int, dict[int, list[tuple]]] = {}
        for i in range(p.getNumBodies(**self._c)):
            body = p.getBodyUniqueId(i, **self._c)
            links = arm if body == self.robot else self._shapes(body)
            for layer, part in ((static, {k: v for k, v in links.items() if (body, k) in fixed}),
                                (dynamic, {k: v for k, v in links.items() if (body, k) not in fixed})):
                drawn = self._drawn(part)
                if drawn is None:
                    return None
                if drawn:
                    layer[body] = drawn
        return static, dynamic
