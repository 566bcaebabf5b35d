"""The seeded packed-blocks generator: rows, grids and rings of touching blocks, some stacked.

The adversarial layouts of the push-grasp literature: cubes and short blocks of 4-6 cm
(``block_range``, footprint edges; ``height_range``) placed face to face at gaps of
``gap_range`` (0-2 mm by default), so that every ground block touches a neighbour and the
open gripper closing across that neighbour hits it. A scene is one or more *groups*
(at most ``max_group`` blocks each), each laid out as

* ``row``: blocks in a line, face to face along the row;
* ``grid``: two or three such rows side by side (each block's near face on the row's line);
* ``ring``: blocks around a circle, each turned to face the centre, adjacent ones touching.

``stack_fraction`` of the objects are smaller blocks resting centred on a ground block (never
more than a third). Each group's centre and yaw are drawn inside the placement region
(``region_min``/``region_max``, world x, y) by rejection sampling (``max_tries`` per group,
a few whole-scene restarts), with no interpenetration and at least ``group_gap`` between
groups (so the groups are separate piles, not one). Randomness comes only from
``np.random.default_rng(seed)``. Objects are named, coloured and weighed like the clutter's
(:func:`tcf.scenes.clutter.object_specs`); all values ``world``, SI units.
"""

from __future__ import annotations

import math

import numpy as np

from tcf.errors import SceneError
from tcf.scenes.clutter import Layout, PlacedItem, object_specs, placement_region
from tcf.scenes.geometry import signed_distance_2d
from tcf.scenes.spec import PackedSpec, TableSpec

LAYOUTS = ("row", "grid", "ring")
_RESTARTS = 20
_MM = 2000.0  # sizes are rounded to 0.5 mm


def _check(num_objects: int, params: PackedSpec, table: TableSpec) -> tuple[np.ndarray, np.ndarray]:
    """Validate the parameters; return the region's (x, y) corners."""

    def bad(key: str, problem: str) -> SceneError:
        return SceneError(f"scene.packed.{key}: {problem}", fix=f"set scene.packed.{key} to a valid value")

    if num_objects < 0:
        raise SceneError(f"scene.num_objects is {num_objects}", fix="set scene.num_objects to 0 or more")
    for key in ("block_range", "height_range", "gap_range"):
        lo_hi = list(getattr(params, key))
        if len(lo_hi) != 2 or lo_hi[0] > lo_hi[1] or lo_hi[0] < 0 or (key != "gap_range" and lo_hi[0] == 0):
            raise bad(key, f"must be [min, max] with 0 {'<=' if key == 'gap_range' else '<'} min <= max (m), got {lo_hi}")
    unknown = [k for k in params.layouts if k not in LAYOUTS]
    if unknown or not params.layouts:
        raise bad("layouts", f"unknown or empty {list(params.layouts)}; choose among {', '.join(LAYOUTS)}")
    if not 0.0 <= params.stack_fraction <= 1.0:
        raise bad("stack_fraction", f"must be in [0, 1], got {params.stack_fraction}")
    if params.max_group < 2 or params.max_tries < 1 or params.group_gap < 0:
        raise bad("max_group", "max_group must be >= 2, max_tries >= 1 and group_gap >= 0")
    return placement_region(params.region_min, params.region_max, table, "packed")


def _blocks(rng: np.random.Generator, n: int, params: PackedSpec) -> list[np.ndarray]:
    """``n`` block sizes (length along the row >= 0, width across it, height; m)."""
    out = []
    for _ in range(n):
        dims = np.array([rng.uniform(*params.block_range), rng.uniform(*params.block_range),
                         rng.uniform(*params.height_range)])
        out.append(np.round(dims * _MM) / _MM)
    return out


def _rows(rng: np.random.Generator, dims: list[np.ndarray], n_rows: int, params: PackedSpec) -> list[PlacedItem]:
    """Blocks in ``n_rows`` rows in a local frame (x along the rows): faces touching along x, rows side by side."""
    per_row = [dims[k::n_rows] for k in range(n_rows)]
    items: list[PlacedItem] = []
    line = 0.0  # the current row's near face (local y, m)
    for row in per_row:
        x = 0.0
        far = line
        for d in row:
            x += float(d[0]) / 2
            items.append(PlacedItem("box", d, np.array([x, line + float(d[1]) / 2]), 0.0, 0.0))
            x += float(d[0]) / 2 + float(rng.uniform(*params.gap_range))
            far = max(far, line + float(d[1]))
        line = far + float(rng.uniform(*params.gap_range))
    return items


def _ring(rng: np.random.Generator, dims: list[np.ndarray], params: PackedSpec) -> list[PlacedItem]:
    """Blocks around a circle in a local frame, local x radial: the smallest radius at which neighbours are ``gap`` apart."""
    m = len(dims)
    gap = float(rng.uniform(*params.gap_range))
    edge = max(max(float(d[0]), float(d[1])) for d in dims)
    dims = [np.array([edge, edge, d[2]]) for d in dims]  # one footprint: every neighbour pair touches

    def place(r: float) -> list[PlacedItem]:
        out = []
        for k, d in enumerate(dims):
            phi = 2 * math.pi * k / m
            out.append(PlacedItem("box", d, r * np.array([math.cos(phi), math.sin(phi)]), phi, 0.0).build())
        return out

    lo, hi = 0.0, edge * m  # hi: far apart
    for _ in range(40):
        mid = (lo + hi) / 2
        items = place(mid)
        if signed_distance_2d(items[0].fp, items[1].fp) < gap:
            lo = mid
        else:
            hi = mid
    return place(hi)


def _group(rng: np.random.Generator, n: int, params: PackedSpec) -> list[PlacedItem]:
    """One group of ``n`` ground blocks in a layout the seed chooses among those that suit ``n``."""
    choices = [k for k in params.layouts if not (k == "ring" and n < 4) and not (k == "grid" and n < 4)] or ["row"]
    kind = choices[int(rng.integers(len(choices)))]
    dims = _blocks(rng, n, params)
    if kind == "row":
        return _rows(rng, dims, 1, params)
    if kind == "grid":
        return _rows(rng, dims, 2 if n < 9 or rng.random() < 0.5 else 3, params)
    return _ring(rng, dims, params)


def _posed(items: list[PlacedItem], center: np.ndarray, yaw: float, z0: float) -> list[PlacedItem]:
    """The local layout turned by ``yaw`` about its bounding box centre and moved to ``center`` (world)."""
    xy = np.array([it.xy for it in items])
    mid = (xy.min(axis=0) + xy.max(axis=0)) / 2
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    return [PlacedItem("box", it.dims.copy(), center + rot @ (it.xy - mid), it.yaw + yaw, z0).build() for it in items]


def _top_on(rng: np.random.Generator, base: PlacedItem, params: PackedSpec) -> PlacedItem:
    """A block centred on ``base`` (same yaw), no larger than its top face, from ``block_range``'s lower end."""
    lo = min(params.block_range[0], float(base.dims[0]), float(base.dims[1]))
    dims = np.array([rng.uniform(lo, min(float(base.dims[0]), params.block_range[1])),
                     rng.uniform(lo, min(float(base.dims[1]), params.block_range[1])),
                     rng.uniform(*params.height_range)])
    dims = np.minimum(np.round(dims * _MM) / _MM, [base.dims[0], base.dims[1], np.inf])
    return PlacedItem("box", dims, base.xy.copy(), base.yaw, base.top).build()


def group_sizes(num_objects: int, params: PackedSpec) -> tuple[int, list[int]]:
    """How many stacked blocks, and the ground blocks per group (as even as ``max_group`` allows)."""
    n_tops = min(num_objects // 3, int(round(params.stack_fraction * num_objects)))
    ground = num_objects - n_tops
    if ground == 0:
        return n_tops, []
    groups = math.ceil(ground / params.max_group)
    return n_tops, [ground // groups + (1 if k < ground % groups else 0) for k in range(groups)]


def generate_packed(num_objects: int, seed: int, params: PackedSpec, table: TableSpec) -> list:
    """Generate a seeded packed scene of ``num_objects`` blocks on ``table`` (see the module doc).

    Returns:
        ``obj0``.. ``obj{N-1}`` (:class:`tcf.scenes.spec.ObjectSpec`): the ground blocks group by
        group, then the stacked ones.

    Raises:
        SceneError: a parameter is invalid, or the groups do not fit in the region.
    """
    lo, hi = _check(num_objects, params, table)
    if num_objects == 0:
        return []
    rng = np.random.default_rng(seed)
    n_tops, sizes = group_sizes(num_objects, params)
    z0 = float(table.height)
    for _ in range(_RESTARTS):
        layout = Layout(lo, hi)
        ok = True
        for n in sizes:
            local = _group(rng, n, params)
            for _ in range(params.max_tries):
                items = _posed(local, rng.uniform(lo, hi), float(rng.uniform(-math.pi, math.pi)), z0)
                if all(layout.fits(it) for it in items) and all(
                    signed_distance_2d(it.fp, other.fp) >= params.group_gap for it in items for other in layout.items
                ):
                    for it in items:
                        layout.add(it)
                    break
            else:
                ok = False
                break
        if not ok:
            continue
        ground = list(layout.items)
        for b in rng.permutation(len(ground))[:n_tops]:
            layout.add(_top_on(rng, ground[int(b)], params))
        return object_specs(layout.items, rng)
    raise SceneError(
        f"could not place {num_objects} packed blocks (groups of {sizes}, {n_tops} stacked) in the region "
        f"x {lo[0]}..{hi[0]}, y {lo[1]}..{hi[1]} after {_RESTARTS} attempts (seed {seed})",
        fix="lower scene.num_objects, raise scene.packed.max_group, enlarge scene.packed.region_min/region_max "
        "or lower scene.packed.group_gap",
    )
