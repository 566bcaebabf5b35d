"""Reading point clouds from files: ``.pcd``, ``.ply``, ``.xyz``/``.xyzrgb``/``.pts``, ``.npz``.

Points keep the order ``open3d.io.read_point_cloud(path, remove_nan_points=False)`` gives,
NaN points included, so per-point outputs (``labels.npy``) line up with the file. An
``.npz`` holds an ``xyz`` array, (N, 3) or organized (H, W, 3), and optionally ``rgb``
(uint8 or floats in [0, 1]). Units must be metres; the perception stage detects clouds
that look like millimetres.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tcf.cloud import PointCloud
from tcf.errors import InputFileError

OPEN3D_SUFFIXES = (".pcd", ".ply", ".xyz", ".xyzn", ".xyzrgb", ".pts")


def _pcd_shape(path: Path, n: int) -> tuple[int, int] | None:
    """(HEIGHT, WIDTH) from a PCD header when the cloud is organized (HEIGHT > 1)."""
    width = height = None
    with path.open("rb") as fh:
        for _ in range(20):
            line = fh.readline().decode("ascii", "replace").split()
            if not line:
                continue
            if line[0] == "WIDTH":
                width = int(line[1])
            elif line[0] == "HEIGHT":
                height = int(line[1])
            elif line[0] == "DATA":
                break
    if width and height and height > 1 and width * height == n:
        return (height, width)
    return None


def load_cloud(path: str | Path, frame: str = "world") -> PointCloud:
    """Read a point cloud file into a :class:`PointCloud` in ``frame`` (metres), NaNs kept."""
    path = Path(path).expanduser()
    if not path.exists():
        raise InputFileError(f"point cloud file not found: {path}", "check the path given as input=FILE")
    if not path.is_file():
        raise InputFileError(f"point cloud path is not a file: {path}", "give a .pcd, .ply, .xyz or .npz file")
    suffix = path.suffix.lower()
    try:
        if suffix == ".npz":
            return _load_npz(path, frame)
        if suffix in OPEN3D_SUFFIXES:
            return _load_open3d(path, frame)
    except InputFileError:
        raise
    except (OSError, ValueError) as exc:
        raise InputFileError(f"cannot read point cloud {path}: {exc}", "check the file is a valid point cloud") from exc
    raise InputFileError(
        f"unsupported point cloud format {suffix or '(no suffix)'}: {path}",
        f"convert it to one of {', '.join(OPEN3D_SUFFIXES + ('.npz',))}",
    )


def _load_open3d(path: Path, frame: str) -> PointCloud:
    import open3d as o3d

    try:
        with path.open("rb") as fh:
            fh.read(1)
    except OSError as exc:
        raise InputFileError(f"cannot read point cloud {path}: {exc.strerror}", "check the file's permissions") from exc
    pc, messages = _captured_stderr(
        lambda: o3d.io.read_point_cloud(str(path), remove_nan_points=False, remove_infinite_points=False)
    )
    # open3d reports a corrupt file only as a warning (and still returns points): treat it as an error.
    failure = next((m for m in messages if "failed" in m.lower() or "error" in m.lower()), None)
    if failure:
        raise InputFileError(
            f"cannot parse point cloud {path}: {failure}",
            "check the file is a valid, uncorrupted point cloud of its format",
        )
    xyz = np.asarray(pc.points, dtype=np.float64)
    if len(xyz) == 0 and path.stat().st_size > 0 and not _declares_empty(path):
        raise InputFileError(
            f"cannot parse point cloud {path}: open3d read no points from a {path.stat().st_size}-byte file",
            "check the file is a valid, uncorrupted point cloud of its format",
        )
    rgb = None
    if pc.has_colors():
        rgb = np.clip(np.asarray(pc.colors) * 255.0 + 0.5, 0, 255).astype(np.uint8)
    shape = _pcd_shape(path, len(xyz)) if path.suffix.lower() == ".pcd" else None
    return PointCloud(xyz, frame, rgb, shape=shape)


def _captured_stderr(fn):  # type: ignore[no-untyped-def]
    """Run ``fn`` with the process's fd 2 captured (open3d writes its warnings there from C++).

    Returns ``(result, lines)``: the result and the captured lines without colour codes.
    """
    import os
    import re
    import sys
    import tempfile

    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            result = fn()
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        tmp.seek(0)
        text = tmp.read().decode("utf-8", "replace")
    lines = [re.sub(r"\x1b\[[0-9;]*m", "", line).strip() for line in text.splitlines()]
    return result, [line for line in lines if line]


def _declares_empty(path: Path) -> bool:
    """True for a PCD/PLY whose header says it holds zero points (a valid, empty cloud)."""
    try:
        head = path.read_bytes()[:2048].decode("ascii", "replace")
    except OSError:
        return False
    for line in head.splitlines():
        words = line.split()
        if words[:1] == ["POINTS"] and words[1:2] == ["0"]:
            return True
        if words[:2] == ["element", "vertex"] and words[2:3] == ["0"]:
            return True
    return False


def _load_npz(path: Path, frame: str) -> PointCloud:
    try:
        data = np.load(path)
    except Exception as exc:  # zipfile / pickle errors have many types
        raise InputFileError(f"cannot read .npz {path}: {exc}", "write it with numpy.savez(path, xyz=points)") from exc
    if "xyz" not in data:
        raise InputFileError(
            f"{path} has no 'xyz' array (it has: {', '.join(data.files) or 'nothing'})",
            "save the points as numpy.savez(path, xyz=points)",
        )
    xyz = np.asarray(data["xyz"], dtype=np.float64)
    if xyz.ndim not in (2, 3) or xyz.shape[-1] != 3:
        raise InputFileError(f"{path}: 'xyz' must be (N, 3) or (H, W, 3), got {xyz.shape}", "reshape the array")
    shape = xyz.shape[:2] if xyz.ndim == 3 else None
    rgb = None
    if "rgb" in data:
        rgb = np.asarray(data["rgb"])
        if rgb.dtype != np.uint8:
            rgb = np.clip(rgb * 255.0 + 0.5, 0, 255).astype(np.uint8)
        rgb = rgb.reshape(-1, 3)
    return PointCloud(xyz.reshape(-1, 3), frame, rgb, shape=shape)
