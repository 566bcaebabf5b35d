"""The simulated Kinect: render through the robot backend, apply the material effects
(:mod:`tcf_kinect.materials`) and the Kinect noise (:mod:`tcf_kinect.noise`), back-project to ``world``.

Frames: the camera pose is ``world`` <- ``cfg.name`` (an OpenCV camera frame: x right, y down,
z forward); depths are z-depths in that frame (m); the returned cloud is in ``world`` (m).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from tcf.camera import CameraSpec, Intrinsics, RenderedFrame, cloud_from_depth
from tcf.errors import ConfigError, SensorError, TcfError
from tcf.interfaces.robot import RobotBackend
from tcf.interfaces.sensor import Capture
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.timeouts import deadline
from tcf_kinect.config import KinectConfig
from tcf_kinect.materials import (
    MATERIAL_MODES,
    apply_transparency,
    body_far_depth,
    depth_behind,
    material_mask,
    specular_dropout,
    table_plane_depth,
)
from tcf_kinect.noise import apply_kinect_noise, edge_dropout

# Mixed with the run's seed so the sensor's noise stream is independent of the other seeded
# parts of a run (ASCII "KINECT").
SENSOR_SEED_TAG = 0x4B494E454354


def _check_config(cfg: KinectConfig) -> None:
    """Raise :class:`ConfigError` naming the ``sensor.*`` key of an impossible value."""
    problems = []
    if cfg.width <= 0 or cfg.height <= 0:
        problems.append(f"sensor.width/height must be positive, got {cfg.width}x{cfg.height}")
    for key in ("fov_deg", "fov_vertical_deg"):
        if not 0.0 < getattr(cfg, key) < 180.0:
            problems.append(f"sensor.{key} must be in (0, 180) degrees, got {getattr(cfg, key)}")
    for key in ("position", "look_at", "up"):
        if len(getattr(cfg, key)) != 3:
            problems.append(f"sensor.{key} must have 3 values (x, y, z in world, m)")
    if not 0.0 <= cfg.min_range < cfg.max_range:
        problems.append(f"sensor.min_range < sensor.max_range is required, got {cfg.min_range}, {cfg.max_range}")
    if not 0.0 < cfg.clip_near < cfg.clip_far:
        problems.append(f"0 < sensor.clip_near < sensor.clip_far is required, got {cfg.clip_near}, {cfg.clip_far}")
    if not cfg.render_timeout > 0:
        problems.append(f"sensor.render_timeout must be positive (s), got {cfg.render_timeout}")
    if cfg.baseline <= 0 or cfg.disparity_step_px <= 0:
        problems.append("sensor.baseline and sensor.disparity_step_px must be positive")
    if not 0.0 <= cfg.edge_dropout_prob <= 1.0:
        problems.append(f"sensor.edge_dropout_prob must be in [0, 1], got {cfg.edge_dropout_prob}")
    if cfg.projector_side not in (-1, 1):
        problems.append(f"sensor.projector_side must be 1 or -1, got {cfg.projector_side}")
    if cfg.transparent_mode not in MATERIAL_MODES:
        problems.append(f"sensor.transparent_mode must be one of {', '.join(MATERIAL_MODES)}, got {cfg.transparent_mode!r}")
    if not 0.0 <= cfg.transparent_invalid_prob <= 1.0:
        problems.append(f"sensor.transparent_invalid_prob must be in [0, 1], got {cfg.transparent_invalid_prob}")
    if cfg.transparent_clip_margin < 0 or cfg.transparent_mesh_depth <= 0:
        problems.append("sensor.transparent_clip_margin must be >= 0 and sensor.transparent_mesh_depth > 0 (m)")
    if not 0.0 <= cfg.specular_lobe_deg <= 180.0 or not 0.0 < cfg.specular_max_incidence_deg <= 90.0:
        problems.append("sensor.specular_lobe_deg must be in [0, 180] and sensor.specular_max_incidence_deg in (0, 90] degrees")
    if problems:
        raise ConfigError("invalid kinect config: " + "; ".join(problems), "fix the sensor.* values named")


def mount_pose(cfg: KinectConfig) -> Pose:
    """The camera pose ``world`` <- ``cfg.name`` (OpenCV frame) at ``cfg.position`` looking at
    ``cfg.look_at``, the image's up direction (-y) as close to ``cfg.up`` as the view allows."""
    try:
        return Pose.look_at(cfg.position, cfg.look_at, cfg.up, frame="world", child=cfg.name)
    except ValueError as exc:
        raise ConfigError(f"invalid kinect mount pose: {exc}", "make sensor.look_at differ from sensor.position") from exc


class KinectSensor:
    """A Kinect v1 at a fixed pose in ``world``; satisfies :class:`tcf.interfaces.sensor.DepthSensor`.

    Attributes:
        config: the parameters.
        intrinsics: the depth camera's pinhole intrinsics (pixels).
        pose: ``world`` <- camera (OpenCV frame named ``config.name``).
        camera: the :class:`CameraSpec` it asks the robot backend to render.
        rng: the generator every noise draw comes from.
    """

    def __init__(self, cfg: KinectConfig, rng: np.random.Generator) -> None:
        _check_config(cfg)
        self.config = cfg
        self.rng = rng
        self.intrinsics = Intrinsics.from_fov(cfg.width, cfg.height, cfg.fov_deg, cfg.fov_vertical_deg)
        self.pose = mount_pose(cfg)
        self.camera = CameraSpec(self.intrinsics, self.pose, near=cfg.clip_near, far=cfg.clip_far, name=cfg.name)

    @property
    def depth_range(self) -> tuple[float, float]:
        """The z-depths (m, camera frame) the sensor can measure: (min_range, max_range)."""
        return (self.config.min_range, self.config.max_range)

    @property
    def noisy(self) -> bool:
        """Whether captures may carry random draws (different seeds, different clouds): the noise
        model, or transparent pixels drawn invalid (only in scenes with a transparent body)."""
        c = self.config
        return bool(c.noise) or (c.materials and c.transparent_mode == "see_through" and c.transparent_invalid_prob > 0)

    @property
    def projector_position(self) -> np.ndarray:
        """The IR projector's position (m) in the camera frame: ``baseline`` along ``projector_side`` * x."""
        return np.array([self.config.projector_side * self.config.baseline, 0.0, 0.0])

    def measure(self, frame: RenderedFrame, depth: np.ndarray | None = None) -> np.ndarray:
        """The measured (H, W) float32 z-depth (m, NaN invalid): the noise model applied to
        ``depth`` (m; by default the frame's true depth, without material effects)."""
        true = frame.depth if depth is None else depth
        return apply_kinect_noise(true, self.rng, self.config, self.intrinsics.fx)

    def _render(self, robot: RobotBackend, camera: CameraSpec) -> RenderedFrame:
        """``robot.render(camera)`` within ``sensor.render_timeout`` (else :class:`TimeLimitError`),
        an engine's own exception turned into a :class:`SensorError`."""
        try:
            with deadline(self.config.render_timeout, what=f"kinect: robot.render of camera {camera.name!r}",
                          key="sensor.render_timeout"):
                return robot.render(camera)
        except TcfError:  # already names the problem and its fix (e.g. a RobotError)
            raise
        except Exception as exc:  # an engine's own exception: say which part failed, keep the cause
            raise SensorError(
                f"kinect: the robot backend failed to render ({type(exc).__name__}: {exc})",
                "check the robot backend's renderer (see `tcf-plugins`)",
            ) from exc

    def material_effects(self, robot: RobotBackend, frame: RenderedFrame) -> tuple[np.ndarray, np.ndarray]:
        """The material effects of :mod:`tcf_kinect.materials` on a rendered frame.

        Returns ``(depth, invalid)``: the (H, W) float32 z-depth (m) of the surfaces the
        projector's light reaches and the IR camera measures (``frame.depth`` with see-through
        transparent bodies replaced by what lies behind them), which the noise model then
        acts on (its edges and shadows follow it), and the (H, W) bool pixels that read nothing
        whatever the noise (transparent pixels in ``invalid`` mode or drawn invalid in
        ``see_through`` mode, specular highlights and grazing specular surfaces). In
        ``invalid`` mode the transparent pixels are NaN in ``depth`` (a hole for the noise model).

        Only with ``config.materials`` and a frame that reports ``body_materials``; a
        see-through transparent body costs one more render through ``robot`` per body.
        Random draws (only when a transparent pixel is seen through): one uniform per pixel.
        """
        cfg = self.config
        depth = np.asarray(frame.depth, dtype=np.float32)
        invalid = np.zeros(depth.shape, dtype=bool)
        if not cfg.materials or not frame.body_materials:
            return depth, invalid
        out = depth
        transparent = material_mask(frame.segmentation, frame.body_materials, "transparent") & np.isfinite(depth)
        if transparent.any() and cfg.transparent_mode == "see_through":
            behind = self._depth_behind(robot, frame, transparent)
            out = apply_transparency(depth, transparent, behind)
            if cfg.transparent_invalid_prob > 0:
                invalid |= edge_dropout(transparent, cfg.transparent_invalid_prob, self.rng)
        elif transparent.any() and cfg.transparent_mode == "invalid":
            # Nothing is measured there: for the noise model a hole (its border erodes).
            out = apply_transparency(depth, transparent, np.full(depth.shape, np.nan, dtype=np.float32))
        specular = material_mask(frame.segmentation, frame.body_materials, "specular")
        if cfg.specular and specular.any():
            invalid |= specular_dropout(depth, specular, self.intrinsics, self.projector_position,
                                        cfg.specular_lobe_deg, cfg.specular_max_incidence_deg)
        return out, invalid

    def _depth_behind(self, robot: RobotBackend, frame: RenderedFrame, transparent: np.ndarray) -> np.ndarray:
        """(H, W) z-depth (m) of the first surface behind the transparent bodies, at their pixels.

        Per transparent body: a render with the near clip plane ``transparent_clip_margin``
        behind the body's bounding box (from the scene's spec and the backend's current pose),
        and the table plane of the loaded scene (:func:`tcf_kinect.materials.depth_behind`).
        """
        cfg = self.config
        depth = np.asarray(frame.depth, dtype=np.float32)
        behind = np.full(depth.shape, np.nan, dtype=np.float32)
        scene = getattr(robot, "scene", None)
        table_depth = table_plane_depth(self.camera, scene.table) if scene is not None else None
        specs = {o.name: o for o in scene.objects} if scene is not None else {}
        poses = robot.object_poses() if specs else {}
        for body in np.unique(frame.segmentation[transparent]).tolist():
            pixels = transparent & (frame.segmentation == body)
            name = frame.body_names.get(int(body), "")
            spec = specs.get(name)
            if spec is not None and spec.shape in ("box", "cylinder") and name in poses:
                far = body_far_depth(spec, poses[name], self.camera)
            else:  # a mesh (size = scale factors), the table or the bin: no box to bound it
                far = float(np.nanmax(depth[pixels])) + cfg.transparent_mesh_depth
            near = max(far + cfg.transparent_clip_margin, self.camera.near)
            if near < self.camera.far:
                peeled = self._render(robot, dataclasses.replace(self.camera, near=near))
                blocked = material_mask(peeled.segmentation, peeled.body_materials, "transparent")
                peeled_depth = np.asarray(peeled.depth, dtype=np.float32)
            else:  # nothing can lie beyond the far clip plane
                blocked = np.zeros(depth.shape, dtype=bool)
                peeled_depth = np.full(depth.shape, np.nan, dtype=np.float32)
            behind[pixels] = depth_behind(depth, peeled_depth, blocked, table_depth)[pixels]
        return behind

    def capture(self, robot: RobotBackend) -> Capture:
        """Render the scene through ``robot`` and return the measured organized cloud in ``world``."""
        t0 = time.perf_counter()
        frame = self._render(robot, self.camera)
        t1 = time.perf_counter()
        h, w = self.config.height, self.config.width
        if frame.depth.shape != (h, w) or frame.rgb.shape[:2] != (h, w):
            raise SensorError(
                f"kinect: the renderer returned depth {frame.depth.shape} and rgb {frame.rgb.shape} "
                f"for a {w}x{h} camera",
                "the robot backend's render() must honour CameraSpec.intrinsics width and height",
            )

        seen, unseen = self.material_effects(robot, frame)
        t2 = time.perf_counter()
        depth = self.measure(frame, seen)
        depth[unseen] = np.nan
        t3 = time.perf_counter()

        rgb = np.ascontiguousarray(frame.rgb[..., :3], dtype=np.uint8)
        cloud = cloud_from_depth(depth, rgb, self.camera)  # organized, in world, NaN where depth is
        t4 = time.perf_counter()
        return Capture(
            cloud=cloud,
            rgb=rgb,
            depth=depth,
            intrinsics=self.intrinsics,
            pose=self.pose,
            truth=frame,
            timings={"render": t1 - t0, "materials": t2 - t1, "noise": t3 - t2, "cloud": t4 - t3},
        )

    def __repr__(self) -> str:
        t = ", ".join(f"{v:.3f}" for v in self.pose.translation)
        fx, fy = self.intrinsics.fov_deg
        return (
            f"KinectSensor({self.config.width}x{self.config.height}, fov {fx:.1f}x{fy:.1f} deg, "
            f"at [{t}] m, noise={'on' if self.config.noise else 'off'})"
        )


def create(cfg: KinectConfig, ctx: BuildContext) -> KinectSensor:
    """The registry factory: a :class:`KinectSensor` whose noise is seeded from ``ctx.seed``."""
    seed = int(ctx.seed) if ctx is not None else 0
    if seed < 0:  # SeedSequence rejects negative entropy
        raise ConfigError(f"kinect: the seed must be a non-negative integer, got {seed}", "set seed=N with N >= 0")
    rng = np.random.default_rng(np.random.SeedSequence([seed, SENSOR_SEED_TAG]))
    return KinectSensor(cfg, rng)
