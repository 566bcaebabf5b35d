"""Configuration of the simulated stereo rig (the ``sensor`` group's ``stereo`` schema).

Only OmegaConf-friendly types (so Hydra validates ``tcf sensor.KEY=VALUE`` overrides) and no
heavy import: the registry imports this module to build the ConfigStore.

Frames and units: the mount pose is in ``world`` (the robot base frame, z up), metres; the
camera frames follow OpenCV (x right, y down, z forward); ranges are z-depths in metres of the
first (reference) camera's rectified frame; image quantities are pixels or 8-bit digital
numbers (DN, 0..255) as each comment says.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional


@dataclass
class ChessboardConfig:
    """The calibration target and the views of it (``sensor.chessboard.*``).

    A planar chessboard of ``inner_corners`` (columns, rows) inner corners and ``square_size``
    squares is put at ``views`` seeded random poses in front of the rig, every corner in view
    of both cameras: distances ``min_distance``..``max_distance`` (m, along the first camera's
    optical axis), tilts up to ``max_tilt_deg`` about the board's x and y axes.
    """

    inner_corners: List[int] = field(default_factory=lambda: [9, 6])  # (columns, rows) of inner corners
    square_size: float = 0.03  # edge of one square (m): the board is 0.30 x 0.21 m
    views: int = 15  # thesis Sec. 4.2.1: 14 views; >= 10 for a robust estimate
    min_distance: float = 0.45  # m
    max_distance: float = 0.95  # m
    max_tilt_deg: float = 35.0  # deg
    supersampling: int = 4  # samples per pixel side when drawing the board (anti-aliasing)
    seed: int = 0  # the poses and the image noise of the calibration views (independent of the run's seed)
    # Estimate k1, k2, p1, p2 (k3 fixed at 0, as is usual for low-distortion lenses); False fixes
    # all distortion at zero (the simulated cameras are ideal pinholes).
    estimate_distortion: bool = True


@dataclass
class StereoConfig:
    """A simulated two-camera stereo rig (thesis Sec. 4.2.2), OpenCV block matching.

    The defaults reproduce the thesis rig's arrangement (Fig. 4.4: two cameras one above the
    other, 13 cm apart) at the Kinect's mount pose (Sec. 1.5), with the Kinect's horizontal
    field of view, so both sensors see the same table.
    """

    name: str = "stereo"

    # --- the rig ------------------------------------------------------------------------
    # Image of each camera (pixels) and horizontal field of view (degrees); pixels are square
    # (fy = fx). 640 x 640 at 58.5 deg: f = 571.4 px, the Kinect's. The principal point (px) is
    # off-centre by default (a shifted sensor): (319.5, 239.5) puts the image's top 480 rows on
    # exactly the Kinect's 640 x 480 view; the 160 rows below are there because the vertical
    # disparity search leaves the bottom (min + num disparities) rows of the first image
    # unmatched (151 rows by default: disparities 24..151 px). null: the image centre.
    width: int = 640
    height: int = 640
    fov_deg: float = 58.5
    principal_point: Optional[List[float]] = field(default_factory=lambda: [319.5, 239.5])
    # Distance between the optical centres (m): thesis Fig. 4.4, 13 cm.
    baseline: float = 0.13
    # vertical: the second camera is `baseline` above the first (along the first camera's -y,
    # the image's up direction), as the thesis rig (T = [-0.06, 12.988, -0.145] cm);
    # horizontal: the second camera is `baseline` to the right (+x).
    arrangement: str = "vertical"
    # Pose of the first (reference) camera in world (m), as the Kinect's (tcf-kinect defaults):
    # thesis Sec. 1.5 position, looking at the centre of the clutter region, image top towards -x.
    position: List[float] = field(default_factory=lambda: [0.9014760, -0.0594, 0.725172])
    look_at: List[float] = field(default_factory=lambda: [0.52, 0.0, 0.0])
    up: List[float] = field(default_factory=lambda: [-1.0, 0.0, 0.0])
    # Renderer clip planes (m).
    clip_near: float = 0.05
    clip_far: float = 6.0
    # Wall-clock limit (s) of one robot.render() call (a capture renders three: both cameras and
    # the truth); past it the capture raises tcf.errors.TimeLimitError. A guard against a hung
    # renderer, far above PyBullet's 0.1 s and SAPIEN's ~6 s first picture (tcf.timeouts).
    render_timeout: float = 60.0

    # --- calibration ----------------------------------------------------------------------
    # A folder with intrinsics.yaml / extrinsics.yaml (OpenCV FileStorage: M1 D1 M2 D2; R T R1
    # R2 P1 P2 Q), as written by `tcf-calibrate` or by OpenCV's stereo_calib sample for a real
    # rig. null: the bundled calibration of the default rig, or, when the rig differs from it
    # (another baseline, resolution, ...), a calibration computed in-process at start-up;
    # "auto": always calibrate in-process.
    calibration: Optional[str] = None
    chessboard: ChessboardConfig = field(default_factory=ChessboardConfig)
    # cv2.stereoRectify's free scaling: 0 keeps only valid pixels, 1 keeps every source pixel.
    rectify_alpha: float = 0.0

    # --- matching -------------------------------------------------------------------------
    matcher: str = "sgbm"  # bm | sgbm (thesis Sec. 4.2.2: SGBM is the more robust, BM the faster)
    # Images are downscaled by this integer factor after rectification (thesis: "a scaled model
    # of the cameras", f and (cx, cy) scaled with them); the cloud has the downscaled shape.
    downscale: int = 1
    # Working range on the z-depth (m): the disparity search covers exactly this range
    # (d = f b / z), and points outside it are dropped. 0.5-1.2 m holds the table under the rig.
    min_range: float = 0.5
    max_range: float = 1.2
    # The matcher searches disparities down to f b / search_max_range (m): far enough for the floor
    # under the table (1.5-2.3 m), so it is matched at its own depth and dropped by max_range,
    # instead of being matched wrongly inside the working range.
    search_max_range: float = 3.0
    block_size: int = 5  # matching window (px, odd); BM uses bm_block_size
    bm_block_size: int = 15  # BM's SAD window (px, odd, >= 5): BM needs a larger window than SGBM
    bm_prefilter_cap: int = 31  # BM's prefilter clip (1..63)
    bm_texture_threshold: int = 10  # BM: windows with less texture (sum of |x-gradient|) are invalid
    sgbm_p1: int = 0  # SGBM smoothness penalties; 0 = 8 * 3 * block_size^2 and 32 * 3 * block_size^2
    sgbm_p2: int = 0
    sgbm_mode: str = "sgbm"  # sgbm (5 directions) | hh (8 directions, full-image DP) | sgbm_3way
    uniqueness_ratio: int = 10  # % margin the best match must win by
    # Speckle filter: connected regions of fewer than speckle_window_size px (0: off) whose
    # disparity varies by at most speckle_range px are removed. Off by default: on this scene set it
    # punches holes into the steep side faces, which LCCP then splits off (first 8 quality scenes,
    # before the edge filter and the cross-check existed: 78.7% of the objects at IoU >= 0.5
    # without it, 73.8% with 100 px).
    speckle_window_size: int = 0
    speckle_range: int = 2
    disp12_max_diff: int = 1  # OpenCV's left-right consistency check (px); -1 disables
    # Full cross-check (px, 0: off): a second match with the second image as the reference; a pixel
    # is kept when the pixel it maps to maps back within this. Costs a second matching pass; removes
    # the pixels the second camera cannot see, which otherwise get false depths (e.g. the floor
    # behind the arm's base: phantom points 30 cm above the table).
    cross_check_px: float = 1.0
    # Median filter on the disparity map (0 off, 3 or 5 px): removes isolated wrong disparities and
    # the sub-pixel ripple (mean IoU 0.661 against 0.638 without, same scenes and conditions).
    disparity_median: int = 5
    # Depth-edge filter (0: off): pixels within edge_band_px of a disparity step larger than
    # edge_jump_px in a 3 x 3 neighbourhood are dropped. The matchers smear a step over about half a
    # window, leaving points between an object's top and the table that LCCP splits off as pieces
    # (default scene, before the cross-check: 6 segments for 5 objects with the filter, 13
    # without). 1.5 px is a 1.2 cm step at 0.8 m, above the 0.2-0.4 px/px disparity gradient of the
    # steep side faces.
    edge_jump_px: float = 1.5
    edge_band_px: int = 2

    # --- image formation: light, saturation and noise (Sec. 4.2.3) -----------------------
    # Specular highlights on bodies whose scene material is "specular": a Phong term
    # strength * 255 * max(0, r . v)^shininess (r the light's mirror direction about the
    # depth-derived surface normal, v towards each camera, so the highlight moves between the
    # two views) added to the rendered image and clipped at 255 (saturated pixels).
    specular: bool = True
    # Point light in world (m): a ceiling lamp behind the robot base, placed so that a flat top 5 cm
    # above the table mirrors it into the first camera near the clutter region's centre (x 0.52).
    light_position: List[float] = field(default_factory=lambda: [-0.1, 0.0, 1.2])
    specular_strength: float = 1.5  # peak highlight in units of 255 DN (> 1 saturates a whole patch)
    shininess: float = 40.0  # Phong exponent: larger = smaller, sharper highlights
    gain: float = 1.0  # exposure / brightness multiplier on the rendered images (> 1 saturates bright surfaces)
    # Camera sensor noise: Gaussian read noise of sigma noise_sigma DN per pixel and channel, drawn
    # from the sensor's generator (seeded from the run's seed); noise=False: noise-free images.
    noise: bool = True
    noise_sigma: float = 2.0
    # Where the renderer hits nothing (the simulated world has no floor), the cameras see a textured
    # floor at floor_height (world z, m; a 0.75 m high table) with floor_texel (m) texels, ray cast
    # for each camera (tcf_stereo.sensor.floor_backdrop), instead of the renderer's flat background.
    backdrop: bool = True
    floor_height: float = -0.75
    floor_texel: float = 0.004
