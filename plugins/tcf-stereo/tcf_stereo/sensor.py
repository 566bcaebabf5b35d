"""The simulated stereo depth sensor: two rendered cameras, rectification, block matching, reprojection.

The pipeline of thesis Sec. 4.2.1-4.2.2, per capture:

1. render both true cameras through the robot backend (``RobotBackend.render``);
2. image formation (:mod:`tcf_stereo.imaging`): a textured floor where the renderer hit nothing
   (:func:`floor_backdrop`), specular highlights on ``specular`` bodies, exposure gain,
   saturation at 255, seeded Gaussian read noise;
3. undistort + rectify both images with the *calibrated* model (``cv2.initUndistortRectifyMap``
   of M, D, R1/R2, P1/P2; ``cv2.remap``), then downscale by ``downscale`` (``cv2.INTER_AREA``;
   f and (cx, cy) scale with the images);
4. match (``cv2.StereoBM`` or ``cv2.StereoSGBM``) over the disparities
   ``[f b / search_max_range, f b / min_range]`` (the working range and the backdrop floor). OpenCV matches along rows with the reference image as
   "left": a vertical rig's images are rotated by 90 degrees (and a rig whose second camera sits
   to the left or below is mirrored) so that the first camera's image is OpenCV's left image,
   and the disparity map is turned back onto the first camera's pixel grid; post-filters: the
   matcher's own (uniqueness, left-right check, speckles), a cross-check against a second match
   with the second image as the reference, a median, the depth-edge filter;
5. ``cv2.reprojectImageTo3D`` with Q (rebuilt for the downscaled images), depth range filter,
   colour from the first rectified image.

Frames: the output camera frame ``<name>`` is the first camera's *rectified* frame (OpenCV axes;
``world`` <- ``<name>`` = mount pose of the first camera composed with ``R1^T``); the capture's
depth is the z in that frame (m), its intrinsics the rectified, downscaled pinhole (px); the
cloud is in ``world`` (m), organized with the rectified image's shape, NaN where no disparity
was found or the depth is outside [min_range, max_range]. ``truth`` is the renderer's frame of
that same rectified camera (ground-truth depth and segmentation on the cloud's pixel grid).
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from tcf.camera import CameraSpec, Intrinsics, RenderedFrame
from tcf.cloud import PointCloud
from tcf.errors import ConfigError, SensorError, TcfError
from tcf.interfaces.robot import RobotBackend
from tcf.interfaces.sensor import Capture
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.timeouts import deadline
from tcf_stereo import calibration as calib_mod
from tcf_stereo.calibration import StereoCalibration
from tcf_stereo.config import StereoConfig
from tcf_stereo.imaging import expose, specular_highlight
from tcf_stereo.rig import TrueRig, check_config, true_rig

log = logging.getLogger("tcf")

# Mixed with the run's seed so the sensor's noise stream is independent of the other seeded parts
# of a run (ASCII "STEREO").
SENSOR_SEED_TAG = 0x53544552454F


def resolve_calibration(cfg: StereoConfig) -> StereoCalibration:
    """The calibration ``cfg.calibration`` selects (see :class:`StereoConfig`)."""
    size = (cfg.width, cfg.height)
    choice = cfg.calibration
    if choice is not None and str(choice).strip().lower() != "auto":
        return calib_mod.load(choice, size, cfg.rectify_alpha)
    if choice is None and (calib_mod.BUNDLED_DIR / calib_mod.INTRINSICS_FILE).is_file():
        bundled = calib_mod.load(calib_mod.BUNDLED_DIR, None, cfg.rectify_alpha, source="bundled")
        if bundled.rig == calib_mod.rig_fingerprint(cfg):
            return bundled
        log.info("stereo: the bundled calibration is for rig %s, not %s: calibrating in-process",
                 bundled.rig, calib_mod.rig_fingerprint(cfg))
    calib, report = calib_mod.calibrate(cfg)
    log.info("stereo: calibrated in-process from %d views in %.1f s: focal error %.3f%%, baseline error %.3f mm",
             report.views, report.seconds, 100 * report.focal_rel_error, 1000 * report.baseline_error)
    return calib


def floor_texture(size: int = 1024, seed: int = 0) -> np.ndarray:
    """(size, size, 3) uint8 grey value noise (wavelengths 3 and 9 texels), the backdrop floor's."""
    import cv2

    rng = np.random.default_rng(seed)
    n = np.zeros((size, size), np.float32)
    for cell in (3, 9):
        k = size // cell + 3
        grid = rng.standard_normal((k, k)).astype(np.float32)
        up = cv2.resize(grid, (k * cell, k * cell), interpolation=cv2.INTER_CUBIC)
        n += up[cell : cell + size, cell : cell + size]
    grey = np.clip(120.0 + 45.0 * n / max(float(n.std()), 1e-6), 0, 255).astype(np.uint8)
    return np.repeat(grey[..., None], 3, axis=2)


def floor_backdrop(camera: CameraSpec, floor_z: float, texel: float, texture: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8: what ``camera`` sees of a textured floor z = ``floor_z`` (world, m) with
    ``texel`` (m) texels, by exact ray casting (a tiled texture, bilinear); 0 above the horizon.

    The simulated world has no floor or walls: where the renderer hits nothing, the stereo cameras
    see this floor instead of the renderer's flat background (into which SGBM would extrapolate
    the table, and in which any match is wrong). It is consistent between the two cameras (each
    casts its own rays), so the matcher finds its true depth, beyond the working range."""
    import cv2

    k = camera.intrinsics
    v, u = np.mgrid[0 : k.height, 0 : k.width].astype(np.float64)
    rays = np.stack([(u - k.cx) / k.fx, (v - k.cy) / k.fy, np.ones_like(u)], axis=-1) @ camera.pose.rotation.T
    origin = camera.pose.translation
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = (floor_z - origin[2]) / rays[..., 2]
    hit = np.isfinite(lam) & (lam > 0)
    lam = np.where(hit, lam, 0.0)
    mapx = ((origin[0] + lam * rays[..., 0]) / texel).astype(np.float32)
    mapy = ((origin[1] + lam * rays[..., 1]) / texel).astype(np.float32)
    size = texture.shape[0]
    out = cv2.remap(texture, np.mod(mapx, size), np.mod(mapy, size), cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
    out[~hit] = 0
    return out


def _orientation(calib: StereoCalibration) -> str:
    """How to turn the rectified images so the first camera's is OpenCV's left image (matches shift
    to smaller x in the second's): ``none``, ``flip`` (mirror x), ``cw`` or ``ccw`` (rotate 90 deg).

    With ``X2 = R X1 + T`` after rectification, a point at pixel coordinate c1 in the first image is
    at c1 + f T_i / Z in the second (i = x for a horizontal, y for a vertical rig)."""
    if calib.vertical:
        return "cw" if calib.T[1] > 0 else "ccw"
    return "flip" if calib.T[0] > 0 else "none"


def _turn(img: np.ndarray, how: str) -> np.ndarray:
    import cv2

    if how == "none":
        return img
    if how == "flip":
        return cv2.flip(img, 1)
    return cv2.rotate(img, cv2.ROTATE_90_CLOCKWISE if how == "cw" else cv2.ROTATE_90_COUNTERCLOCKWISE)


def _unturn(img: np.ndarray, how: str) -> np.ndarray:
    import cv2

    if how == "none":
        return img
    if how == "flip":
        return cv2.flip(img, 1)
    return cv2.rotate(img, cv2.ROTATE_90_COUNTERCLOCKWISE if how == "cw" else cv2.ROTATE_90_CLOCKWISE)


class StereoSensor:
    """A calibrated two-camera rig at a fixed pose in ``world``; satisfies
    :class:`tcf.interfaces.sensor.DepthSensor`.

    Attributes:
        config: the parameters.
        rig: the true rig (the cameras the renderer draws).
        calibration: the calibrated model the pipeline uses (estimated, or loaded from files).
        intrinsics: of the output (first rectified, downscaled) camera, px.
        pose: ``world`` <- output camera (OpenCV frame named ``config.name``), from the mount pose
            of the first camera and the calibration's R1.
        camera: the output camera as a :class:`CameraSpec` (rendered for ``truth``).
        min_disparity, num_disparities: the matcher's search range (px of the downscaled images).
        last: the images of the last capture (``raw1``, ``raw2``, ``rect1``, ``rect2`` uint8 RGB,
            ``disparity`` float32 px on the output grid, NaN where unmatched), for figures and studies.
        rng: the generator every noise draw comes from.
    """

    def __init__(self, cfg: StereoConfig, rng: np.random.Generator, calibration: StereoCalibration | None = None) -> None:
        import cv2

        check_config(cfg)
        self.config = cfg
        self.rng = rng
        self.rig: TrueRig = true_rig(cfg)
        self.calibration = calibration if calibration is not None else resolve_calibration(cfg)
        c = self.calibration
        if tuple(c.image_size) != (cfg.width, cfg.height):
            raise ConfigError(
                f"stereo: the calibration ({c.source}) is for {c.image_size[0]}x{c.image_size[1]} images, "
                f"the rig renders {cfg.width}x{cfg.height}",
                "set sensor.width/height to the calibrated size or recalibrate with tcf-calibrate",
            )
        size = tuple(c.image_size)
        self._maps = [
            cv2.initUndistortRectifyMap(c.M1, c.D1, c.R1, c.P1, size, cv2.CV_16SC2),
            cv2.initUndistortRectifyMap(c.M2, c.D2, c.R2, c.P2, size, cv2.CV_16SC2),
        ]
        s = int(cfg.downscale)
        self.intrinsics: Intrinsics = c.rectified_intrinsics(s)
        k = self.intrinsics
        self.pose = self.rig.pose1 @ Pose(np.asarray(c.R1).T, np.zeros(3), self.rig.pose1.child, cfg.name)
        self.camera = CameraSpec(k, self.pose, near=cfg.clip_near, far=cfg.clip_far, name=cfg.name)
        self._orient = _orientation(c)
        # Disparity-to-depth for the downscaled images: W = Q32 d + Q33, Z = f / W.
        q = np.array(c.Q, np.float64)
        self._q = q.copy()
        self._q[0, 3], self._q[1, 3], self._q[2, 3] = -k.cx, -k.cy, k.fx
        self._q[3, 3] = q[3, 3] / s
        self._d_sign = 1.0 if q[3, 2] > 0 else -1.0  # OpenCV's Q wants d = c_first - c_second
        fb = k.fx / abs(q[3, 2])  # f b in px m
        if not math.isfinite(fb) or fb <= 0:
            raise ConfigError(f"stereo: the calibration ({c.source}) has a degenerate Q (no baseline)",
                              "recalibrate with tcf-calibrate")
        self.min_disparity = int(math.floor(fb / max(cfg.search_max_range, cfg.max_range)))
        span = int(math.ceil(fb / cfg.min_range)) - self.min_disparity + 1
        self.num_disparities = int(16 * math.ceil(span / 16))
        self.matcher = self._make_matcher()
        self.last: dict[str, np.ndarray] = {}
        self._backdrops: dict[str, np.ndarray] = {}
        if cfg.backdrop:
            tex = floor_texture()
            for cam in (self.rig.camera1(cfg), self.rig.camera2(cfg)):
                self._backdrops[cam.name] = floor_backdrop(cam, cfg.floor_height, cfg.floor_texel, tex)

    # --- parts ------------------------------------------------------------------------------
    def _make_matcher(self) -> Any:
        import cv2

        cfg = self.config
        if cfg.matcher == "bm":
            m = cv2.StereoBM_create(numDisparities=self.num_disparities, blockSize=cfg.bm_block_size)
            m.setMinDisparity(self.min_disparity)
            m.setPreFilterCap(cfg.bm_prefilter_cap)
            m.setTextureThreshold(cfg.bm_texture_threshold)
        else:
            bs = cfg.block_size
            mode = {"sgbm": cv2.STEREO_SGBM_MODE_SGBM, "hh": cv2.STEREO_SGBM_MODE_HH,
                    "sgbm_3way": cv2.STEREO_SGBM_MODE_SGBM_3WAY}[cfg.sgbm_mode]
            m = cv2.StereoSGBM_create(
                minDisparity=self.min_disparity,
                numDisparities=self.num_disparities,
                blockSize=bs,
                P1=cfg.sgbm_p1 or 8 * bs * bs,
                P2=cfg.sgbm_p2 or 32 * bs * bs,
                mode=mode,
            )
        m.setUniquenessRatio(cfg.uniqueness_ratio)
        m.setSpeckleWindowSize(cfg.speckle_window_size)
        m.setSpeckleRange(cfg.speckle_range)
        m.setDisp12MaxDiff(cfg.disp12_max_diff)
        return m

    @property
    def depth_range(self) -> tuple[float, float]:
        """The z-depths (m, output camera frame) the sensor measures: (min_range, max_range)."""
        return (self.config.min_range, self.config.max_range)

    @property
    def noisy(self) -> bool:
        """Whether captures carry random noise (different seeds give different clouds)."""
        return bool(self.config.noise and self.config.noise_sigma > 0)

    def _render(self, robot: RobotBackend, camera: CameraSpec) -> RenderedFrame:
        """``robot.render(camera)`` within ``sensor.render_timeout`` (else :class:`TimeLimitError`), checked."""
        try:
            with deadline(self.config.render_timeout, what=f"stereo: robot.render of camera {camera.name!r}",
                          key="sensor.render_timeout"):
                frame = robot.render(camera)
        except TcfError:  # already names the problem and its fix (e.g. a RobotError)
            raise
        except Exception as exc:  # an engine's own exception: say which part failed, keep the cause
            raise SensorError(
                f"stereo: the robot backend failed to render camera {camera.name!r} ({type(exc).__name__}: {exc})",
                "check the robot backend's renderer (see `tcf-plugins`)",
            ) from exc
        k = camera.intrinsics
        if frame.depth.shape != (k.height, k.width) or frame.rgb.shape[:2] != (k.height, k.width):
            raise SensorError(
                f"stereo: the renderer returned depth {frame.depth.shape} and rgb {frame.rgb.shape} for the "
                f"{k.width}x{k.height} camera {camera.name!r}",
                "the robot backend's render() must honour CameraSpec.intrinsics width and height",
            )
        return frame

    def form_image(self, frame: RenderedFrame) -> np.ndarray:
        """The (H, W, 3) uint8 image the camera reads for a rendered frame: highlights, gain, noise."""
        cfg = self.config
        highlight = specular_highlight(frame, np.asarray(cfg.light_position, float), cfg.shininess) if cfg.specular else None
        rng = self.rng if self.noisy else None
        rgb = np.ascontiguousarray(frame.rgb[..., :3], dtype=np.uint8)
        back = self._backdrops.get(frame.camera.name)
        if back is not None and rgb.shape[:2] == back.shape[:2]:
            empty = ~np.isfinite(frame.depth)
            rgb[empty] = back[empty]
        return expose(rgb, highlight, cfg.gain, cfg.specular_strength, cfg.noise_sigma, rng)

    def rectify(self, img1: np.ndarray, img2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Undistort, rectify and downscale both images (uint8 RGB) to the output grid."""
        import cv2

        out = []
        s = int(self.config.downscale)
        k = self.intrinsics
        for img, (m1, m2) in zip((img1, img2), self._maps):
            r = cv2.remap(img, m1, m2, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            if s > 1:
                r = cv2.resize(r[: k.height * s, : k.width * s], (k.width, k.height), interpolation=cv2.INTER_AREA)
            out.append(r)
        return out[0], out[1]

    def match(self, rect1: np.ndarray, rect2: np.ndarray) -> np.ndarray:
        """(H, W) float32 disparity (px, > 0) on the first rectified image's grid, NaN where unmatched."""
        import cv2

        g1 = _turn(cv2.cvtColor(rect1, cv2.COLOR_RGB2GRAY), self._orient)
        g2 = _turn(cv2.cvtColor(rect2, cv2.COLOR_RGB2GRAY), self._orient)
        raw = self.matcher.compute(g1, g2)
        invalid = raw < self.min_disparity * 16
        tol = float(self.config.cross_check_px)
        if tol > 0:
            # Cross-check: match again with the second image as the reference (both images mirrored,
            # so it is OpenCV's left one) and keep a pixel only when the second image's pixel it
            # maps to maps back within tol px. Unlike OpenCV's own disp12MaxDiff test, this catches
            # the pixels the second camera cannot see (occluded behind a nearer surface).
            back = cv2.flip(self.matcher.compute(cv2.flip(g2, 1), cv2.flip(g1, 1)), 1)
            d = raw.astype(np.float32) / 16.0
            h, w = raw.shape
            target = np.rint(np.arange(w, dtype=np.float32)[None, :] - d).astype(np.int64)
            inside = (target >= 0) & (target < w) & ~invalid
            d_back = np.take_along_axis(back, np.clip(target, 0, w - 1), axis=1)
            ok = inside & (d_back >= self.min_disparity * 16) & (np.abs(d_back.astype(np.float32) / 16.0 - d) <= tol)
            invalid |= ~ok
        raw = _unturn(raw, self._orient)
        invalid = _unturn(invalid.astype(np.uint8), self._orient).astype(bool)
        disp = raw.astype(np.float32) / 16.0
        k = int(self.config.disparity_median)
        if k > 1:
            # Median post-filter (float32: 3 or 5 px): removes isolated wrong disparities and
            # the sub-pixel ripple; invalid pixels stay invalid.
            disp[invalid] = 0.0
            disp = cv2.medianBlur(disp, k)
            invalid |= disp < self.min_disparity
        jump = float(self.config.edge_jump_px)
        if jump > 0:
            # Depth-edge filter: block matching smears a disparity step over about half a window
            # (foreground fattening), leaving points between an object's top and the table; drop
            # the pixels within edge_band_px of a step larger than jump px in a 3 x 3 neighbourhood.
            kernel = np.ones((3, 3), np.uint8)
            hi = cv2.dilate(np.where(invalid, -1e4, disp).astype(np.float32), kernel)
            lo = cv2.erode(np.where(invalid, 1e4, disp).astype(np.float32), kernel)
            edge = ((hi - lo) > jump) & (hi > -1e3) & (lo < 1e3)
            band = int(self.config.edge_band_px)
            if band > 0:
                edge = cv2.dilate(edge.astype(np.uint8), np.ones((2 * band + 1, 2 * band + 1), np.uint8)).astype(bool)
            invalid |= edge
        disp[invalid] = np.nan
        return disp

    def reproject(self, disparity: np.ndarray) -> np.ndarray:
        """(H, W) float32 z-depth (m, output camera frame) of a disparity map, NaN where invalid or
        outside [min_range, max_range]; also returns the (H, W, 3) camera-frame points."""
        import cv2

        valid = np.isfinite(disparity)
        d = np.where(valid, disparity * self._d_sign, 0.0).astype(np.float32)
        pts = cv2.reprojectImageTo3D(d, self._q.astype(np.float32), handleMissingValues=False)
        z = pts[..., 2]
        with np.errstate(invalid="ignore"):
            valid &= np.isfinite(pts).all(axis=2) & (z >= self.config.min_range) & (z <= self.config.max_range)
        pts[~valid] = np.nan
        return pts

    # --- the DepthSensor interface ----------------------------------------------------------
    def capture(self, robot: RobotBackend) -> Capture:
        """Render both cameras through ``robot``, match, and return the organized cloud in ``world``."""
        cfg = self.config
        t0 = time.perf_counter()
        f1 = self._render(robot, self.rig.camera1(cfg))
        f2 = self._render(robot, self.rig.camera2(cfg))
        t1 = time.perf_counter()
        img1, img2 = self.form_image(f1), self.form_image(f2)
        t2 = time.perf_counter()
        rect1, rect2 = self.rectify(img1, img2)
        t3 = time.perf_counter()
        disparity = self.match(rect1, rect2)
        t4 = time.perf_counter()
        pts = self.reproject(disparity)
        depth = np.ascontiguousarray(pts[..., 2], dtype=np.float32)
        valid = np.isfinite(depth).reshape(-1)
        xyz = np.full((depth.size, 3), np.nan)
        xyz[valid] = self.pose.apply(pts.reshape(-1, 3)[valid].astype(np.float64))
        rgb = np.ascontiguousarray(rect1)
        cloud = PointCloud(xyz, "world", rgb.reshape(-1, 3), shape=depth.shape)
        t5 = time.perf_counter()
        truth = self._render(robot, self.camera)
        t6 = time.perf_counter()
        disparity[~np.isfinite(depth)] = np.nan
        self.last = {"raw1": img1, "raw2": img2, "rect1": rect1, "rect2": rect2, "disparity": disparity}
        return Capture(
            cloud=cloud,
            rgb=rgb,
            depth=depth,
            intrinsics=self.intrinsics,
            pose=self.pose,
            truth=truth,
            timings={"render": t1 - t0, "imaging": t2 - t1, "rectify": t3 - t2, "match": t4 - t3,
                     "cloud": t5 - t4, "truth": t6 - t5},
        )

    def __repr__(self) -> str:
        cfg = self.config
        t = ", ".join(f"{v:.3f}" for v in self.rig.pose1.translation)
        return (
            f"StereoSensor({cfg.width}x{cfg.height}/{cfg.downscale}, {cfg.arrangement} baseline "
            f"{cfg.baseline:.3f} m, {cfg.matcher}, disparities {self.min_disparity}..."
            f"{self.min_disparity + self.num_disparities - 1} px, first camera at [{t}] m, "
            f"calibration {self.calibration.source})"
        )


def create(cfg: StereoConfig, ctx: BuildContext) -> StereoSensor:
    """The registry factory: a :class:`StereoSensor` whose noise is seeded from ``ctx.seed``."""
    seed = int(ctx.seed) if ctx is not None else 0
    if seed < 0:  # SeedSequence rejects negative entropy
        raise ConfigError(f"stereo: the seed must be a non-negative integer, got {seed}", "set seed=N with N >= 0")
    rng = np.random.default_rng(np.random.SeedSequence([seed, SENSOR_SEED_TAG]))
    return StereoSensor(cfg, rng)
