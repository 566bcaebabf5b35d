"""The seeded clutter generator: thesis-like tabletop scenes of boxes and cylinders.

The thesis's scenes (Sec. 1.5, Ch. 7) are a few thin boxes and cups packed together on a
table: objects touch or nearly touch, so the open gripper (7 cm opening, 1 cm fingers, a
2 cm clearance required around it, Sec. 4.4.2) collides with a neighbour and grasps are
blocked, and some objects stand on others. This module generates such scenes:

* sizes: boxes of width (the smaller horizontal side, the one the gripper closes on) in
  ``width_range``, length (>= width) in ``length_range``, height in ``height_range``;
  cylinders (``cylinder_fraction`` of the objects) with a diameter in ``width_range``;
* clusters: the ground objects are split over ``cluster_count`` clusters. Each cluster
  starts with a *blocked pair*: two near-parallel objects side by side across their widths,
  overlapping along their lengths, heights within 2 cm, at a gap from
  ``touching_gap_range`` -- each one's open gripper hits the other. Further members attach
  to a random member, mostly across its width, at a gap from the same range;
* stacks: ``max(min_stacks, round(stack_fraction * N))`` smaller boxes (at most N // 2)
  rest on larger boxes (never on a cylinder), roughly centred and fully supported;
* everything inside the placement region (``region_min``/``region_max``, world x, y), no
  interpenetration, found by rejection sampling with ``max_tries`` tries per object.

Randomness comes only from ``np.random.default_rng(seed)``: the same arguments give the
same scene. Objects are named ``obj0``, ``obj1``, ... (not ``o0``: the planner's labels are
assigned afresh at every iteration, DESIGN.md), coloured from a fixed palette, with a mass
from their volume and a density in ``DENSITY_RANGE``. All values in ``world``, SI units;
``position`` is the centre of the shape, z so that it rests on the table or the object below.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tcf.errors import SceneError
from tcf.scenes.geometry import Footprint, footprint, margin_inside_rect, penetration, signed_distance_2d
from tcf.scenes.spec import ClutterSpec, ObjectSpec, TableSpec

#: Distinct object colours (RGB); the order is shuffled by the seed. Not the table's brown.
PALETTE: tuple[tuple[str, tuple[float, float, float]], ...] = (
    ("red", (0.85, 0.12, 0.12)),
    ("green", (0.15, 0.65, 0.20)),
    ("blue", (0.15, 0.30, 0.85)),
    ("yellow", (0.95, 0.85, 0.15)),
    ("violet", (0.55, 0.25, 0.75)),
    ("orange", (0.95, 0.50, 0.10)),
    ("black", (0.08, 0.08, 0.08)),
    ("white", (0.92, 0.92, 0.92)),
    ("cyan", (0.10, 0.75, 0.80)),
    ("magenta", (0.85, 0.20, 0.60)),
    ("grey", (0.50, 0.50, 0.50)),
    ("olive", (0.50, 0.55, 0.10)),
    ("navy", (0.10, 0.12, 0.40)),
    ("pink", (0.95, 0.60, 0.70)),
    ("teal", (0.05, 0.45, 0.42)),
    ("maroon", (0.45, 0.05, 0.10)),
)
DENSITY_RANGE = (400.0, 700.0)  # kg/m^3: cardboard packs, wooden blocks, filled cups

# Generated objects may touch: at most this interpenetration (m), well below the validator's 1 mm.
_PLACE_TOL = 1e-4
# The blocked pair: partners overlap along their lengths by this much past each one's centre (m),
# so the finger (2 cm wide) and the palm (4 cm deep) of one object's grasp face the other.
_PAIR_COVER = 0.025
_PAIR_HEIGHT_DIFF = 0.02  # heights within 2 cm: a finger (4.5 cm long) reaches below the partner's top
_STACK_OVERHANG = 0.003  # a stacked box may overhang its base by up to 3 mm (m)
_RESTARTS = 20  # whole-scene attempts before giving up


@dataclass
class PlacedItem:
    """An object being placed: its shape, dimensions (length, width, height; m) and pose."""

    shape: str
    dims: np.ndarray  # box: (length >= width, width, height); cylinder: (diameter, diameter, height)
    xy: np.ndarray
    yaw: float
    z_bottom: float
    fp: Footprint | None = None

    @property
    def top(self) -> float:
        return self.z_bottom + float(self.dims[2])

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit vectors in world x, y of the length (local x) and width (local y) axes."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.array([c, s]), np.array([-s, c])

    def build(self) -> "PlacedItem":
        """Round the pose (10 um, 10 urad) and compute the footprint prism from the rounded values."""
        self.xy = np.round(self.xy, 5)
        self.yaw = round(wrap_yaw(self.yaw), 5)
        self.fp = footprint(self.shape, self.dims, self._position(), np.array([0.0, 0.0, self.yaw]))
        return self

    def _position(self) -> np.ndarray:
        return np.array([self.xy[0], self.xy[1], round(self.z_bottom + float(self.dims[2]) / 2, 6)])


def wrap_yaw(yaw: float) -> float:
    """Yaw in [-pi, pi)."""
    return (yaw + math.pi) % (2 * math.pi) - math.pi


def _check_params(num_objects: int, params: ClutterSpec, table: TableSpec) -> tuple[np.ndarray, np.ndarray]:
    """Validate the generator's parameters; return the region's (x, y) corners."""

    def bad(key: str, problem: str) -> SceneError:
        return SceneError(f"scene.clutter.{key}: {problem}", fix=f"set scene.clutter.{key} to a valid value")

    if num_objects < 0:
        raise SceneError(f"scene.num_objects is {num_objects}", fix="set scene.num_objects to 0 or more")
    for key in ("width_range", "length_range", "height_range", "touching_gap_range"):
        lo_hi = getattr(params, key)
        if len(lo_hi) != 2 or lo_hi[0] > lo_hi[1]:
            raise bad(key, f"must be [min, max] with min <= max, got {list(lo_hi)}")
        if key == "touching_gap_range" and lo_hi[0] < 0:
            raise bad(key, f"gaps must not be negative (objects would interpenetrate), got {list(lo_hi)}")
        if key != "touching_gap_range" and lo_hi[0] <= 0:
            raise bad(key, f"sizes must be positive (m), got {list(lo_hi)}")
    for key in ("cylinder_fraction", "stack_fraction"):
        if not 0.0 <= getattr(params, key) <= 1.0:
            raise bad(key, f"must be in [0, 1], got {getattr(params, key)}")
    if params.max_tries < 1 or params.min_stacks < 0 or params.cluster_count < 0:
        raise bad("max_tries/min_stacks/cluster_count", "max_tries must be >= 1, min_stacks and cluster_count >= 0")
    return placement_region(params.region_min, params.region_max, table, "clutter")


def placement_region(region_min: list[float], region_max: list[float], table: TableSpec,
                     group: str) -> tuple[np.ndarray, np.ndarray]:
    """The (x, y) corners (m, world) of a generator's placement region, checked to lie on the table
    top; ``group`` names the config section (``scene.<group>.region_min``) in the errors."""
    lo, hi = np.asarray(region_min, float), np.asarray(region_max, float)
    if lo.shape != (2,) or hi.shape != (2,) or np.any(hi <= lo):
        raise SceneError(f"scene.{group}.region_min: {list(lo)} must be below region_max {list(hi)} in x and y",
                         fix=f"set scene.{group}.region_min to a valid value")
    half = np.asarray(table.size, float) / 2
    t_lo, t_hi = np.asarray(table.center, float) - half, np.asarray(table.center, float) + half
    if np.any(lo < t_lo - 1e-9) or np.any(hi > t_hi + 1e-9):
        raise SceneError(
            f"the {group} region x {lo[0]}..{hi[0]}, y {lo[1]}..{hi[1]} is not inside the table top "
            f"x {t_lo[0]}..{t_hi[0]}, y {t_lo[1]}..{t_hi[1]}",
            fix=f"shrink scene.{group}.region_min/region_max or enlarge scene.table.size",
        )
    return lo, hi


def _sample_dims(rng: np.random.Generator, shape: str, params: ClutterSpec) -> np.ndarray:
    """(length, width, height) of a box, (diameter, diameter, height) of a cylinder, 0.5 mm steps (m)."""
    w = rng.uniform(*params.width_range)
    h = rng.uniform(*params.height_range)
    if shape == "cylinder":
        dims = np.array([w, w, h])
    else:
        l_lo = max(w, params.length_range[0])
        l_hi = max(l_lo, params.length_range[1])
        dims = np.array([rng.uniform(l_lo, l_hi), w, h])
    dims = np.round(dims * 2000.0) / 2000.0
    dims[0] = max(dims[0], dims[1])  # rounding must not make a box narrower than it is wide
    return dims


class Layout:
    """The objects placed so far and the region they must stay in; collision tests against them."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray) -> None:
        self.lo, self.hi = lo, hi
        self.items: list[PlacedItem] = []

    def fits(self, item: PlacedItem) -> bool:
        """Inside the region and interpenetrating nothing placed (vectorised far-pair rejection first)."""
        fp = item.fp
        assert fp is not None
        if margin_inside_rect(fp, self.lo, self.hi) < 0.0:
            return False
        if not self.items:
            return True
        centers = np.array([it.fp.center for it in self.items])
        radii = np.array([it.fp.radius for it in self.items])
        near = np.nonzero(np.linalg.norm(centers - fp.center, axis=1) < radii + fp.radius + _PLACE_TOL)[0]
        return all(penetration(fp, self.items[j].fp) <= _PLACE_TOL for j in near)

    def add(self, item: PlacedItem) -> PlacedItem:
        self.items.append(item)
        return item


def _beside(
    anchor: PlacedItem, item: PlacedItem, direction: np.ndarray, offset: np.ndarray, gap: float
) -> PlacedItem:
    """Move ``item`` to the ``direction`` side of ``anchor`` (plus ``offset``), ``gap`` m away from it.

    Start from the gap along ``direction`` (exact for parallel faces), then slide along
    ``direction`` until the true footprint distance is ``gap``: moving by d changes the
    distance by at most d, so the iteration approaches from above and never overlaps.
    """
    assert anchor.fp is not None
    probe = PlacedItem(item.shape, item.dims, np.zeros(2), item.yaw, item.z_bottom).build()
    assert probe.fp is not None
    s = anchor.fp.support(direction) + probe.fp.support(-direction) + gap
    base = anchor.xy + offset
    for _ in range(12):
        item.xy = base + s * direction
        item.build()
        dist = signed_distance_2d(anchor.fp, item.fp)
        if abs(dist - gap) < 5e-5 or dist < gap:
            break
        s -= dist - gap
    return item


def _place_cluster(
    rng: np.random.Generator, layout: Layout, members: list[tuple[str, np.ndarray]], params: ClutterSpec, z0: float
) -> bool:
    """Place one cluster: a seed, its blocked partner, then the rest attached to random members."""
    placed: list[PlacedItem] = []
    gap_lo, gap_hi = params.touching_gap_range
    for k, (shape, dims) in enumerate(members):
        for _ in range(params.max_tries):
            item = PlacedItem(shape, dims.copy(), np.zeros(2), 0.0, z0)
            if k == 0:
                item.xy = rng.uniform(layout.lo, layout.hi)
                item.yaw = rng.uniform(-math.pi / 2, math.pi / 2) if shape == "box" else 0.0
                item.build()
            else:
                anchor = placed[0] if k == 1 else placed[int(rng.integers(len(placed)))]
                ex, ey = anchor.axes()
                gap = float(rng.uniform(gap_lo, gap_hi))
                if k == 1:
                    # The blocked pair: near-parallel, side by side across the widths, overlapping lengths.
                    if anchor.shape == "cylinder":
                        theta = rng.uniform(-math.pi, math.pi)
                        direction = np.array([math.cos(theta), math.sin(theta)])
                        item.yaw = theta - math.pi / 2 + rng.uniform(-0.1, 0.1)  # its width axis faces the cup
                        offset = np.zeros(2)
                    else:
                        direction = ey if rng.random() < 0.5 else -ey
                        item.yaw = anchor.yaw + (rng.uniform(-0.1, 0.1) if shape == "box" else 0.0)
                        cover = max(0.0, min(anchor.dims[0], dims[0]) / 2 - _PAIR_COVER)
                        offset = rng.uniform(-cover, cover) * ex
                    lo_h = max(params.height_range[0], anchor.dims[2] - _PAIR_HEIGHT_DIFF)
                    hi_h = min(params.height_range[1], anchor.dims[2] + _PAIR_HEIGHT_DIFF)
                    item.dims[2] = round(float(rng.uniform(lo_h, hi_h)) * 2000.0) / 2000.0
                else:
                    if anchor.shape == "cylinder":
                        theta = rng.uniform(-math.pi, math.pi)
                        direction = np.array([math.cos(theta), math.sin(theta)])
                        offset = np.zeros(2)
                    else:
                        across = rng.random() < 0.75  # mostly beside the long side: that blocks grasps
                        axis, perp, perp_len = (ey, ex, anchor.dims[0]) if across else (ex, ey, anchor.dims[1])
                        direction = axis if rng.random() < 0.5 else -axis
                        offset = rng.uniform(-0.5, 0.5) * perp_len * perp
                    if shape == "box":
                        parallel = rng.random() < 0.6
                        item.yaw = anchor.yaw + rng.uniform(-0.2, 0.2) if parallel else rng.uniform(-math.pi, math.pi)
                if shape == "cylinder":
                    item.yaw = 0.0  # an upright cylinder's yaw is invisible: keep it 0
                _beside(anchor, item, direction, offset, gap)
            if layout.fits(item):
                placed.append(layout.add(item))
                break
        else:
            return False
    return True


def _place_free(
    rng: np.random.Generator, layout: Layout, shape: str, dims: np.ndarray, params: ClutterSpec, z0: float
) -> bool:
    """Place an object anywhere in the region (no neighbour required)."""
    for _ in range(params.max_tries):
        yaw = rng.uniform(-math.pi / 2, math.pi / 2) if shape == "box" else 0.0
        item = PlacedItem(shape, dims.copy(), rng.uniform(layout.lo, layout.hi), yaw, z0).build()
        if layout.fits(item):
            layout.add(item)
            return True
    return False


def _stack_on(rng: np.random.Generator, base: PlacedItem, params: ClutterSpec) -> PlacedItem | None:
    """A smaller box resting on ``base``, roughly centred, inside its top face (3 mm overhang at most)."""
    L, W = float(base.dims[0]), float(base.dims[1])
    m = -_STACK_OVERHANG  # margin from the base's edges (negative: overhang allowed)
    w_lo, w_hi = params.width_range[0], min(params.width_range[1], W - 2 * m)
    if w_hi < w_lo:
        return None
    phi_max = 0.35
    for attempt in range(30):
        w = rng.uniform(w_lo, w_hi)
        phi = rng.uniform(-phi_max, phi_max) * 0.5 ** (attempt // 6)
        c, s = abs(math.cos(phi)), abs(math.sin(phi))
        # Largest length whose rotated rectangle fits in the base's top face (zero offset).
        l_fit = (L / 2 - m - w / 2 * s) * 2 / c
        if s > 1e-9:
            l_fit = min(l_fit, (W / 2 - m - w / 2 * c) * 2 / s)
        l_lo = max(w, params.length_range[0])
        l_hi = min(params.length_range[1], L, l_fit)
        if l_hi < l_lo:
            continue
        length = rng.uniform(l_lo, l_hi)
        dims = np.round(np.array([length, w, rng.uniform(*params.height_range)]) * 2000.0) / 2000.0
        dims[0] = max(dims[0], dims[1])
        ext_x = dims[0] / 2 * c + dims[1] / 2 * s
        ext_y = dims[0] / 2 * s + dims[1] / 2 * c
        slack_x, slack_y = L / 2 - m - ext_x, W / 2 - m - ext_y
        if slack_x < 0 or slack_y < 0:  # rounding pushed it out
            continue
        ex, ey = base.axes()
        # "Centred-ish": within 40% of the free play either way.
        offset = rng.uniform(-0.4, 0.4) * slack_x * ex + rng.uniform(-0.4, 0.4) * slack_y * ey
        return PlacedItem("box", dims, base.xy + offset, base.yaw + phi, base.top).build()
    return None


def object_specs(items: list[PlacedItem], rng: np.random.Generator) -> list[ObjectSpec]:
    """``obj0``.. for the placed items: palette colours shuffled and densities drawn by ``rng``."""
    colours = rng.permutation(len(PALETTE))
    densities = rng.uniform(*DENSITY_RANGE, size=len(items))
    result = []
    for i, item in enumerate(items):
        name, rgb = PALETTE[int(colours[i % len(PALETTE)])]
        if i >= len(PALETTE):  # more objects than colours: darker shades of the palette
            rgb = tuple(c * 0.6 ** (i // len(PALETTE)) for c in rgb)
        result.append(object_spec(i, item, rgb, float(densities[i])))
    return result


def object_spec(index: int, item: PlacedItem, rgb: tuple[float, float, float], density: float) -> ObjectSpec:
    """The spec ``obj{index}`` of a placed item (``world``, m; mass from its volume times ``density``, kg/m^3)."""
    l, w, h = (float(v) for v in item.dims)
    volume = math.pi * (l / 2) ** 2 * h if item.shape == "cylinder" else l * w * h
    pos = item._position()
    return ObjectSpec(
        name=f"obj{index}",
        shape=item.shape,
        size=[l, w, h],
        position=[float(pos[0]), float(pos[1]), float(pos[2])],
        rpy=[0.0, 0.0, float(item.yaw)],
        color=[float(c) for c in rgb] + [1.0],
        mass=round(volume * density, 4),
    )


def plan_counts(num_objects: int, params: ClutterSpec) -> tuple[int, list[int]]:
    """How many stacked boxes and how the ground objects split over clusters (sizes; empty: none)."""
    n = num_objects
    n_tops = 0 if n < 2 else min(n // 2, max(params.min_stacks, int(round(params.stack_fraction * n))))
    ground = n - n_tops
    n_clusters = min(params.cluster_count, ground // 2)
    if n_clusters == 0:
        return n_tops, []
    sizes = [ground // n_clusters + (1 if k < ground % n_clusters else 0) for k in range(n_clusters)]
    return n_tops, sizes


def generate_clutter(num_objects: int, seed: int, params: ClutterSpec, table: TableSpec) -> list[ObjectSpec]:
    """Generate a seeded, thesis-like clutter of ``num_objects`` objects on ``table`` (see the module doc).

    Args:
        num_objects: how many objects (0 gives an empty list).
        seed: the only source of randomness (``np.random.default_rng(seed)``).
        params: sizes, cluster and stack parameters, the placement region (world x, y, m).
        table: the table; objects rest on its top at ``table.height``.

    Returns:
        ``obj0``.. ``obj{N-1}``: the ground objects (clusters in order), then the stacked boxes.

    Raises:
        SceneError: a parameter is invalid, or N objects do not fit in the region after
            ``params.max_tries`` tries per object (and a few whole-scene restarts).
    """
    lo, hi = _check_params(num_objects, params, table)
    if num_objects == 0:
        return []
    rng = np.random.default_rng(seed)
    n_tops, cluster_sizes = plan_counts(num_objects, params)
    n_ground = num_objects - n_tops
    z0 = float(table.height)

    for _ in range(_RESTARTS):
        shapes = ["cylinder" if rng.random() < params.cylinder_fraction else "box" for _ in range(n_ground)]
        cylinders = [i for i, s in enumerate(shapes) if s == "cylinder"]
        missing_boxes = n_tops - (n_ground - len(cylinders))
        if missing_boxes > 0:  # stacks need boxes underneath
            for i in rng.choice(cylinders, size=missing_boxes, replace=False):
                shapes[int(i)] = "box"
        members = [(s, _sample_dims(rng, s, params)) for s in shapes]
        layout = Layout(lo, hi)
        ok, start = True, 0
        for size in cluster_sizes:
            ok = _place_cluster(rng, layout, members[start : start + size], params, z0)
            start += size
            if not ok:
                break
        for shape, dims in members[start:] if ok else []:
            if not _place_free(rng, layout, shape, dims, params, z0):
                ok = False
                break
        if ok and n_tops:
            bases = [it for it in layout.items if it.shape == "box"]
            order = rng.permutation(len(bases))
            tops = []
            for b in order:
                if len(tops) == n_tops:
                    break
                for _ in range(max(1, params.max_tries // 20)):
                    top = _stack_on(rng, bases[int(b)], params)
                    if top is not None and layout.fits(top):
                        tops.append(layout.add(top))
                        break
            ok = len(tops) == n_tops
        if ok:
            return object_specs(layout.items, rng)
    raise SceneError(
        f"could not place {num_objects} objects ({n_tops} stacked, clusters of {cluster_sizes or 'none'}) in the "
        f"clutter region x {lo[0]}..{hi[0]}, y {lo[1]}..{hi[1]} after {_RESTARTS} attempts of "
        f"{params.max_tries} tries per object (seed {seed})",
        fix="lower scene.num_objects, enlarge scene.clutter.region_min/region_max, shrink the size ranges, "
        "or raise scene.clutter.max_tries",
    )
