"""The scene specification: a table, a bin and objects, all in the ``world`` frame.

``world`` is the robot base frame (z up). Lengths are metres, angles radians, masses
kilograms. The same dataclasses are the Hydra structured config of the ``scene`` group
(so a misspelt key is a config error) and the runtime spec a robot backend loads.

Object ``size`` is the extent of the shape in its own frame: a box's full x, y, z edges; a
cylinder's (diameter, diameter, height) with its axis along z; a mesh's scale factors.
``position`` is the centre of the shape's bounding box, ``rpy`` its roll, pitch, yaw about
the fixed world axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

from omegaconf import SI

SHAPES = ("box", "cylinder", "mesh")
MATERIALS = ("diffuse", "transparent", "specular")


@dataclass
class TableSpec:
    """A table modelled as a solid block whose top face is at ``height`` (m) in ``world``."""

    size: List[float] = field(default_factory=lambda: [0.8, 1.0])  # x, y extent of the top (m)
    center: List[float] = field(default_factory=lambda: [0.65, 0.0])  # x, y of the top's centre (m)
    height: float = 0.0  # z of the top face in world (m)
    thickness: float = 0.05  # (m)
    color: List[float] = field(default_factory=lambda: [0.55, 0.42, 0.30, 1.0])  # RGBA in [0, 1]
    friction: float = 0.6
    material: str = "diffuse"


@dataclass
class BinSpec:
    """An open, static box the grasped objects are dropped into; its rim is at ``rim_height``."""

    center: List[float] = field(default_factory=lambda: [0.15, -0.55])  # x, y (m)
    # Outer x, y, depth (m). 0.20 m in x so that, centred at x = 0.15, it ends at the default
    # table's near edge (x = 0.25) instead of reaching 5 cm under the table top.
    size: List[float] = field(default_factory=lambda: [0.20, 0.30, 0.15])
    rim_height: float = 0.0  # z of the rim in world (m)
    wall: float = 0.01  # wall thickness (m)
    color: List[float] = field(default_factory=lambda: [0.2, 0.2, 0.25, 1.0])


@dataclass
class ObjectSpec:
    """One movable object on the table (see the module docstring for ``size`` and pose)."""

    name: str = "o0"
    shape: str = "box"
    size: List[float] = field(default_factory=lambda: [0.05, 0.05, 0.05])
    position: List[float] = field(default_factory=lambda: [0.5, 0.0, 0.025])
    rpy: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    mesh: Optional[str] = None  # path of a mesh file (.obj/.stl) when shape == "mesh"
    color: List[float] = field(default_factory=lambda: [0.8, 0.2, 0.2, 1.0])
    mass: float = 0.1  # kg
    friction: float = 0.8
    material: str = "diffuse"  # diffuse | transparent | specular, used by the sensors


# The thesis's object widths (m, Sec. 1.5): what the segmentation quality benchmark samples.
THESIS_WIDTH_RANGE = (0.03, 0.07)


@dataclass
class ClutterSpec:
    """Parameters of the seeded clutter generator (thesis-like sizes, in metres)."""

    region_min: List[float] = field(default_factory=lambda: [0.38, -0.22])  # x, y of the placement area
    region_max: List[float] = field(default_factory=lambda: [0.66, 0.22])
    # Graspable width: the thesis's objects are 3-7 cm (THESIS_WIDTH_RANGE), but its gripper opens
    # 7 cm, and a box wider than about 6.6 cm jams or cannot be taken at all, so the default keeps a
    # 5 mm play per finger: a clutter of objects that the 7 cm gripper can take.
    width_range: List[float] = field(default_factory=lambda: list(THESIS_WIDTH_RANGE[:1]) + [0.06])
    length_range: List[float] = field(default_factory=lambda: [0.03, 0.15])
    height_range: List[float] = field(default_factory=lambda: [0.03, 0.10])
    cylinder_fraction: float = 0.25
    stack_fraction: float = 0.2  # share of objects placed on top of another
    min_stacks: int = 0  # at least this many stacked pairs (when num_objects allows)
    touching_gap_range: List[float] = field(default_factory=lambda: [0.0, 0.012])  # gap to a neighbour
    cluster_count: int = 2  # how many touching / near-touching clusters
    max_tries: int = 200


@dataclass
class PackedSpec:
    """Parameters of the seeded packed-blocks generator (tcf.scenes.packed; metres)."""

    region_min: List[float] = field(default_factory=lambda: [0.38, -0.22])  # x, y of the placement area
    region_max: List[float] = field(default_factory=lambda: [0.66, 0.22])
    block_range: List[float] = field(default_factory=lambda: [0.04, 0.06])  # footprint edges
    height_range: List[float] = field(default_factory=lambda: [0.04, 0.06])
    gap_range: List[float] = field(default_factory=lambda: [0.0, 0.002])  # between touching faces
    layouts: List[str] = field(default_factory=lambda: ["row", "grid", "ring"])
    stack_fraction: float = 0.15  # share of objects resting on another block (at most a third)
    max_group: int = 8  # blocks per group; more objects make more groups
    group_gap: float = 0.06  # least distance between two groups
    max_tries: int = 300


@dataclass
class SceneConfig:
    """The ``scene`` config group: a fixed object list, a generated clutter, or a file.

    ``file`` (a YAML scene file) wins over everything else; otherwise ``generator`` is
    ``fixed`` (use ``objects``), ``clutter`` or ``packed`` (generate ``num_objects`` with ``seed``).
    """

    name: str = "scene"
    generator: str = "fixed"
    file: Optional[str] = None
    num_objects: int = 5
    seed: int = SI("${seed}")
    table: TableSpec = field(default_factory=TableSpec)
    bin: BinSpec = field(default_factory=BinSpec)
    clutter: ClutterSpec = field(default_factory=ClutterSpec)
    packed: PackedSpec = field(default_factory=PackedSpec)
    objects: List[ObjectSpec] = field(default_factory=list)


@dataclass
class SceneSpec:
    """A resolved scene, ready to be loaded by a robot backend."""

    name: str
    table: TableSpec
    bin: BinSpec
    objects: List[ObjectSpec]
