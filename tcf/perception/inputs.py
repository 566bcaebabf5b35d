"""The input of ``tcf-perceive`` and of the Python API: a cloud file or an RGB-D pair, scaled and cropped.

:func:`load_input` reads what an :class:`tcf.config.InputConfig` names and returns the cloud in
the *input* frame (``camera`` for an RGB-D pair; the file's ``input.frame`` otherwise), in metres:

1. read: ``input.file`` (:func:`tcf.cloud_io.load_cloud`) or ``input.depth`` + ``input.intrinsics``
   (+ ``input.color``, ``input.depth_scale``; :func:`tcf.rgbd.load_rgbd`), never both;
2. ``input.scale``: every coordinate times this (0.001 for a cloud in millimetres);
3. ``input.max_depth`` (m): points farther than this along the optical axis (camera-frame z) become
   NaN; needs a camera-frame input;
4. ``input.crop``: ``[xmin, ymin, zmin, xmax, ymax, zmax]`` (m, input frame, after the scale):
   points outside the box become NaN.

Points are never removed, only set to NaN, so an organized cloud stays organized and
``labels.npy`` still has one label per pixel / file row. Moving the cloud into ``world`` with
``input.extrinsics`` is the caller's (``tcf.cli.perceive``).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np

from tcf.cloud import PointCloud
from tcf.errors import ConfigError, InputFileError

log = logging.getLogger("tcf")
FRAMES = ("world", "camera")


def scale_cloud(cloud: PointCloud, scale: float) -> PointCloud:
    """``cloud`` with every coordinate multiplied by ``scale`` (e.g. 0.001: millimetres -> metres)."""
    if not (np.isfinite(scale) and scale > 0):
        raise ConfigError(f"input.scale={scale} is not a positive number", "give metres per file unit, e.g. input.scale=0.001")
    if scale == 1.0:
        return cloud
    return PointCloud(cloud.xyz * scale, cloud.frame, cloud.rgb, cloud.labels, cloud.shape)


def _blank(cloud: PointCloud, drop: np.ndarray) -> PointCloud:
    xyz = cloud.xyz.copy()
    xyz[drop] = np.nan
    return PointCloud(xyz, cloud.frame, cloud.rgb, cloud.labels, cloud.shape)


def limit_depth(cloud: PointCloud, max_depth: float) -> PointCloud:
    """NaN for the points of a ``camera``-frame cloud farther than ``max_depth`` (m) along z."""
    if cloud.frame != "camera":
        raise ConfigError(
            f"input.max_depth needs the points in the camera frame, the input is in {cloud.frame!r}",
            "give input.frame=camera (with input.extrinsics to reach world), or use input.crop=[...] in world",
        )
    if not (np.isfinite(max_depth) and max_depth > 0):
        raise ConfigError(f"input.max_depth={max_depth} is not a positive distance", "give metres, e.g. input.max_depth=1.5")
    with np.errstate(invalid="ignore"):
        far = cloud.xyz[:, 2] > max_depth
    _check_left(cloud, far, f"input.max_depth={max_depth:g}", "raise input.max_depth (metres along the optical axis)")
    return _blank(cloud, far)


def crop_box(cloud: PointCloud, box: Any) -> PointCloud:
    """NaN for the points outside the axis-aligned ``box`` = [xmin, ymin, zmin, xmax, ymax, zmax] (m, cloud frame)."""
    try:
        b = np.asarray(list(box), dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"input.crop={box} is not six numbers", "give input.crop=[xmin,ymin,zmin,xmax,ymax,zmax] in metres") from exc
    if b.size != 6 or not np.isfinite(b).all() or np.any(b[:3] >= b[3:]):
        raise ConfigError(
            f"input.crop={b.tolist()} is not a box [xmin, ymin, zmin, xmax, ymax, zmax] with min < max",
            "give input.crop=[xmin,ymin,zmin,xmax,ymax,zmax] in metres, in the input's frame",
        )
    with np.errstate(invalid="ignore"):
        inside = np.all((cloud.xyz >= b[:3]) & (cloud.xyz <= b[3:]), axis=1)
    _check_left(cloud, ~inside, f"input.crop={b.tolist()}",
                f"widen the box; the finite points span {_extent(cloud)} (m, frame {cloud.frame})")
    return _blank(cloud, ~inside)


def _extent(cloud: PointCloud) -> str:
    finite = cloud.xyz[cloud.finite_mask()]
    if not len(finite):
        return "nothing"
    lo, hi = finite.min(axis=0), finite.max(axis=0)
    return "[" + ", ".join(f"{v:.3f}" for v in (*lo, *hi)) + "]"


def _check_left(cloud: PointCloud, drop: np.ndarray, what: str, fix: str) -> None:
    finite = cloud.finite_mask()
    if finite.any() and not (finite & ~drop).any():
        raise InputFileError(f"{what} leaves no point of the {int(finite.sum())} finite points", fix)


def load_input(inp: Any) -> tuple[PointCloud, dict[str, Any]]:
    """The input cloud (m, input frame) and a JSON-ready description of where it came from.

    ``inp`` is a :class:`tcf.config.InputConfig` (or its DictConfig). Raises
    :class:`tcf.errors.ConfigError` for contradictory keys and :class:`tcf.errors.InputFileError`
    for files that cannot be used.
    """
    from tcf.cloud_io import load_cloud
    from tcf.rgbd import load_rgbd

    if inp.frame not in FRAMES:
        raise ConfigError(f"input.frame={inp.frame!r} is not a known frame", f"use one of {', '.join(FRAMES)}")
    rgbd_keys = [k for k in ("depth", "color", "intrinsics") if inp.get(k)]
    if inp.file and rgbd_keys:
        raise ConfigError(
            f"input.file and input.{rgbd_keys[0]} are both given",
            "give either a cloud file (input=FILE) or an RGB-D pair (input.color=, input.depth=, input.intrinsics=)",
        )
    if inp.file:
        cloud = load_cloud(inp.file, frame=inp.frame)
        source: dict[str, Any] = {"file": str(Path(inp.file).resolve()), "frame": inp.frame}
    elif rgbd_keys:
        if not inp.get("depth"):
            raise InputFileError(f"input.{rgbd_keys[0]} is given without a depth image",
                                 "give input.depth=FILE (.png in millimetres, .npy or .exr in metres)")
        cloud, source = load_rgbd(inp.depth, inp.get("intrinsics"), inp.get("color"), inp.get("depth_scale"))
    else:
        raise ConfigError("no input given", "give input=FILE, or input.depth=FILE with input.intrinsics=FILE")
    scale = float(inp.get("scale", 1.0))
    cloud = scale_cloud(cloud, scale)
    if scale != 1.0:
        source["scale"] = scale
    if inp.get("max_depth") is not None:
        cloud = limit_depth(cloud, float(inp.max_depth))
        source["max_depth"] = float(inp.max_depth)
    if inp.get("crop") is not None:
        cloud = crop_box(cloud, inp.crop)
        source["crop"] = [float(v) for v in inp.crop]
    return cloud, source
