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
            return _checked_extent(path, _load_npz(path, frame))
        if suffix in OPEN3D_SUFFIXES:
            return _checked_extent(path, _load_open3d(path, frame))
    except InputFileError:
        raise
    except (OSError, ValueError) as exc:
        raise InputFileError(f"cannot read point cloud {path}: {exc}", "check the file is a valid point cloud") from exc
    raise InputFileError(
        f"unsupported point cloud format {suffix or '(no suffix)'}: {path}",
        f"convert it to one of {', '.join(OPEN3D_SUFFIXES + ('.npz',))}",
    )


#: Coordinates beyond this (m) are no measurement: 1e30 or 1e300 made open3d's voxel grid fail
#: with "voxel_size is too small" (a raw C++ error) instead of a line naming the file.
MAX_COORDINATE = 1.0e4


def _checked_extent(path: Path, cloud: PointCloud) -> PointCloud:
    """``cloud``, or an :class:`InputFileError` when a finite coordinate exceeds :data:`MAX_COORDINATE`."""
    xyz = np.asarray(cloud.xyz)
    with np.errstate(invalid="ignore"):
        far = np.abs(np.where(np.isfinite(xyz), xyz, 0.0)) > MAX_COORDINATE
    rows = np.any(far, axis=1)
    if np.any(rows):
        biggest = float(np.max(np.abs(xyz[rows][far[rows]])))
        raise InputFileError(
            f"{path}: {int(np.count_nonzero(rows))} of {len(xyz)} points have a coordinate beyond "
            f"{MAX_COORDINATE:g} m (largest {biggest:.3g}): no sensor measures that far",
            "remove those points (or write them as NaN) and check the file is in metres",
        )
    return cloud


def _pcd_header(path: Path) -> tuple[dict[str, list[str]], int]:
    """The header lines of a PCD file (keyword -> values) and the byte offset where its data begins."""
    header: dict[str, list[str]] = {}
    offset = 0
    with path.open("rb") as fh:
        for _ in range(64):
            raw = fh.readline()
            if not raw:
                break
            offset += len(raw)
            words = raw.decode("ascii", "replace").split()
            if not words or words[0].startswith("#"):
                continue
            header[words[0].upper()] = words[1:]
            if words[0].upper() == "DATA":
                break
    return header, offset


def _check_pcd(path: Path) -> None:
    """A PCD whose header does not match its data is an :class:`InputFileError`, not a wrong cloud.

    open3d trusts ``POINTS``: a header saying half the points it holds reads half of them, one
    saying twice as many invents points at the origin. Checked: ``WIDTH`` x ``HEIGHT`` =
    ``POINTS``; for ``DATA ascii`` the data lines, for ``DATA binary`` the data bytes (POINTS x
    the sum of SIZE x COUNT) against ``POINTS``. ``binary_compressed`` is left to open3d.
    """
    header, offset = _pcd_header(path)
    fix = "rewrite the file with a tool that fills in the header (e.g. open3d.io.write_point_cloud, pcl)"
    try:
        points = int(header["POINTS"][0]) if "POINTS" in header else None
        width, height = int(header["WIDTH"][0]), int(header.get("HEIGHT", ["1"])[0])
        data = header["DATA"][0].lower()
    except (KeyError, IndexError, ValueError):
        raise InputFileError(f"cannot parse point cloud {path}: its PCD header lacks WIDTH, HEIGHT or DATA, or "
                             "they are not numbers", fix) from None
    if points is None:
        points = width * height
    if width * height != points:
        raise InputFileError(f"PCD header of {path} is inconsistent: WIDTH {width} x HEIGHT {height} = "
                             f"{width * height}, POINTS {points}", fix)
    if data == "ascii":
        with path.open("rb") as fh:
            fh.seek(offset)
            found = sum(1 for line in fh if line.strip())
        unit = "data lines"
    elif data == "binary":
        try:
            record = sum(int(a) * int(b) for a, b in zip(header["SIZE"], header.get("COUNT", ["1"] * len(header["SIZE"]))))
        except (KeyError, ValueError):
            raise InputFileError(f"cannot parse point cloud {path}: its PCD header has no valid SIZE/COUNT", fix) from None
        size = path.stat().st_size - offset
        found = size // record if record else 0
        unit = f"records of {record} bytes ({size} data bytes)"
        if record and size % record and found == points:
            found = -1  # a partial record
    else:
        return
    if found != points:
        held = "a partial last record" if found < 0 else f"{found} {unit}"
        raise InputFileError(f"PCD header of {path} says POINTS {points} but the file holds {held}: open3d would "
                             f"{'read only part of the cloud' if found > points else 'invent points at the origin'}",
                             fix)


TEXT_COLUMNS = {".xyz": 3, ".xyzn": 6, ".xyzrgb": 6}  # numbers per line of each text format (open3d's)


def _check_text_cloud(path: Path, read: int) -> None:
    """A text cloud with lines open3d dropped (not numbers, too few columns) is an :class:`InputFileError`
    naming the first bad line and the count (``read``: the points open3d read)."""
    columns = TEXT_COLUMNS.get(path.suffix.lower())
    if columns is None:
        return
    with path.open("rb") as fh:
        lines = sum(1 for line in fh if line.strip())
    if lines == read:
        return
    bad, first = 0, None
    with path.open("rb") as fh:
        for number, raw in enumerate(fh, 1):
            words = raw.split()
            if not words:
                continue
            try:
                ok = len(words) >= columns and len([float(w) for w in words[:columns]]) == columns
            except ValueError:
                ok = False
            if not ok:
                bad += 1
                if first is None:
                    first = (number, raw.decode("utf-8", "replace").strip()[:40])
    where = f"line {first[0]} ({first[1]!r})" if first else "some lines"
    raise InputFileError(
        f"{path}: {max(bad, lines - read)} of {lines} lines are not {columns} numbers, first {where}: open3d "
        f"would drop them silently",
        f"fix or remove those lines: each line of a {path.suffix} file is {columns} numbers",
    )


def _load_open3d(path: Path, frame: str) -> PointCloud:
    import open3d as o3d

    try:
        with path.open("rb") as fh:
            fh.read(1)
    except OSError as exc:
        raise InputFileError(f"cannot read point cloud {path}: {exc.strerror}", "check the file's permissions") from exc
    if path.suffix.lower() == ".pcd":
        _check_pcd(path)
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
    _check_text_cloud(path, len(xyz))
    rgb = None
    if pc.has_colors():
        colours = np.asarray(pc.colors)
        if colours.size and not (np.all(np.isfinite(colours)) and colours.min() >= 0.0 and colours.max() <= 1.0):
            raise InputFileError(f"cannot parse point cloud {path}: its colours are NaN or outside [0, 1] as read "
                                 "(header TYPE/SIZE not matching the data?)",
                                 "check the file is a valid, uncorrupted point cloud of its format")
        rgb = np.clip(colours * 255.0 + 0.5, 0, 255).astype(np.uint8)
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
    try:  # the arrays are read lazily: a corrupt member fails here, not in np.load
        xyz = np.asarray(data["xyz"], dtype=np.float64)
        rgb_raw = np.asarray(data["rgb"]) if "rgb" in data else None
    except Exception as exc:  # zipfile / zlib / format errors have many types
        raise InputFileError(f"cannot read .npz {path}: {type(exc).__name__}: {exc}",
                             "write it with numpy.savez(path, xyz=points)") from exc
    if xyz.ndim not in (2, 3) or xyz.shape[-1] != 3:
        raise InputFileError(f"{path}: 'xyz' must be (N, 3) or (H, W, 3), got {xyz.shape}", "reshape the array")
    shape = xyz.shape[:2] if xyz.ndim == 3 else None
    rgb = None
    if rgb_raw is not None:
        rgb = _npz_colours(path, rgb_raw, xyz.reshape(-1, 3).shape[0])
    return PointCloud(xyz.reshape(-1, 3), frame, rgb, shape=shape)


def _npz_colours(path: Path, rgb: np.ndarray, n: int) -> np.ndarray:
    """(n, 3) uint8 colours from an ``.npz`` ``rgb`` array: uint8 as is, floats in [0, 1], integers 0-255.

    Floats above 1 (0-255 given as floats) used to be clipped to white and NaN to black: both
    are an :class:`InputFileError` now, as is a shape that does not give one colour per point.
    """
    fix = "save rgb as uint8 0-255 or as floats in [0, 1], one row per point"
    if rgb.size != 3 * n:
        raise InputFileError(f"{path}: 'rgb' has {rgb.size} values for {n} points (need {3 * n})", fix)
    if rgb.dtype == np.uint8:
        return rgb.reshape(-1, 3)
    if rgb.dtype.kind in "iu":
        if rgb.size and (rgb.min() < 0 or rgb.max() > 255):
            raise InputFileError(f"{path}: integer 'rgb' values span {rgb.min()}..{rgb.max()}, not 0..255", fix)
        return rgb.astype(np.uint8).reshape(-1, 3)
    if rgb.dtype.kind != "f":
        raise InputFileError(f"{path}: 'rgb' is of type {rgb.dtype}, not numbers", fix)
    if not np.all(np.isfinite(rgb)):
        raise InputFileError(f"{path}: 'rgb' holds NaN or infinite values", fix)
    lo, hi = (float(rgb.min()), float(rgb.max())) if rgb.size else (0.0, 0.0)
    if lo < 0.0 or hi > 1.0:
        looks = " (looks like 0-255: divide by 255 or save as uint8)" if hi > 1.0 and hi <= 255.0 and lo >= 0.0 else ""
        raise InputFileError(f"{path}: float 'rgb' values span {lo:g}..{hi:g}, outside [0, 1]{looks}", fix)
    return np.clip(rgb * 255.0 + 0.5, 0, 255).astype(np.uint8).reshape(-1, 3)
