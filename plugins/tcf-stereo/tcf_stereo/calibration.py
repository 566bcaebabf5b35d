"""Stereo calibration from chessboard views (thesis Sec. 4.2.1-4.2.2), and the calibration files.

How the chessboard views are made: by an exact homography warp of the chessboard for the true
pinhole model of each camera, not through the robot backend. For a board pose ``cam_T_board``
every pixel's ray (``K^-1 [u, v, 1]``) is intersected with the board plane and the board's
pattern is evaluated there, with ``supersampling^2`` rays per pixel averaged (anti-aliased, as a
lens and a finite pixel do). This is the image an ideal pinhole camera with intrinsics ``K``
takes, which is what the renderer produces for the same intrinsics (the PyBullet backend's
projection reproduces pinhole intrinsics to 1e-6 m, tested in tcf-pybullet); it keeps the
calibration independent of the robot backend, fast (about 0.1 s a view) and free of the
renderer's nearest-neighbour texture sampling. The views get the same Gaussian read noise as the
sensor's images.

Then, as the thesis: ``cv2.findChessboardCorners`` + ``cv2.cornerSubPix`` on every view,
``cv2.calibrateCamera`` per camera (Zhang's method, Bouguet's refinement), ``cv2.stereoCalibrate``
with the intrinsics fixed, ``cv2.stereoRectify`` (Bouguet's rectification).

Files (OpenCV FileStorage YAML, as OpenCV's ``stereo_calib`` sample writes them):
``intrinsics.yaml`` holds ``M1 D1 M2 D2`` (camera matrices in px, distortion k1 k2 p1 p2 k3)
plus ``image_width``, ``image_height`` and ``rig`` (a JSON description of the rig it was made
for; both optional when reading); ``extrinsics.yaml`` holds ``R T`` (``X2 = R X1 + T``, T in m)
and ``R1 R2 P1 P2 Q`` (rectification rotations, rectified projections in px, the 4x4
disparity-to-depth matrix). ``R1 R2 P1 P2 Q`` are recomputed with ``cv2.stereoRectify`` when a
file lacks them.
"""

from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tcf.camera import Intrinsics
from tcf.errors import InputFileError, SensorError
from tcf.pose import Pose
from tcf_stereo.config import ChessboardConfig, StereoConfig
from tcf_stereo.imaging import expose
from tcf_stereo.rig import TrueRig, true_rig

log = logging.getLogger("tcf")

INTRINSICS_FILE = "intrinsics.yaml"
EXTRINSICS_FILE = "extrinsics.yaml"
INTRINSIC_KEYS = ("M1", "D1", "M2", "D2")
EXTRINSIC_KEYS = ("R", "T")
RECTIFICATION_KEYS = ("R1", "R2", "P1", "P2", "Q")
#: The bundled calibration of the default rig (package data).
BUNDLED_DIR = Path(__file__).resolve().parent / "data" / "default_calibration"

# Board intensities (DN): black squares, white squares and border, the background around it.
BLACK, WHITE, BACKGROUND = 25.0, 225.0, 110.0
CALIB_SEED_TAG = 0x43414C4942  # "CALIB": the calibration views' noise stream


def rig_fingerprint(cfg: StereoConfig) -> dict[str, Any]:
    """The parameters a calibration depends on (not the mount pose): compared to reuse a calibration."""
    return {
        "width": int(cfg.width),
        "height": int(cfg.height),
        "fov_deg": round(float(cfg.fov_deg), 9),
        "principal_point": None if cfg.principal_point is None else [round(float(v), 6) for v in cfg.principal_point],
        "baseline": round(float(cfg.baseline), 9),
        "arrangement": str(cfg.arrangement),
    }


@dataclass
class StereoCalibration:
    """A calibrated stereo pair in OpenCV's conventions (pixels, metres).

    Attributes:
        M1, M2: 3x3 camera matrices (px). D1, D2: distortion (k1, k2, p1, p2, k3).
        R, T: ``X2 = R X1 + T`` (T in m). R1, R2: rectifying rotations (rectified <- camera).
        P1, P2: 3x4 projections of the rectified cameras (px). Q: 4x4 disparity-to-depth matrix.
        image_size: (width, height) of the calibrated images (px).
        rig: the rig description it was made for (:func:`rig_fingerprint`), or {} (unknown).
        source: where it came from (a folder, "bundled" or "in-process").
    """

    M1: np.ndarray
    D1: np.ndarray
    M2: np.ndarray
    D2: np.ndarray
    R: np.ndarray
    T: np.ndarray
    R1: np.ndarray
    R2: np.ndarray
    P1: np.ndarray
    P2: np.ndarray
    Q: np.ndarray
    image_size: tuple[int, int]
    rig: dict[str, Any] = field(default_factory=dict)
    source: str = ""

    @property
    def vertical(self) -> bool:
        """Whether the rectified pair is column-aligned (vertical rig): |T_y| > |T_x|."""
        return bool(abs(self.T[1]) > abs(self.T[0]))

    @property
    def baseline(self) -> float:
        """Estimated distance between the optical centres (m)."""
        return float(np.linalg.norm(self.T))

    def rectified_intrinsics(self, downscale: int = 1) -> Intrinsics:
        """Intrinsics (px) of the first rectified camera, for images downscaled by ``downscale``.

        Pixel centres stay at integer coordinates: u' = (u + 0.5) / s - 0.5."""
        w, h = self.image_size
        s = float(downscale)
        f = float(self.P1[0, 0]) / s
        fy = float(self.P1[1, 1]) / s
        cx = (float(self.P1[0, 2]) + 0.5) / s - 0.5
        cy = (float(self.P1[1, 2]) + 0.5) / s - 0.5
        return Intrinsics(w // downscale, h // downscale, f, fy, cx, cy)


# --- the chessboard -------------------------------------------------------------------------
def board_object_points(board: ChessboardConfig) -> np.ndarray:
    """(N, 3) float32 inner-corner coordinates (m) in the board frame: x along the columns,
    y along the rows, z = 0 on the board, row-major from the first corner (OpenCV's order)."""
    cols, rows = board.inner_corners
    grid = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2).astype(np.float64) * board.square_size
    return np.hstack([grid, np.zeros((len(grid), 1))]).astype(np.float32)


def _board_outline(board: ChessboardConfig) -> np.ndarray:
    """(4, 3) corners (m, board frame) of the board including its white border of one square."""
    cols, rows = board.inner_corners
    s = board.square_size
    x0, y0, x1, y1 = -2 * s, -2 * s, (cols + 1) * s, (rows + 1) * s
    return np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], float)


def render_board(board: ChessboardConfig, intrinsics: Intrinsics, cam_T_board: Pose) -> np.ndarray:
    """(H, W) float64 image (DN) of the board at ``cam_T_board`` (m) seen by an ideal pinhole camera.

    Squares: (cols + 1) x (rows + 1) alternating black and white, the first square black; a white
    border of one square around them; ``BACKGROUND`` elsewhere. The whole board must be in front of
    the camera (as :func:`board_poses` makes it).

    Exact sampling: every one of the ``supersampling^2`` sample points of a pixel is mapped through
    the inverse homography onto the board and takes the colour of the square it falls in
    (``cv2.warpPerspective`` with nearest-neighbour lookup in an image of one pixel per square,
    which is exact for a pattern constant on squares); the samples are box-averaged."""
    import cv2

    n = int(board.supersampling)
    cols, rows = board.inner_corners
    s = board.square_size
    k = intrinsics
    # One source pixel per square, border ring included: (rows + 3) x (cols + 3).
    iy, ix = np.mgrid[0 : rows + 3, 0 : cols + 3]
    cells = np.where((ix + iy) % 2 == 1, BLACK, WHITE).astype(np.float32)  # square (1, 1) is black
    cells[0, :] = cells[-1, :] = cells[:, 0] = cells[:, -1] = WHITE
    # dst (supersampled pixel) -> original pixel -> board (m) -> source pixel (centres at integers).
    to_pixel = np.array([[1.0 / n, 0.0, 0.5 / n - 0.5], [0.0, 1.0 / n, 0.5 / n - 0.5], [0.0, 0.0, 1.0]])
    hom = k.matrix @ np.column_stack([cam_T_board.rotation[:, 0], cam_T_board.rotation[:, 1], cam_T_board.translation])
    to_cell = np.array([[1.0 / s, 0.0, 1.5], [0.0, 1.0 / s, 1.5], [0.0, 0.0, 1.0]])
    m = to_cell @ np.linalg.inv(hom) @ to_pixel
    fine = cv2.warpPerspective(
        cells, m, (k.width * n, k.height * n), flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP,
        borderMode=cv2.BORDER_CONSTANT, borderValue=BACKGROUND,
    )
    if n > 1:
        fine = cv2.resize(fine, (k.width, k.height), interpolation=cv2.INTER_AREA)
    return fine.astype(np.float64)


def _project(k: Intrinsics, cam_T_x: Pose, pts: np.ndarray) -> np.ndarray:
    cam = cam_T_x.apply(pts)
    return np.stack([k.fx * cam[:, 0] / cam[:, 2] + k.cx, k.fy * cam[:, 1] / cam[:, 2] + k.cy], axis=1)


def board_poses(rig: TrueRig, board: ChessboardConfig, rng: np.random.Generator, count: int) -> list[Pose]:
    """``count`` seeded board poses (first camera <- board, m) whose whole board, border included, is
    in front of and inside both cameras' images (10 px margin)."""
    from scipy.spatial.transform import Rotation

    k = rig.intrinsics
    cols, rows = board.inner_corners
    centre = np.array([(cols - 1) * board.square_size / 2, (rows - 1) * board.square_size / 2, 0.0])
    outline = _board_outline(board)
    cam2_T_cam1 = rig.pose2.inverse() @ rig.pose1
    margin = 10.0
    poses: list[Pose] = []
    for _ in range(200 * count):
        if len(poses) == count:
            break
        z = rng.uniform(board.min_distance, board.max_distance)
        u = k.cx + rng.uniform(-0.3, 0.3) * k.width
        v = k.cy + rng.uniform(-0.3, 0.3) * k.height
        pos = np.array([(u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z])
        tilt = np.radians(board.max_tilt_deg)
        rot = Rotation.from_euler(
            "xyz", [rng.uniform(-tilt, tilt), rng.uniform(-tilt, tilt), rng.uniform(-0.3, 0.3)]
        ).as_matrix()
        pose = Pose(rot, pos - rot @ centre, rig.pose1.child, "chessboard")
        ok = True
        for cam_T_board in (pose, cam2_T_cam1 @ pose):
            if (cam_T_board.apply(outline)[:, 2] <= 0.05).any():
                ok = False
                break
            uv = _project(k, cam_T_board, outline)
            if (uv < margin).any() or (uv[:, 0] > k.width - 1 - margin).any() or (uv[:, 1] > k.height - 1 - margin).any():
                ok = False
                break
        if ok:
            poses.append(pose)
    if len(poses) < count:
        raise SensorError(
            f"stereo calibration: found only {len(poses)} of {count} chessboard poses seen whole by both cameras",
            "use a smaller sensor.chessboard.square_size, a larger sensor.chessboard.max_distance or fewer views",
        )
    return poses


def detect_corners(gray: np.ndarray, board: ChessboardConfig, expected: np.ndarray) -> np.ndarray | None:
    """(N, 1, 2) float32 sub-pixel inner corners (px) in OpenCV's row-major order, or None if not found.

    The detector may start the grid at any of the board's outer corners; the order whose corners
    lie nearest the expected projections ``expected`` (N, 2) is kept (the simulation knows the true
    board pose; a real calibration uses an asymmetric board or markers for this)."""
    import cv2

    cols, rows = (int(c) for c in board.inner_corners)
    found, corners = cv2.findChessboardCorners(
        gray, (cols, rows), flags=cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
    )
    if not found:
        return None
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-4)
    corners = cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), criteria).reshape(rows, cols, 2)
    orders = [corners, corners[::-1, ::-1], corners[::-1, :], corners[:, ::-1]]
    best = min(orders, key=lambda g: float(np.linalg.norm(g.reshape(-1, 2) - expected, axis=1).mean()))
    if float(np.linalg.norm(best.reshape(-1, 2) - expected, axis=1).max()) > 3.0:
        return None  # not the board we drew (a false detection)
    return np.ascontiguousarray(best.reshape(-1, 1, 2), dtype=np.float32)


@dataclass
class CalibrationReport:
    """What the calibration achieved against the true rig (px, m, deg).

    ``*_rel_error``: |estimate - truth| / truth; ``baseline_error``: | |T| - b | (m);
    ``translation_error``: |T - T_true| (m); ``rotation_error_deg``: angle of R R_true^T.
    """

    views: int
    rms1: float
    rms2: float
    rms_stereo: float
    focal_rel_error: float
    principal_point_error_px: float
    intrinsics_rel_error: dict[str, float]
    baseline: float
    baseline_error: float
    translation_error: float
    rotation_error_deg: float
    max_distortion: float
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly form."""
        return {k: (round(v, 9) if isinstance(v, float) else v) for k, v in self.__dict__.items()}


def calibrate(cfg: StereoConfig, save_views: Path | None = None) -> tuple[StereoCalibration, CalibrationReport]:
    """Calibrate the rig ``cfg`` describes from ``cfg.chessboard.views`` rendered chessboard views.

    The views' poses and noise are seeded from ``cfg.chessboard.seed``; the image noise is the
    sensor's (``noise_sigma`` DN when ``noise``). ``save_views``: write the view pairs as PNG there."""
    import cv2

    t0 = time.perf_counter()
    rig = true_rig(cfg)
    board = cfg.chessboard
    rng = np.random.default_rng(np.random.SeedSequence([int(board.seed), CALIB_SEED_TAG]))
    obj = board_object_points(board)
    k = rig.intrinsics
    size = (k.width, k.height)
    cam2_T_cam1 = rig.pose2.inverse() @ rig.pose1
    sigma = cfg.noise_sigma if cfg.noise else 0.0
    obj_pts, img1, img2 = [], [], []
    attempts = 0
    while len(obj_pts) < board.views and attempts < 3:
        attempts += 1
        for pose in board_poses(rig, board, rng, board.views - len(obj_pts)):
            pair = []
            for cam_T_board in (pose, cam2_T_cam1 @ pose):
                grey = render_board(board, k, cam_T_board)
                img = expose(np.repeat(grey[..., None], 3, axis=2).round().astype(np.uint8), None, 1.0, 0.0, sigma, rng)
                gray = img[..., 0]
                pair.append((gray, detect_corners(gray, board, _project(k, cam_T_board, obj.astype(float)))))
            if pair[0][1] is None or pair[1][1] is None:
                log.info("stereo calibration: chessboard not found in a view, drawing another pose")
                continue
            if save_views is not None:
                save_views.mkdir(parents=True, exist_ok=True)
                for i, (gray, _) in enumerate(pair):
                    cv2.imwrite(str(save_views / f"view_{len(obj_pts):02d}_{i + 1}.png"), gray)
            obj_pts.append(obj)
            img1.append(pair[0][1])
            img2.append(pair[1][1])
    if len(obj_pts) < max(3, board.views):
        raise SensorError(
            f"stereo calibration: the chessboard was found in only {len(obj_pts)} of {board.views} view pairs",
            "lower sensor.noise_sigma or sensor.chessboard.max_distance, or enlarge sensor.chessboard.square_size",
        )

    flags = cv2.CALIB_FIX_K3
    if not board.estimate_distortion:
        flags |= cv2.CALIB_FIX_K1 | cv2.CALIB_FIX_K2 | cv2.CALIB_ZERO_TANGENT_DIST
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 100, 1e-9)
    rms1, M1, D1, _, _ = cv2.calibrateCamera(obj_pts, img1, size, None, None, flags=flags, criteria=crit)
    rms2, M2, D2, _, _ = cv2.calibrateCamera(obj_pts, img2, size, None, None, flags=flags, criteria=crit)
    rms, M1, D1, M2, D2, R, T, _, _ = cv2.stereoCalibrate(
        obj_pts, img1, img2, M1, D1, M2, D2, size, flags=cv2.CALIB_FIX_INTRINSIC, criteria=crit
    )
    T = T.reshape(3)
    R1, R2, P1, P2, Q = rectify(M1, D1, M2, D2, R, T, size, cfg.rectify_alpha)
    calib = StereoCalibration(M1, D1.reshape(-1), M2, D2.reshape(-1), R, T, R1, R2, P1, P2, Q, size,
                              rig_fingerprint(cfg), "in-process")
    report = compare(calib, rig, len(obj_pts), float(rms1), float(rms2), float(rms), time.perf_counter() - t0)
    return calib, report


def rectify(M1: np.ndarray, D1: np.ndarray, M2: np.ndarray, D2: np.ndarray, R: np.ndarray, T: np.ndarray,
            size: tuple[int, int], alpha: float) -> tuple[np.ndarray, ...]:
    """``cv2.stereoRectify`` (zero disparity at infinity): R1, R2, P1, P2, Q."""
    import cv2

    R1, R2, P1, P2, Q, _, _ = cv2.stereoRectify(
        M1, D1, M2, D2, size, R, np.asarray(T, float).reshape(3, 1), flags=cv2.CALIB_ZERO_DISPARITY, alpha=alpha
    )
    return R1, R2, P1, P2, Q


def compare(calib: StereoCalibration, rig: TrueRig, views: int, rms1: float, rms2: float, rms: float,
            seconds: float) -> CalibrationReport:
    """The calibration's errors against the true rig."""
    k = rig.intrinsics
    rel: dict[str, float] = {}
    pp = 0.0
    for i, m in ((1, calib.M1), (2, calib.M2)):
        for key, est, true in (("fx", m[0, 0], k.fx), ("fy", m[1, 1], k.fy), ("cx", m[0, 2], k.cx), ("cy", m[1, 2], k.cy)):
            rel[f"{key}{i}"] = float(abs(est - true) / true)
        pp = max(pp, float(np.hypot(m[0, 2] - k.cx, m[1, 2] - k.cy)))
    cos = (np.trace(calib.R @ rig.R.T) - 1.0) / 2.0
    return CalibrationReport(
        views=views,
        rms1=rms1,
        rms2=rms2,
        rms_stereo=rms,
        focal_rel_error=max(rel["fx1"], rel["fy1"], rel["fx2"], rel["fy2"]),
        principal_point_error_px=pp,
        intrinsics_rel_error=rel,
        baseline=calib.baseline,
        baseline_error=abs(calib.baseline - rig.baseline),
        translation_error=float(np.linalg.norm(calib.T - rig.T)),
        rotation_error_deg=float(math.degrees(math.acos(float(np.clip(cos, -1.0, 1.0))))),
        max_distortion=float(max(np.abs(calib.D1).max(), np.abs(calib.D2).max())),
        seconds=seconds,
    )


# --- files ------------------------------------------------------------------------------
def save(calib: StereoCalibration, folder: str | Path) -> list[Path]:
    """Write ``intrinsics.yaml`` and ``extrinsics.yaml`` (OpenCV FileStorage) into ``folder``."""
    import cv2

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / INTRINSICS_FILE, folder / EXTRINSICS_FILE]
    fs = cv2.FileStorage(str(paths[0]), cv2.FILE_STORAGE_WRITE)
    for key in INTRINSIC_KEYS:
        fs.write(key, np.asarray(getattr(calib, key), np.float64).reshape(3, 3) if key[0] == "M"
                 else np.asarray(getattr(calib, key), np.float64).reshape(1, -1))
    fs.write("image_width", int(calib.image_size[0]))
    fs.write("image_height", int(calib.image_size[1]))
    fs.write("rig", json.dumps(calib.rig, sort_keys=True))
    fs.release()
    fs = cv2.FileStorage(str(paths[1]), cv2.FILE_STORAGE_WRITE)
    for key in EXTRINSIC_KEYS + RECTIFICATION_KEYS:
        value = np.asarray(getattr(calib, key), np.float64)
        fs.write(key, value.reshape(3, 1) if key == "T" else value)
    fs.release()
    return paths


def _fix(folder: Path) -> str:
    return (f"run `tcf-calibrate sensor=stereo output_dir={folder}` to write both files there, "
            "or set sensor.calibration to a folder holding intrinsics.yaml and extrinsics.yaml "
            "(or sensor.calibration=null for the bundled default)")


def _read(path: Path, keys: tuple[str, ...], optional: tuple[str, ...], shapes: dict[str, tuple[int, ...]]) -> dict[str, Any]:
    import cv2

    folder = path.parent
    if not path.is_file():
        raise InputFileError(f"stereo calibration file {path} does not exist", _fix(folder))
    try:
        fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
        opened = fs.isOpened()
    except Exception as exc:  # cv2.error, or SystemError from OpenCV's Python binding on a parse error
        raise InputFileError(f"stereo calibration file {path} is not OpenCV FileStorage YAML: "
                             f"{' '.join(str(exc).split())[:200]}", _fix(folder)) from exc
    if not opened:
        raise InputFileError(f"stereo calibration file {path} cannot be read", _fix(folder))
    out: dict[str, Any] = {}
    try:
        for key in keys + optional:
            node = fs.getNode(key)
            if node.empty() or node.isNone():
                if key in keys:
                    raise InputFileError(f"stereo calibration file {path} has no {key}", _fix(folder))
                continue
            if (key in shapes or key in ("D1", "D2")) and not node.isMap():
                raise InputFileError(f"stereo calibration file {path}: {key} is not a matrix (!!opencv-matrix)", _fix(folder))
            if node.isString():
                out[key] = node.string()
            elif node.isInt() or node.isReal():
                out[key] = node.real()
            else:
                mat = node.mat()
                if mat is None:
                    raise InputFileError(f"stereo calibration file {path}: {key} is not a matrix", _fix(folder))
                mat = np.asarray(mat, np.float64)
                want = shapes.get(key)
                if want is not None and mat.size != int(np.prod(want)):
                    raise InputFileError(
                        f"stereo calibration file {path}: {key} has shape {mat.shape}, expected {want}", _fix(folder)
                    )
                out[key] = mat.reshape(want) if want is not None else mat.reshape(-1)
                if not np.isfinite(out[key]).all():
                    raise InputFileError(f"stereo calibration file {path}: {key} is not finite", _fix(folder))
    finally:
        fs.release()
    return out


def load(folder: str | Path, image_size: tuple[int, int] | None = None, alpha: float = 0.0,
         source: str | None = None) -> StereoCalibration:
    """Read a calibration folder; :class:`InputFileError` names a missing or bad file and the fix.

    ``image_size`` (width, height, px): the sensor's; checked against the file's when it has one,
    used when it has none."""
    folder = Path(folder).expanduser()
    if not folder.is_dir():
        raise InputFileError(f"stereo calibration folder {folder} does not exist", _fix(folder))
    shapes = {"M1": (3, 3), "M2": (3, 3), "R": (3, 3), "T": (3,), "R1": (3, 3), "R2": (3, 3),
              "P1": (3, 4), "P2": (3, 4), "Q": (4, 4)}
    intr_path, extr_path = folder / INTRINSICS_FILE, folder / EXTRINSICS_FILE
    intr = _read(intr_path, INTRINSIC_KEYS, ("image_width", "image_height", "rig"), shapes)
    extr = _read(extr_path, EXTRINSIC_KEYS, RECTIFICATION_KEYS, shapes)
    for key in ("D1", "D2"):
        if intr[key].size not in (4, 5, 8, 12, 14):
            raise InputFileError(f"stereo calibration file {intr_path}: {key} has {intr[key].size} coefficients, "
                                 "expected 4, 5, 8, 12 or 14", _fix(folder))
    if "image_width" in intr and "image_height" in intr:
        size = (int(intr["image_width"]), int(intr["image_height"]))
        if image_size is not None and tuple(image_size) != size:
            raise InputFileError(
                f"stereo calibration file {intr_path} is for {size[0]}x{size[1]} images, the sensor's are "
                f"{image_size[0]}x{image_size[1]}",
                f"set sensor.width={size[0]} sensor.height={size[1]}, or recalibrate: {_fix(folder)}",
            )
    elif image_size is not None:
        size = (int(image_size[0]), int(image_size[1]))
    else:
        raise InputFileError(f"stereo calibration file {intr_path} has no image_width/image_height", _fix(folder))
    try:
        rig = json.loads(intr["rig"]) if "rig" in intr else {}
    except json.JSONDecodeError:
        rig = {}
    if all(k in extr for k in RECTIFICATION_KEYS):
        R1, R2, P1, P2, Q = (extr[k] for k in RECTIFICATION_KEYS)
    else:
        R1, R2, P1, P2, Q = rectify(intr["M1"], intr["D1"], intr["M2"], intr["D2"], extr["R"], extr["T"], size, alpha)
    return StereoCalibration(intr["M1"], intr["D1"], intr["M2"], intr["D2"], extr["R"], extr["T"],
                             R1, R2, P1, P2, Q, size, rig, source or str(folder))
