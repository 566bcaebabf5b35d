"""Planes ``a x + b y + c z + d = 0`` with a unit normal, in a named frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Plane:
    """A plane with unit normal ``(a, b, c)`` and offset ``d`` (metres) in ``frame``."""

    coefficients: np.ndarray
    frame: str = "world"

    def __post_init__(self) -> None:
        c = np.asarray(self.coefficients, float).reshape(4)
        norm = np.linalg.norm(c[:3])
        if norm < 1e-12:
            raise ValueError("plane normal is zero")
        object.__setattr__(self, "coefficients", c / norm)

    @property
    def normal(self) -> np.ndarray:
        """Unit normal (3,)."""
        return self.coefficients[:3]

    @property
    def offset(self) -> float:
        """``d`` in metres: the signed distance of the frame origin is ``d``."""
        return float(self.coefficients[3])

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (m) of (N, 3) points, positive on the normal's side."""
        return np.asarray(points, float) @ self.normal + self.offset

    def project(self, points: np.ndarray) -> np.ndarray:
        """Orthogonal projection of (N, 3) points onto the plane (m)."""
        pts = np.asarray(points, float)
        return pts - np.outer(self.signed_distance(pts), self.normal)

    def transformed(self, pose) -> Plane:  # type: ignore[no-untyped-def]
        """The plane in ``pose.frame``; ``pose`` (a :class:`tcf.pose.Pose`) maps this plane's frame into it."""
        if pose.child and pose.child != self.frame:
            raise ValueError(f"pose maps {pose.child!r} but the plane is in {self.frame!r}")
        normal = pose.rotation @ self.normal
        return Plane(np.append(normal, self.offset - normal @ pose.translation), pose.frame)

    def flipped(self) -> Plane:
        """The same plane with the opposite normal."""
        return Plane(-self.coefficients, self.frame)

    def to_dict(self) -> dict:
        """JSON-friendly form."""
        return {"frame": self.frame, "coefficients": [float(v) for v in self.coefficients]}
