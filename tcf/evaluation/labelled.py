"""Labelled point clouds: PCD files with a per-point ``label`` field, in the mOSD convention.

The modified Object Segmentation Database (mOSD) stores organized 640x480 Kinect frames as PCD
v0.7 (``binary_compressed``) with fields ``label x y z rgba`` in the camera frame (m): label 0
no data (NaN point), 1..9 table / background, >= 20 object points, the object being
``label // 10`` (the parts of an occluded object share it). :func:`write_labelled_pcd` writes
our own simulated frames the same way (object ``k`` as ``10 * (k + 2)``, the table 1), so the
segmentation bench reads both.

open3d's PCD reader drops unknown fields, so the files are read and written with pypcd4
(which decodes ``binary_compressed``, LZF).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tcf.cloud import PointCloud
from tcf.errors import InputFileError

#: Labels from this value up are object points; the object is ``label // OBJECT_DIVISOR``.
FIRST_OBJECT_LABEL = 20
OBJECT_DIVISOR = 10


@dataclass
class LabelledCloud:
    """A cloud with its ground truth.

    Attributes:
        cloud: the points (m, in the file's frame), colours when the file has them, organized when
            the file is (HEIGHT > 1).
        truth: (N,) int64 ground-truth object per point (``label // 10`` for labels >= 20), -1 elsewhere.
        raw: (N,) int64 the file's labels.
    """

    cloud: PointCloud
    truth: np.ndarray
    raw: np.ndarray


def truth_of_labels(labels: np.ndarray) -> np.ndarray:
    """(N,) int64 object ids of mOSD labels: ``label // 10`` where ``label >= 20``, else -1."""
    lab = np.asarray(labels, dtype=np.int64)
    return np.where(lab >= FIRST_OBJECT_LABEL, lab // OBJECT_DIVISOR, -1)


def _unpack_rgb(values: np.ndarray) -> np.ndarray:
    """(N, 3) uint8 of PCL's packed ``rgb``/``rgba`` (0x00RRGGBB in a float or uint32)."""
    v = np.ascontiguousarray(values)
    packed = v.view(np.uint32) if v.dtype == np.float32 else v.astype(np.uint32)
    return np.stack([(packed >> 16) & 255, (packed >> 8) & 255, packed & 255], axis=1).astype(np.uint8)


def read_labelled_pcd(path: str | Path, frame: str = "camera") -> LabelledCloud:
    """Read a PCD file with a ``label`` field (m, ``frame``).

    Raises:
        InputFileError: missing, unparsable, or without ``x y z`` and ``label`` fields.
    """
    from pypcd4 import PointCloud as PcdFile

    path = Path(path).expanduser()
    if not path.is_file():
        raise InputFileError(f"labelled cloud not found: {path}", "give a folder of .pcd files with a label field")
    try:
        pcd = PcdFile.from_path(path)
    except Exception as exc:  # pypcd4 raises many types on a broken header or block
        raise InputFileError(f"cannot parse labelled PCD {path}: {exc}", "check the file is a valid PCD file") from exc
    fields = pcd.fields
    missing = [f for f in ("x", "y", "z", "label") if f not in fields]
    if missing:
        raise InputFileError(
            f"{path} has no {', '.join(missing)} field (fields: {', '.join(fields)})",
            "the segmentation bench needs x y z and a per-point label (mOSD: objects label // 10 for labels >= 20)",
        )
    xyz = np.asarray(pcd.numpy(("x", "y", "z")), dtype=np.float64)
    raw = np.asarray(pcd.numpy(("label",)), dtype=np.float64).reshape(-1).astype(np.int64)
    rgb = None
    for name in ("rgb", "rgba"):
        if name in fields:
            index = fields.index(name)
            rgb = _unpack_rgb(pcd.pc_data[pcd.pc_data.dtype.names[index]])
            break
    meta = pcd.metadata
    shape = (int(meta.height), int(meta.width)) if int(meta.height) > 1 else None
    return LabelledCloud(PointCloud(xyz, frame, rgb, shape=shape), truth_of_labels(raw), raw)


def write_labelled_pcd(path: str | Path, cloud: PointCloud, objects: np.ndarray, table: np.ndarray) -> Path:
    """Write ``cloud`` (m; organized clouds keep WIDTH x HEIGHT) as a binary_compressed mOSD-style PCD.

    ``objects`` (N,) int: ground-truth object index >= 0 (label ``10 * (k + 2)``), -1 none;
    ``table`` (N,) bool: table points (label 1). NaN points get label 0.
    """
    from pypcd4 import Encoding
    from pypcd4 import PointCloud as PcdFile

    n = len(cloud)
    obj = np.asarray(objects, dtype=np.int64).reshape(n)
    label = np.where(obj >= 0, OBJECT_DIVISOR * (obj + 2), np.where(np.asarray(table, bool).reshape(n), 1, 2))
    label[~cloud.finite_mask()] = 0
    rgb = cloud.rgb if cloud.rgb is not None else np.zeros((n, 3), np.uint8)
    packed = (rgb[:, 0].astype(np.uint32) << 16) | (rgb[:, 1].astype(np.uint32) << 8) | rgb[:, 2].astype(np.uint32)
    columns = (label.astype(np.uint32), cloud.xyz[:, 0].astype(np.float32), cloud.xyz[:, 1].astype(np.float32),
               cloud.xyz[:, 2].astype(np.float32), packed)
    pcd = PcdFile.from_points(columns, ("label", "x", "y", "z", "rgba"), (np.uint32, np.float32, np.float32,
                                                                          np.float32, np.uint32))
    if cloud.shape is not None:
        pcd.metadata.height, pcd.metadata.width = cloud.shape
    path = Path(path)
    pcd.save(path, encoding=Encoding.BINARY_COMPRESSED)
    return path
