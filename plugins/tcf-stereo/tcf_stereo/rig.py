"""The true geometry of the simulated stereo rig: what the renderer uses, what calibration estimates.

Frames: ``world`` (robot base, z up); ``<name>_1`` the first (reference) camera, ``<name>_2``
the second, both OpenCV camera frames (x right, y down, z forward); metres, pixels.

OpenCV's stereo convention is used throughout: a point ``X1`` in the first camera's frame is
``X2 = R X1 + T`` in the second's. For the default vertical rig (second camera ``b`` above the
first, along the first camera's -y) ``R = I`` and ``T = (0, b, 0)``, as the thesis's rig
(``T = [-0.06, 12.988, -0.145]`` cm, Sec. 4.2.2); horizontal: ``T = (-b, 0, 0)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tcf.camera import CameraSpec, Intrinsics
from tcf.errors import ConfigError
from tcf.pose import Pose
from tcf_stereo.config import StereoConfig

ARRANGEMENTS = ("vertical", "horizontal")


def check_config(cfg: StereoConfig) -> None:
    """Raise :class:`ConfigError` naming the ``sensor.*`` key of an impossible value."""
    problems = []
    if cfg.width < 32 or cfg.height < 32:
        problems.append(f"sensor.width/height must be >= 32 px, got {cfg.width}x{cfg.height}")
    if not 0.0 < cfg.fov_deg < 170.0:
        problems.append(f"sensor.fov_deg must be in (0, 170) degrees, got {cfg.fov_deg}")
    if cfg.principal_point is not None and (
        len(cfg.principal_point) != 2
        or not (0 <= cfg.principal_point[0] <= cfg.width - 1 and 0 <= cfg.principal_point[1] <= cfg.height - 1)
    ):
        problems.append(f"sensor.principal_point must be 2 pixel coordinates inside the image, got {cfg.principal_point}")
    if cfg.baseline <= 0:
        problems.append(f"sensor.baseline must be positive (m), got {cfg.baseline}")
    if cfg.arrangement not in ARRANGEMENTS:
        problems.append(f"sensor.arrangement must be one of {', '.join(ARRANGEMENTS)}, got {cfg.arrangement!r}")
    for key in ("position", "look_at", "up", "light_position"):
        if len(getattr(cfg, key)) != 3:
            problems.append(f"sensor.{key} must have 3 values (x, y, z in world, m)")
    if not 0.0 < cfg.min_range < cfg.max_range:
        problems.append(f"0 < sensor.min_range < sensor.max_range is required, got {cfg.min_range}, {cfg.max_range}")
    if not 0.0 < cfg.clip_near < cfg.clip_far:
        problems.append(f"0 < sensor.clip_near < sensor.clip_far is required, got {cfg.clip_near}, {cfg.clip_far}")
    if cfg.matcher not in ("bm", "sgbm"):
        problems.append(f"sensor.matcher must be bm or sgbm, got {cfg.matcher!r}")
    if cfg.sgbm_mode not in ("sgbm", "hh", "sgbm_3way"):
        problems.append(f"sensor.sgbm_mode must be sgbm, hh or sgbm_3way, got {cfg.sgbm_mode!r}")
    if cfg.disparity_median not in (0, 1, 3, 5):
        problems.append(f"sensor.disparity_median must be 0 (off), 3 or 5, got {cfg.disparity_median}")
    if cfg.cross_check_px < 0:
        problems.append(f"sensor.cross_check_px must be >= 0 (px, 0 = off), got {cfg.cross_check_px}")
    if cfg.edge_jump_px < 0 or cfg.edge_band_px < 0:
        problems.append("sensor.edge_jump_px (px, 0 = off) and sensor.edge_band_px (px) must be >= 0")
    if not cfg.render_timeout > 0:
        problems.append(f"sensor.render_timeout must be positive (s), got {cfg.render_timeout}")
    if cfg.downscale < 1:
        problems.append(f"sensor.downscale must be an integer >= 1, got {cfg.downscale}")
    if cfg.block_size < 1 or cfg.block_size % 2 == 0:
        problems.append(f"sensor.block_size must be odd and >= 1, got {cfg.block_size}")
    if cfg.bm_block_size < 5 or cfg.bm_block_size % 2 == 0:
        problems.append(f"sensor.bm_block_size must be odd and >= 5, got {cfg.bm_block_size}")
    if not 1 <= cfg.bm_prefilter_cap <= 63:
        problems.append(f"sensor.bm_prefilter_cap must be in 1..63, got {cfg.bm_prefilter_cap}")
    if cfg.noise_sigma < 0 or cfg.gain <= 0 or cfg.specular_strength < 0 or cfg.shininess <= 0:
        problems.append("sensor.noise_sigma, specular_strength must be >= 0 and sensor.gain, shininess > 0")
    if not -1.0 <= cfg.rectify_alpha <= 1.0:
        problems.append(f"sensor.rectify_alpha must be in [0, 1] (or -1 for OpenCV's default), got {cfg.rectify_alpha}")
    b = cfg.chessboard
    if len(b.inner_corners) != 2 or min(b.inner_corners) < 3 or b.square_size <= 0:
        problems.append("sensor.chessboard.inner_corners needs 2 values >= 3 and square_size > 0 (m)")
    if b.views < 3 or not 0 < b.min_distance < b.max_distance or b.supersampling < 1:
        problems.append("sensor.chessboard needs views >= 3, 0 < min_distance < max_distance, supersampling >= 1")
    if problems:
        raise ConfigError("invalid stereo config: " + "; ".join(problems), "fix the sensor.* values named")


@dataclass(frozen=True)
class TrueRig:
    """The simulated rig's ground truth.

    Attributes:
        intrinsics: of both cameras (identical, ideal pinholes without distortion), pixels.
        pose1, pose2: ``world`` <- first / second camera (OpenCV frames), m.
        R, T: OpenCV's stereo extrinsics, ``X2 = R X1 + T`` (T in m).
    """

    intrinsics: Intrinsics
    pose1: Pose
    pose2: Pose
    R: np.ndarray
    T: np.ndarray

    @property
    def baseline(self) -> float:
        """Distance between the optical centres (m)."""
        return float(np.linalg.norm(self.T))

    def camera1(self, cfg: StereoConfig) -> CameraSpec:
        """The first camera to render (clip planes from the config)."""
        return CameraSpec(self.intrinsics, self.pose1, near=cfg.clip_near, far=cfg.clip_far, name=self.pose1.child)

    def camera2(self, cfg: StereoConfig) -> CameraSpec:
        """The second camera to render."""
        return CameraSpec(self.intrinsics, self.pose2, near=cfg.clip_near, far=cfg.clip_far, name=self.pose2.child)


def square_intrinsics(width: int, height: int, fov_deg: float, principal_point: list[float] | None = None) -> Intrinsics:
    """Square-pixel pinhole intrinsics (px): ``f = (width / 2) / tan(fov_deg / 2)`` (``fov_deg`` the
    horizontal field of view of a centred image), principal point as given or the image centre."""
    f = (width / 2.0) / math.tan(math.radians(fov_deg) / 2.0)
    cx, cy = principal_point if principal_point is not None else ((width - 1) / 2.0, (height - 1) / 2.0)
    return Intrinsics(width, height, f, f, float(cx), float(cy))


def true_rig(cfg: StereoConfig) -> TrueRig:
    """The rig the config describes: the first camera at ``position`` looking at ``look_at``, the
    second ``baseline`` above it (vertical) or to its right (horizontal), optical axes parallel."""
    check_config(cfg)
    k = square_intrinsics(cfg.width, cfg.height, cfg.fov_deg, cfg.principal_point)
    try:
        pose1 = Pose.look_at(cfg.position, cfg.look_at, cfg.up, frame="world", child=f"{cfg.name}_1")
    except ValueError as exc:
        raise ConfigError(f"invalid stereo mount pose: {exc}", "make sensor.look_at differ from sensor.position") from exc
    # Centre of the second camera in the first camera's frame (m).
    c2 = np.array([0.0, -cfg.baseline, 0.0]) if cfg.arrangement == "vertical" else np.array([cfg.baseline, 0.0, 0.0])
    pose2 = pose1 @ Pose(np.eye(3), c2, f"{cfg.name}_1", f"{cfg.name}_2")
    R = np.eye(3)
    T = -R @ c2
    return TrueRig(k, pose1, pose2, R, T)
