"""The simulated Kinect: render through the robot backend, add Kinect noise, back-project to ``world``.

Frames: the camera pose is ``world`` <- ``cfg.name`` (an OpenCV camera frame: x right, y down,
z forward); depths are z-depths in that frame (m); the returned cloud is in ``world`` (m).
"""

from __future__ import annotations

import time

import numpy as np

from tcf.camera import CameraSpec, Intrinsics, RenderedFrame, cloud_from_depth
from tcf.errors import ConfigError, SensorError, TcfError
from tcf.interfaces.robot import RobotBackend
from tcf.interfaces.sensor import Capture
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf_kinect.config import KinectConfig
from tcf_kinect.noise import apply_kinect_noise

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
    if cfg.baseline <= 0 or cfg.disparity_step_px <= 0:
        problems.append("sensor.baseline and sensor.disparity_step_px must be positive")
    if not 0.0 <= cfg.edge_dropout_prob <= 1.0:
        problems.append(f"sensor.edge_dropout_prob must be in [0, 1], got {cfg.edge_dropout_prob}")
    if cfg.projector_side not in (-1, 1):
        problems.append(f"sensor.projector_side must be 1 or -1, got {cfg.projector_side}")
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
        """Whether captures carry random noise (different seeds give different clouds)."""
        return bool(self.config.noise)

    def measure(self, frame: RenderedFrame) -> np.ndarray:
        """The measured (H, W) float32 z-depth (m, NaN invalid) for a rendered frame."""
        return apply_kinect_noise(frame.depth, self.rng, self.config, self.intrinsics.fx)

    def capture(self, robot: RobotBackend) -> Capture:
        """Render the scene through ``robot`` and return the measured organized cloud in ``world``."""
        t0 = time.perf_counter()
        try:
            frame = robot.render(self.camera)
        except TcfError:  # already names the problem and its fix (e.g. a RobotError)
            raise
        except Exception as exc:  # an engine's own exception: say which part failed, keep the cause
            raise SensorError(
                f"kinect: the robot backend failed to render ({type(exc).__name__}: {exc})",
                "check the robot backend's renderer (see `tcf-plugins`)",
            ) from exc
        t1 = time.perf_counter()
        h, w = self.config.height, self.config.width
        if frame.depth.shape != (h, w) or frame.rgb.shape[:2] != (h, w):
            raise SensorError(
                f"kinect: the renderer returned depth {frame.depth.shape} and rgb {frame.rgb.shape} "
                f"for a {w}x{h} camera",
                "the robot backend's render() must honour CameraSpec.intrinsics width and height",
            )

        depth = self.measure(frame)
        t2 = time.perf_counter()

        rgb = np.ascontiguousarray(frame.rgb[..., :3], dtype=np.uint8)
        cloud = cloud_from_depth(depth, rgb, self.camera)  # organized, in world, NaN where depth is
        t3 = time.perf_counter()
        return Capture(
            cloud=cloud,
            rgb=rgb,
            depth=depth,
            intrinsics=self.intrinsics,
            pose=self.pose,
            truth=frame,
            timings={"render": t1 - t0, "noise": t2 - t1, "cloud": t3 - t2},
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
