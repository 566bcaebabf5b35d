"""Parameters of the parallel gripper, as measured in the thesis (Sec. 1.5, Fig. 1.6).

The tool frame has its origin at the fingers' closing point, z along the approach
direction (out of the palm, towards the object) and y along the closing direction. All
values are metres. The robot backend measures its own gripper in the same parameters
(``ArmModel.gripper``). The state generator's gripper model keeps the thesis's dimensions
(its collision model) but takes the tool frame from the robot: ``closing_point_to_tip``
is where the robot's tool frame sits on its fingers (``state.tool_from_robot``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass
class GripperParams:
    """The thesis gripper: opening width 7 cm, closing width 3 cm, finger height 4.5 cm."""

    # Distance between the fingers when open (m). In the state's config only, None: the robot's
    # opening (StateConfig.with_robot_tool fills it in before anything reads it).
    opening_width: Optional[float] = 0.07
    closing_width: float = 0.03  # distance between the fingers when closed (m)
    finger_width: float = 0.02  # finger extent across the closing direction (m)
    finger_thickness: float = 0.01  # finger extent along the closing direction (m)
    finger_height: float = 0.045  # finger length along the approach direction (m)
    closing_point_to_tip: float = 0.0225  # fingertip to the closing point along the approach (m); thesis: mid-finger
    palm_width: float = 0.12  # gripper body extent along the closing direction (m)
    palm_height: float = 0.06  # gripper body extent along the approach direction (m)
    palm_depth: float = 0.04  # gripper body extent across the closing direction (m)

    def __post_init__(self) -> None:
        if not 0.0 <= self.closing_point_to_tip <= self.finger_height:
            raise ValueError(
                f"gripper closing_point_to_tip ({self.closing_point_to_tip} m) must lie on the finger "
                f"(0..finger_height={self.finger_height} m)"
            )
        if self.opening_width is not None and not 0.0 <= self.closing_width < self.opening_width:
            raise ValueError(
                f"gripper closing_width ({self.closing_width} m) must be below opening_width ({self.opening_width} m)"
            )
