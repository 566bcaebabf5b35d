"""Collision models of the parallel gripper, open and closed, in the tool frame.

Tool frame (:mod:`tcf.gripper`): origin at the fingers' closing point, z along the approach
direction (out of the palm, towards the object), y along the closing direction, x = y x z.
Metres. The model is three boxes, one convex piece each, so "the gripper collides" means
"any piece collides" and its distance is the minimum over the pieces:

* two fingers, ``finger_width`` along x, ``finger_thickness`` along y, ``finger_height``
  along z; their inner faces at y = +-width/2 (width = opening or closing width). They
  extend from the palm towards +z: the fingertips at z = +closing_point_to_tip, the finger
  bases (where they meet the palm) at z = closing_point_to_tip - finger_height;
* the palm, ``palm_depth`` (x) by ``palm_width`` (y) by ``palm_height`` (z), from the finger
  bases back (towards -z).

With the thesis values (4.5 cm fingers, closing point mid-finger) the finger bases are
2.25 cm behind the closing point: a grasp 2.25 cm below an object's top has the palm flush
with the top, and the fingers reach 4.5 cm down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tcf.gripper import GripperParams
from tcf.pose import Pose

# Corner sign pattern of a box: 8 corners, x fastest... any fixed order works for hulls.
_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
# The 12 edges of a box as corner index pairs (corners differing in one sign), for drawing.
BOX_EDGES = tuple((i, j) for i in range(8) for j in range(i + 1, 8) if np.sum(_SIGNS[i] != _SIGNS[j]) == 1)


def box_vertices(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) of the axis-aligned box [lo, hi] (in whatever frame lo, hi are)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    center, half = (lo + hi) / 2.0, (hi - lo) / 2.0
    return center + _SIGNS * half


@dataclass(frozen=True)
class GripperPiece:
    """One convex part of the gripper: its name and corners (8, 3) in the tool frame (m)."""

    name: str
    vertices: np.ndarray


class GripperModel:
    """Open and closed collision models of a :class:`GripperParams` gripper (tool frame, m)."""

    def __init__(self, params: GripperParams | None = None) -> None:
        self.params = params or GripperParams()
        self.open = self._pieces(self.params.opening_width)
        self.closed = self._pieces(self.params.closing_width)
        # How far the closed fingers reach ahead of the closing point when pushing (m): along
        # -x for the wide pushing pose (tool x = -push), along +y for the thin one (y = push).
        self.front_wide = self.front_extent(np.array([-1.0, 0.0, 0.0]), closed=True)
        self.front_thin = self.front_extent(np.array([0.0, 1.0, 0.0]), closed=True)

    def _pieces(self, width: float) -> tuple[GripperPiece, ...]:
        p = self.params
        tip = p.closing_point_to_tip
        base = tip - p.finger_height  # finger bases / palm bottom (z < 0: behind the closing point)
        fx = p.finger_width / 2.0
        inner, outer = width / 2.0, width / 2.0 + p.finger_thickness
        left = box_vertices([-fx, -outer, base], [fx, -inner, tip])
        right = box_vertices([-fx, inner, base], [fx, outer, tip])
        palm = box_vertices(
            [-p.palm_depth / 2.0, -p.palm_width / 2.0, base - p.palm_height],
            [p.palm_depth / 2.0, p.palm_width / 2.0, base],
        )
        return (GripperPiece("finger_left", left), GripperPiece("finger_right", right), GripperPiece("palm", palm))

    def pieces(self, closed: bool = False) -> tuple[GripperPiece, ...]:
        """The convex pieces of the open (default) or closed gripper, in the tool frame."""
        return self.closed if closed else self.open

    @property
    def finger_base(self) -> float:
        """z of the finger bases (the palm's bottom face) in the tool frame (m, negative)."""
        return self.params.closing_point_to_tip - self.params.finger_height

    def front_extent(self, along: np.ndarray, closed: bool = True) -> float:
        """How far the fingers reach from the closing point along the tool-frame unit vector ``along`` (m)."""
        fingers = np.concatenate([pc.vertices for pc in self.pieces(closed)[:2]])
        return float(np.max(fingers @ np.asarray(along, float)))

    def vertices(self, pose: Pose | None = None, closed: bool = False) -> list[np.ndarray]:
        """Corners (8, 3) of each piece, in the tool frame or placed by ``pose`` (tool -> its frame).

        For drawing: join the corners with :data:`BOX_EDGES`.
        """
        out = [pc.vertices for pc in self.pieces(closed)]
        return [pose.apply(v) for v in out] if pose is not None else [v.copy() for v in out]
