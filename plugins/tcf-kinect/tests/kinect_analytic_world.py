"""An exact ray-casting renderer of a SceneSpec's boxes, for testing the Kinect without an engine.

It implements the rendering half of :class:`tcf.interfaces.robot.RobotBackend` (``load_scene``,
``render``, ``object_poses``, ``close``): the table (a solid block whose top is at
``table.height``), the bin (floor and four walls) and box objects, all in ``world`` (m), as
oriented boxes intersected analytically with each pixel's ray. Depth is the exact z-depth in
the camera frame (m), so the sensor's geometry and noise can be checked against closed-form
truth. No arm: it is not a robot backend for anything else.
"""

from __future__ import annotations

import numpy as np

from tcf.camera import CameraSpec, RenderedFrame
from tcf.errors import SceneError
from tcf.pose import Pose
from tcf.scenes.spec import ObjectSpec, SceneSpec


class _Box:
    """An oriented box: pose ``world`` <- box (centre), full edge lengths (m), colour, body id."""

    def __init__(self, pose: Pose, size: np.ndarray, rgba: list[float], body: int) -> None:
        self.pose = pose
        self.half = np.asarray(size, float) / 2.0
        self.rgb = (np.clip(np.asarray(rgba[:3], float), 0.0, 1.0) * 255).astype(np.uint8)
        self.body = body

    def intersect(self, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
        """Ray parameters (N,) of the first entry of rays ``origin + s * dirs[:, i]`` (world; dirs
        is (3, N)), inf if missed: the slab method in the box frame."""
        r = self.pose.rotation
        o = r.T @ (origin - self.pose.translation)
        d = r.T @ dirs
        d[np.abs(d) < 1e-12] = 1e-12  # a ray parallel to a slab: huge, not NaN, parameters
        t_near = np.full(d.shape[1], -np.inf)
        t_far = np.full(d.shape[1], np.inf)
        for i in range(3):
            inv = 1.0 / d[i]
            t1 = (-self.half[i] - o[i]) * inv
            t2 = (self.half[i] - o[i]) * inv
            np.maximum(t_near, np.minimum(t1, t2), out=t_near)
            np.minimum(t_far, np.maximum(t1, t2), out=t_far)
        hit = (t_far >= t_near) & (t_near > 0.0)
        return np.where(hit, t_near, np.inf)


class AnalyticWorld:
    """Ray-cast rendering of the table, the bin and box objects of a scene (see the module doc)."""

    def __init__(self) -> None:
        self._boxes: list[_Box] = []
        self._names: dict[int, str] = {}
        self._poses: dict[str, Pose] = {}
        # The world is static, so a camera's frame is rendered once per scene (key -> frame).
        self._cache: dict[tuple, RenderedFrame] = {}

    def load_scene(self, scene: SceneSpec) -> None:
        """Build the boxes of ``scene`` (replacing the previous scene)."""
        t = scene.table
        boxes = [
            _Box(
                Pose(np.eye(3), [t.center[0], t.center[1], t.height - t.thickness / 2.0]),
                np.array([t.size[0], t.size[1], t.thickness]),
                list(t.color),
                0,
            )
        ]
        names = {0: "table"}
        b = scene.bin
        sx, sy, depth = b.size
        floor_z = b.rim_height - depth
        cx, cy = b.center
        wall = b.wall
        bin_parts = [
            ([cx, cy, floor_z + wall / 2], [sx, sy, wall]),
            ([cx - sx / 2 + wall / 2, cy, floor_z + depth / 2], [wall, sy, depth]),
            ([cx + sx / 2 - wall / 2, cy, floor_z + depth / 2], [wall, sy, depth]),
            ([cx, cy - sy / 2 + wall / 2, floor_z + depth / 2], [sx, wall, depth]),
            ([cx, cy + sy / 2 - wall / 2, floor_z + depth / 2], [sx, wall, depth]),
        ]
        for centre, size in bin_parts:
            boxes.append(_Box(Pose(np.eye(3), centre), np.array(size), list(b.color), 1))
        names[1] = "bin"
        self._poses = {}
        for i, obj in enumerate(scene.objects, start=2):
            boxes.append(self._object_box(obj, i))
            names[i] = obj.name
            self._poses[obj.name] = Pose.from_rpy(obj.position, obj.rpy, "world", obj.name)
        self._boxes, self._names = boxes, names
        self._cache = {}

    @staticmethod
    def _object_box(obj: ObjectSpec, body: int) -> _Box:
        if obj.shape != "box":
            raise SceneError(f"AnalyticWorld renders boxes only, object {obj.name} is a {obj.shape}")
        return _Box(Pose.from_rpy(obj.position, obj.rpy), np.array(obj.size), list(obj.color), body)

    def object_poses(self) -> dict[str, Pose]:
        """The objects' poses (``world`` <- object), by name."""
        return dict(self._poses)

    def render(self, camera: CameraSpec) -> RenderedFrame:
        """Exact z-depth (m, NaN where no box is hit or beyond the clip range), flat colours, body ids."""
        key = (camera.intrinsics, camera.pose.matrix.tobytes(), camera.near, camera.far)
        if key not in self._cache:
            self._cache[key] = self._cast(camera)
        f = self._cache[key]
        # Fresh arrays: a caller may modify what it gets.
        return RenderedFrame(f.rgb.copy(), f.depth.copy(), f.segmentation.copy(), dict(f.body_names), camera)

    def _cast(self, camera: CameraSpec) -> RenderedFrame:
        k = camera.intrinsics
        u, v = np.meshgrid(np.arange(k.width, dtype=float), np.arange(k.height, dtype=float))
        rays_cam = np.stack([(u - k.cx) / k.fx, (v - k.cy) / k.fy, np.ones_like(u)], axis=-1).reshape(-1, 3)
        # With the camera-frame ray's z component 1, the ray parameter is the z-depth.
        dirs = camera.pose.rotation @ rays_cam.T  # (3, N) in world
        origin = camera.pose.translation
        best = np.full(dirs.shape[1], np.inf)
        seg = np.full(dirs.shape[1], -1, dtype=np.int32)
        rgb = np.zeros((dirs.shape[1], 3), dtype=np.uint8)
        for box in self._boxes:
            s = box.intersect(origin, dirs)
            closer = s < best
            best[closer] = s[closer]
            seg[closer] = box.body
            rgb[closer] = box.rgb
        clipped = ~((best >= camera.near) & (best <= camera.far))
        best[clipped] = np.nan
        seg[clipped] = -1
        rgb[clipped] = 0
        shape = (k.height, k.width)
        return RenderedFrame(
            rgb=rgb.reshape(*shape, 3),
            depth=best.reshape(shape).astype(np.float32),
            segmentation=seg.reshape(shape),
            body_names=dict(self._names),
            camera=camera,
        )

    def close(self) -> None:
        """Nothing to release."""
