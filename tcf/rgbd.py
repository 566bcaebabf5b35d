"""RGB-D pairs: a colour image, a depth image and the camera's intrinsics -> an organized cloud.

The cloud is in the ``camera`` frame (OpenCV axes: x right, y down, z forward; metres), one
point per depth pixel in row-major order, NaN where the depth is 0 or not finite, so labels
map back to pixels (``PointCloud.shape`` is the image's). Back-projection is open3d's
(``RGBDImage`` + ``PinholeCameraIntrinsic`` + ``PointCloud.create_from_rgbd_image``); lens
distortion, when the intrinsics give it, is removed first by OpenCV (``initUndistortRectifyMap``
+ ``remap``, nearest-neighbour for depth so no depth is invented between an object and the table).

Depth images: ``.png``/``.tif`` (uint16 or float), ``.npy`` (any numeric), ``.exr`` (the first
of the channels ``Z``, ``Y``, ``R``, ``V``). ``depth_scale`` is metres per stored unit; None
means 0.001 for integer images (the millimetre convention of Kinect / RealSense PNGs) and 1.0
for float images (metres).

Intrinsics files (:func:`read_intrinsics`): JSON or YAML with ``fx fy cx cy`` (optional ``width``
``height`` and ``distortion`` / ``dist_coeffs`` / ``D``), open3d's ``PinholeCameraIntrinsic`` JSON
(``intrinsic_matrix``, column-major), an OpenCV FileStorage file (``camera_matrix`` / ``K`` and
``distortion_coefficients`` / ``D`` as ``!!opencv-matrix``), and ROS ``CameraInfo`` YAML (the
``camera_calibration_parsers`` file with ``camera_matrix: {data: [...]}``, or a message dump
with ``K``/``k`` and ``D``/``d``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tcf.camera import Intrinsics
from tcf.cloud import PointCloud
from tcf.errors import InputFileError

DEPTH_SUFFIXES = (".png", ".tif", ".tiff", ".npy", ".exr")
COLOR_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")
_FIX_INTRINSICS = (
    "give input.intrinsics=FILE: JSON/YAML with fx, fy, cx, cy (pixels; optional width, height, distortion), "
    "an OpenCV FileStorage file with camera_matrix, or a ROS CameraInfo YAML"
)


@dataclass(frozen=True)
class CameraModel:
    """Pinhole intrinsics (pixels) and OpenCV distortion coefficients (k1 k2 p1 p2 [k3 ...]; empty: none).

    ``width``/``height`` are 0 when the file does not give them (taken from the images then).
    """

    fx: float
    fy: float
    cx: float
    cy: float
    width: int = 0
    height: int = 0
    distortion: tuple[float, ...] = field(default_factory=tuple)

    def intrinsics(self, width: int, height: int) -> Intrinsics:
        """The :class:`tcf.camera.Intrinsics` for an image of ``width`` x ``height`` pixels."""
        return Intrinsics(width, height, self.fx, self.fy, self.cx, self.cy)

    @property
    def distorted(self) -> bool:
        """True when any distortion coefficient is non-zero."""
        return any(abs(v) > 0.0 for v in self.distortion)


def _bad(path: Path, what: str) -> InputFileError:
    return InputFileError(f"intrinsics file {path}: {what}", _FIX_INTRINSICS)


def _numbers(value: Any, path: Path, key: str) -> list[float]:
    """A flat list of numbers from a list, a nested list or a ROS ``{rows, cols, data}`` mapping."""
    if isinstance(value, dict) and "data" in value:
        value = value["data"]
    try:
        return [float(v) for v in np.asarray(value, dtype=float).reshape(-1)]
    except (TypeError, ValueError) as exc:
        raise _bad(path, f"{key} is not a list of numbers ({exc})") from exc


def _from_mapping(data: dict[str, Any], path: Path) -> CameraModel:
    """A :class:`CameraModel` from a parsed JSON/YAML mapping of any of the supported layouts."""
    lower = {str(k).lower(): v for k, v in data.items()}
    if isinstance(lower.get("intrinsics"), dict) and "fx" not in lower:  # tcf's capture.json nests them
        return _from_mapping(lower["intrinsics"], path)
    width = int(lower.get("width", lower.get("image_width", 0)) or 0)
    height = int(lower.get("height", lower.get("image_height", 0)) or 0)
    dist: list[float] = []
    for key in ("distortion", "dist_coeffs", "distortion_coefficients", "d", "distcoeffs", "coeffs"):
        if key in lower and lower[key] is not None:
            dist = _numbers(lower[key], path, key)
            break
    if all(k in lower for k in ("fx", "fy", "cx", "cy")):
        try:
            fx, fy, cx, cy = (float(lower[k]) for k in ("fx", "fy", "cx", "cy"))
        except (TypeError, ValueError) as exc:
            raise _bad(path, f"fx, fy, cx, cy must be numbers ({exc})") from exc
    else:
        for key, column_major in (("camera_matrix", False), ("k", False), ("cameramatrix", False),
                                  ("intrinsic_matrix", True)):
            if key in lower:
                k = _numbers(lower[key], path, key)
                if len(k) != 9:
                    raise _bad(path, f"{key} has {len(k)} numbers, a 3x3 camera matrix has 9")
                m = np.asarray(k).reshape(3, 3)
                m = m.T if column_major else m  # open3d writes its matrix column-major
                fx, fy, cx, cy = float(m[0, 0]), float(m[1, 1]), float(m[0, 2]), float(m[1, 2])
                break
        else:
            raise _bad(path, f"no fx, fy, cx, cy and no camera matrix (keys: {', '.join(map(str, data)) or 'none'})")
    if not (fx > 0 and fy > 0 and np.isfinite([fx, fy, cx, cy]).all()):
        raise _bad(path, f"focal lengths must be positive and finite (fx={fx}, fy={fy}, cx={cx}, cy={cy})")
    return CameraModel(fx, fy, cx, cy, width, height, tuple(dist))


def _read_filestorage(path: Path) -> dict[str, Any]:
    """The nodes of an OpenCV FileStorage file as a plain mapping (matrices as lists)."""
    import cv2

    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    try:
        if not fs.isOpened():
            raise _bad(path, "OpenCV cannot open it as a FileStorage file")
        root = fs.root()
        out: dict[str, Any] = {}
        for key in root.keys():
            node = root.getNode(key)
            if node.isMap():  # an !!opencv-matrix (other maps are not intrinsics)
                mat = node.mat()
                if mat is not None:
                    out[key] = np.asarray(mat, float).reshape(-1).tolist()
            elif node.isReal() or node.isInt():
                out[key] = node.real()
            elif node.isSeq():
                out[key] = [node.at(i).real() for i in range(node.size())]
        return out
    finally:
        fs.release()


def read_intrinsics(path: str | Path) -> CameraModel:
    """Read a camera's intrinsics file (formats: module docstring); pixels.

    Raises:
        InputFileError: the file is missing, does not parse, or gives no usable camera matrix.
    """
    path = Path(path).expanduser()
    if not path.is_file():
        raise InputFileError(f"intrinsics file not found: {path}", _FIX_INTRINSICS)
    text = path.read_text(errors="replace")
    if text.lstrip().startswith("%YAML") or "!!opencv-matrix" in text or path.suffix.lower() == ".xml":
        return _from_mapping(_read_filestorage(path), path)
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text)
    except (ValueError, Exception) as exc:  # json.JSONDecodeError, yaml.YAMLError
        raise _bad(path, f"does not parse as {'JSON' if path.suffix.lower() == '.json' else 'YAML'}: "
                         f"{str(exc).splitlines()[0]}") from exc
    if not isinstance(data, dict):
        raise _bad(path, "is not a mapping of keys")
    return _from_mapping(data, path)


def _read_exr(path: Path) -> np.ndarray:
    import OpenEXR

    with OpenEXR.File(str(path)) as f:
        channels = f.channels()
        for name in ("Z", "Y", "R", "V", "depth", "Depth"):
            if name in channels:
                return np.asarray(channels[name].pixels, dtype=np.float64)
        first = next(iter(channels.values()), None)
        if first is None:
            raise InputFileError(f"depth image {path} has no channels", "write the depth as a single Z channel")
        pixels = np.asarray(first.pixels, dtype=np.float64)
        return pixels if pixels.ndim == 2 else pixels[..., 0]


def read_depth(path: str | Path, depth_scale: float | None = None) -> tuple[np.ndarray, float]:
    """(H, W) z-depth in metres (NaN: no measurement) and the scale used (m per stored unit).

    Raises:
        InputFileError: missing file, unknown format, not one channel, or unreadable.
    """
    path = Path(path).expanduser()
    if not path.is_file():
        raise InputFileError(f"depth image not found: {path}", "check the path given as input.depth=FILE")
    suffix = path.suffix.lower()
    if suffix not in DEPTH_SUFFIXES:
        raise InputFileError(
            f"unknown depth image format {suffix or '(no suffix)'}: {path}",
            f"give the depth as one of {', '.join(DEPTH_SUFFIXES)} (uint16 PNG in millimetres is the usual form)",
        )
    try:
        if suffix == ".npy":
            raw = np.load(path, allow_pickle=False)
        elif suffix == ".exr":
            raw = _read_exr(path)
        else:
            import cv2

            raw = cv2.imread(str(path), cv2.IMREAD_ANYDEPTH | cv2.IMREAD_UNCHANGED)
            if raw is None:
                raise InputFileError(f"cannot read depth image {path}", "check the file is a valid, uncorrupted image")
    except InputFileError:
        raise
    except Exception as exc:  # numpy / OpenEXR raise many types on corrupt files
        raise InputFileError(f"cannot read depth image {path}: {exc}", "check the file is a valid depth image") from exc
    raw = np.asarray(raw)
    if raw.ndim == 3 and raw.shape[2] == 1:
        raw = raw[..., 0]
    if raw.ndim != 2 or raw.dtype.kind not in "uif":
        raise InputFileError(
            f"depth image {path} is {raw.dtype} of shape {raw.shape}, not one numeric channel",
            "give a single-channel depth image (uint16 millimetres, or float metres)",
        )
    scale = float(depth_scale) if depth_scale is not None else (0.001 if raw.dtype.kind in "ui" else 1.0)
    if not scale > 0:
        raise InputFileError(f"input.depth_scale={depth_scale} is not positive", "give metres per depth unit, e.g. input.depth_scale=0.001")
    depth = raw.astype(np.float64) * scale
    depth[~np.isfinite(depth) | (depth <= 0.0)] = np.nan
    return depth, scale


def read_color(path: str | Path) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a colour image (grey images are repeated over three channels)."""
    import cv2

    path = Path(path).expanduser()
    if not path.is_file():
        raise InputFileError(f"colour image not found: {path}", "check the path given as input.color=FILE")
    if path.suffix.lower() not in COLOR_SUFFIXES:
        raise InputFileError(f"unknown colour image format {path.suffix or '(no suffix)'}: {path}",
                             f"give the colour image as one of {', '.join(COLOR_SUFFIXES)}")
    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise InputFileError(f"cannot read colour image {path}", "check the file is a valid, uncorrupted image")
    if img.dtype == np.uint16:
        img = (img // 257).astype(np.uint8)
    if img.ndim == 2:
        img = np.repeat(img[..., None], 3, axis=2)
    return np.ascontiguousarray(cv2.cvtColor(img[..., :3], cv2.COLOR_BGR2RGB))


def _undistort(depth: np.ndarray, rgb: np.ndarray | None, cam: CameraModel) -> tuple[np.ndarray, np.ndarray | None]:
    """Depth (nearest) and colour (bilinear) resampled to the undistorted pinhole image with the same K."""
    import cv2

    h, w = depth.shape
    k = np.array([[cam.fx, 0.0, cam.cx], [0.0, cam.fy, cam.cy], [0.0, 0.0, 1.0]])
    map1, map2 = cv2.initUndistortRectifyMap(k, np.asarray(cam.distortion, float), None, k, (w, h), cv2.CV_32FC1)
    d = cv2.remap(np.nan_to_num(depth, nan=0.0).astype(np.float32), map1, map2, cv2.INTER_NEAREST,
                  borderMode=cv2.BORDER_CONSTANT, borderValue=0.0).astype(np.float64)
    d[d <= 0.0] = np.nan
    c = None if rgb is None else cv2.remap(rgb, map1, map2, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    return d, c


def cloud_from_rgbd(depth: np.ndarray, rgb: np.ndarray | None, cam: CameraModel) -> PointCloud:
    """The organized cloud (``camera`` frame, m) of a z-depth image in metres (NaN: none) and its colour.

    open3d back-projects (``x = (u - cx) z / fx``, ``y = (v - cy) z / fy``); invalid pixels are NaN.
    """
    import open3d as o3d

    h, w = depth.shape
    if cam.distorted:
        depth, rgb = _undistort(depth, rgb, cam)
    d = np.ascontiguousarray(np.nan_to_num(depth, nan=0.0).astype(np.float32))
    intr = o3d.camera.PinholeCameraIntrinsic(w, h, cam.fx, cam.fy, cam.cx, cam.cy)
    colour = np.ascontiguousarray(rgb if rgb is not None else np.zeros((h, w, 3), np.uint8))
    image = o3d.geometry.RGBDImage.create_from_color_and_depth(
        o3d.geometry.Image(colour), o3d.geometry.Image(d), depth_scale=1.0, depth_trunc=np.inf,
        convert_rgb_to_intensity=False,
    )
    pcd = o3d.geometry.PointCloud.create_from_rgbd_image(image, intr, project_valid_depth_only=False)
    xyz = np.asarray(pcd.points, dtype=np.float64)
    return PointCloud(xyz, "camera", None if rgb is None else rgb.reshape(-1, 3), shape=(h, w))


def load_rgbd(
    depth_path: str | Path,
    intrinsics_path: str | Path | None,
    color_path: str | Path | None = None,
    depth_scale: float | None = None,
) -> tuple[PointCloud, dict[str, Any]]:
    """Read an RGB-D pair into an organized ``camera``-frame cloud (m) and a JSON-ready description.

    Raises:
        InputFileError: missing intrinsics, unreadable images, colour and depth of different
            sizes, or intrinsics for another image size.
    """
    if not intrinsics_path:
        raise InputFileError(f"the depth image {depth_path} comes without intrinsics", _FIX_INTRINSICS)
    cam = read_intrinsics(intrinsics_path)
    depth, scale = read_depth(depth_path, depth_scale)
    h, w = depth.shape
    rgb = None
    if color_path:
        rgb = read_color(color_path)
        if rgb.shape[:2] != (h, w):
            raise InputFileError(
                f"the colour image {color_path} is {rgb.shape[1]}x{rgb.shape[0]} and the depth image {depth_path} "
                f"{w}x{h}: they are not a registered pair",
                "register the depth to the colour camera (same size, one pixel each), or leave out input.color",
            )
    if (cam.width and cam.width != w) or (cam.height and cam.height != h):
        raise InputFileError(
            f"intrinsics {intrinsics_path} are for {cam.width}x{cam.height} images, the depth image is {w}x{h}",
            "give the intrinsics of the camera the depth is registered to (scale fx, fy, cx, cy with the image)",
        )
    cloud = cloud_from_rgbd(depth, rgb, cam)
    source = {
        "depth": str(Path(depth_path).resolve()),
        "color": None if not color_path else str(Path(color_path).resolve()),
        "intrinsics": {**cam.intrinsics(w, h).to_dict(), "distortion": list(cam.distortion)},
        "depth_scale": scale,
        "frame": "camera",
    }
    return cloud, source
