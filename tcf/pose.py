"""Rigid transforms (SE(3)) with named frames.

A :class:`Pose` ``T`` with ``frame="world"`` and ``child="camera"`` maps coordinates in the
child frame to the parent frame: ``p_world = T.rotation @ p_camera + T.translation``.
Translations are in metres, angles in radians, quaternions in (x, y, z, w) order as
PyBullet and SciPy use.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tcf.errors import ConfigError

#: How far a given 4x4 matrix's rotation block may be from a rotation (max |R^T R - I|, and
#: |det R - 1|) and its bottom row from (0, 0, 0, 1): text files print 6-8 digits.
RIGID_TOLERANCE = 1e-4


def _rotation() -> type:
    """SciPy's ``Rotation``, imported on first use: ``import scipy.spatial`` costs 0.3-0.6 s of start-up."""
    from scipy.spatial.transform import Rotation

    return Rotation


class TransformError(ConfigError, ValueError):
    """A given transform is not a rigid one (scale, shear, reflection, NaN): ``fix`` says what to give."""


def _as_matrix3(rotation: np.ndarray) -> np.ndarray:
    rotation = np.asarray(rotation, dtype=float)
    if rotation.shape != (3, 3):
        raise ValueError(f"rotation must be a 3x3 matrix, got shape {rotation.shape}")
    return rotation


@dataclass(frozen=True)
class Pose:
    """A rigid transform from frame ``child`` to frame ``frame``.

    Attributes:
        rotation: 3x3 rotation matrix.
        translation: (3,) translation in metres, expressed in ``frame``.
        frame: name of the parent (reference) frame, e.g. ``"world"``.
        child: name of the frame this pose places, e.g. ``"camera"`` or ``"o0"``.
    """

    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    translation: np.ndarray = field(default_factory=lambda: np.zeros(3))
    frame: str = "world"
    child: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "rotation", _as_matrix3(self.rotation))
        t = np.asarray(self.translation, dtype=float).reshape(3)
        object.__setattr__(self, "translation", t)

    # construction -------------------------------------------------------------------
    @classmethod
    def identity(cls, frame: str = "world", child: str = "") -> Pose:
        """The identity transform between ``child`` and ``frame``."""
        return cls(np.eye(3), np.zeros(3), frame, child)

    @classmethod
    def from_matrix(cls, matrix: np.ndarray, frame: str = "world", child: str = "", what: str = "the matrix",
                    tolerance: float = RIGID_TOLERANCE) -> Pose:
        """Build from a 4x4 homogeneous matrix (translation in metres), checked to be rigid.

        The rotation block must be orthonormal with determinant +1 and the bottom row
        (0, 0, 0, 1), each to ``tolerance``; every entry finite. Otherwise a
        :class:`TransformError` names ``what`` (e.g. ``"input.extrinsics"``), how far off it is,
        and what it would do (a 1.1 scale makes every box 10 % too large).
        """
        m = np.asarray(matrix, dtype=float)
        if m.shape != (4, 4):
            raise ValueError(f"homogeneous matrix must be 4x4, got shape {m.shape}")
        fix = "give a rotation and a translation in metres only: no scale, shear or mirroring"
        if not np.all(np.isfinite(m)):
            raise TransformError(f"{what} has NaN or infinite entries", fix)
        r = m[:3, :3]
        det = float(np.linalg.det(r))
        off = float(np.max(np.abs(r.T @ r - np.eye(3))))
        if off > tolerance or abs(det - 1.0) > tolerance:
            scale = abs(det) ** (1.0 / 3.0)
            kind = ("mirrors (det < 0)" if det < 0 else f"scales by about {scale:.4g}" if abs(scale - 1.0) > tolerance
                    else "shears (its columns are not orthonormal)")
            raise TransformError(
                f"{what} is not a rigid transform: its rotation block {kind} (det {det:.6g}, |R^T R - I| up to "
                f"{off:.3g}; tolerance {tolerance:g}), which would scale or distort the cloud", fix)
        bottom = float(np.max(np.abs(m[3] - np.array([0.0, 0.0, 0.0, 1.0]))))
        if bottom > tolerance:
            raise TransformError(f"{what} has bottom row {m[3].tolist()}, not [0, 0, 0, 1] (a projective matrix?)", fix)
        return cls(r, m[:3, 3], frame, child)

    @classmethod
    def from_quat(
        cls, translation: np.ndarray, quat_xyzw: np.ndarray, frame: str = "world", child: str = ""
    ) -> Pose:
        """Build from a translation (m) and a unit quaternion in (x, y, z, w) order."""
        q = np.asarray(quat_xyzw, float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or not np.linalg.norm(q) > 1e-9:
            raise TransformError(f"quaternion {q.tolist()} is not a rotation (zero, NaN or not 4 numbers)",
                                 "give a unit quaternion qx qy qz qw")
        return cls(_rotation().from_quat(q).as_matrix(), translation, frame, child)

    @classmethod
    def from_rpy(
        cls, translation: np.ndarray, rpy: np.ndarray, frame: str = "world", child: str = ""
    ) -> Pose:
        """Build from a translation (m) and roll, pitch, yaw (rad) about fixed x, y, z axes."""
        angles = np.asarray(rpy, float)
        if angles.shape != (3,) or not np.all(np.isfinite(angles)):
            raise TransformError(f"roll pitch yaw {angles.tolist()} are not 3 finite angles", "give 3 angles in radians")
        return cls(_rotation().from_euler("xyz", angles).as_matrix(), translation, frame, child)

    @classmethod
    def look_at(
        cls,
        eye: np.ndarray,
        target: np.ndarray,
        up: np.ndarray = (0.0, 0.0, 1.0),
        frame: str = "world",
        child: str = "camera",
    ) -> Pose:
        """Pose of an OpenCV camera (x right, y down, z forward) at ``eye`` looking at ``target``.

        ``up`` is a hint for the image's up direction in ``frame``; when it is parallel to the
        viewing direction, the frame's x axis is used instead.
        """
        eye = np.asarray(eye, float)
        z = np.asarray(target, float) - eye
        norm = np.linalg.norm(z)
        if norm < 1e-9:
            raise ValueError("look_at: eye and target coincide")
        z /= norm
        up = np.asarray(up, float)
        if np.linalg.norm(np.cross(z, up)) < 1e-6:
            up = np.array([1.0, 0.0, 0.0])
        x = np.cross(z, up)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        return cls(np.column_stack([x, y, z]), eye, frame, child)

    # conversion ---------------------------------------------------------------------
    @property
    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix."""
        m = np.eye(4)
        m[:3, :3] = self.rotation
        m[:3, 3] = self.translation
        return m

    @property
    def quat_xyzw(self) -> np.ndarray:
        """The rotation as a unit quaternion (x, y, z, w)."""
        return _rotation().from_matrix(self.rotation).as_quat()

    @property
    def rpy(self) -> np.ndarray:
        """The rotation as roll, pitch, yaw (rad) about fixed x, y, z axes."""
        return _rotation().from_matrix(self.rotation).as_euler("xyz")

    # algebra ------------------------------------------------------------------------
    def __matmul__(self, other: Pose) -> Pose:
        """Compose: ``(A @ B)`` maps ``B.child`` coordinates into ``A.frame``."""
        if self.child and other.frame and self.child != other.frame:
            raise ValueError(f"cannot compose {self.frame}<-{self.child} with {other.frame}<-{other.child}")
        return Pose(
            self.rotation @ other.rotation,
            self.rotation @ other.translation + self.translation,
            self.frame,
            other.child,
        )

    def inverse(self) -> Pose:
        """The inverse transform (``child`` <- ``frame``)."""
        rt = self.rotation.T
        return Pose(rt, -rt @ self.translation, self.child, self.frame)

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Map (N, 3) or (3,) points from ``child`` into ``frame`` coordinates (m)."""
        pts = np.asarray(points, float)
        return pts @ self.rotation.T + self.translation

    def to_dict(self) -> dict:
        """JSON-friendly form: frames, translation (m), quaternion (x, y, z, w)."""
        return {
            "frame": self.frame,
            "child": self.child,
            "translation": [float(v) for v in self.translation],
            "quat_xyzw": [float(v) for v in self.quat_xyzw],
        }

    @classmethod
    def from_dict(cls, data: dict) -> Pose:
        """Inverse of :meth:`to_dict`."""
        return cls.from_quat(data["translation"], data["quat_xyzw"], data.get("frame", "world"), data.get("child", ""))
