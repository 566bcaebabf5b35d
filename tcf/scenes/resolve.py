"""From the ``scene`` config to a validated :class:`SceneSpec`, and scene files in and out.

``resolve_scene(cfg)`` picks the source (a scene file, a fixed object list or a seeded
generator), builds the :class:`SceneSpec` and validates it; ``write_scene`` writes a spec
as a YAML scene file that ``scene.file=<path>`` (or :func:`load_scene_file`) loads back.

All geometry is in ``world`` (the robot base frame, z up), metres and radians. The
validator approximates every object by a vertical prism over its footprint
(:mod:`tcf.scenes.geometry`) and checks that the scene is physically plausible before a
robot backend loads it: objects inside the table top, none interpenetrating, none floating.
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import re
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np
import yaml
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import (
    ConfigKeyError,
    InterpolationResolutionError,
    MissingMandatoryValue,
    OmegaConfBaseException,
)

from tcf.errors import SceneError
from tcf.files import SCENE_FILE_MAX_BYTES, load_yaml_bounded, read_text_capped
from tcf.scenes.clutter import generate_clutter
from tcf.scenes.packed import generate_packed
from tcf.scenes.geometry import Footprint, convex_hull_2d, footprint, margin_inside_rect, mesh_extent, penetration
from tcf.scenes.geometry import signed_distance_2d, z_overlap
from tcf.scenes.spec import MATERIALS, SHAPES, BinSpec, ClutterSpec, ObjectSpec, PackedSpec, SceneConfig, SceneSpec, TableSpec

#: Scene files shipped with the package; a relative ``scene.file`` is also looked up here.
SCENE_DATA_DIR = Path(__file__).resolve().parent / "data"

#: Two objects may interpenetrate by up to this much (m): numerical slack, not a real overlap.
OVERLAP_TOL = 1e-3
#: An object rests on a surface when its bottom is within this of the surface (m).
SUPPORT_TOL = 3e-3
#: A footprint may stick out of the table top by this much (m): rounding slack.
TABLE_EDGE_TOL = 1e-4

GENERATORS = ("fixed", "clutter", "packed")

_SCENE_SECTIONS = {"table": TableSpec, "bin": BinSpec, "clutter": ClutterSpec, "packed": PackedSpec}


# --- resolution ---------------------------------------------------------------------------------


def resolve_scene(cfg: SceneConfig | DictConfig | dict, *, base_dir: str | Path | None = None) -> SceneSpec:
    """Resolve the ``scene`` config into a validated :class:`SceneSpec` (``world`` frame, SI units).

    ``cfg.file`` set: the YAML scene file wins (looked up as given, then relative to the
    working directory / Hydra's original working directory, then in ``tcf/scenes/data``).
    Otherwise ``cfg.generator`` is ``fixed`` (``cfg.objects`` as given), ``clutter``
    (``generate_clutter(cfg.num_objects, cfg.seed, cfg.clutter, cfg.table)``) or ``packed``
    (``generate_packed(cfg.num_objects, cfg.seed, cfg.packed, cfg.table)``).

    Args:
        cfg: the ``scene`` node of the composed config, a :class:`SceneConfig`, or a plain mapping
            with the same keys (validated against the schema).
        base_dir: folder relative mesh paths of ``cfg.objects`` are resolved against (default:
            the working directory when the run started).

    Raises:
        SceneError: the file is missing/unreadable/malformed, a key is unknown, the generator is
            unknown, or the resulting scene is invalid (the message names the objects and the fix).
    """
    node, outer_seed = _scene_node(cfg)
    start_dir = Path(base_dir) if base_dir is not None else _start_dir()
    file = node.file
    if file:
        path = _find_scene_file(str(file), start_dir)
        return load_scene_file(path, seed=outer_seed)
    return _build(node, base_dir=start_dir, source="the scene config", seed_fallback=outer_seed)


def load_scene_file(path: str | Path, *, seed: int | Callable[[], int | None] | None = None) -> SceneSpec:
    """Load, resolve and validate a YAML scene file (keys as :class:`SceneConfig`).

    Relative mesh paths in the file are resolved against the file's folder. A ``defaults``
    key (as in the ``conf/scene`` presets) is ignored, so a preset can be loaded as a file.

    Args:
        path: the scene file.
        seed: the seed for ``generator: clutter`` when the file sets none (an int, or a callable
            returning one, so an outer config's seed is only read when needed).
    """
    path = Path(path).expanduser()
    data, text = _read_yaml(path)
    node = _structured_scene(data, source=f"scene file {path}", text=text)
    if node.file:
        raise SceneError(
            f"scene file {path} sets 'file: {node.file}': a scene file cannot point to another one",
            fix=f"remove the 'file' key from {path}, or load {node.file} directly with scene.file=",
        )
    return _build(node, base_dir=path.resolve().parent, source=f"scene file {path}", seed_fallback=seed)


def _build(
    node: DictConfig, *, base_dir: Path, source: str, seed_fallback: int | Callable[[], int | None] | None
) -> SceneSpec:
    """Turn a typed SceneConfig node into a validated SceneSpec."""
    table: TableSpec = _to_object(node.table, source, "table")
    bin_: BinSpec = _to_object(node.bin, source, "bin")
    generator = str(node.generator)
    if generator == "fixed":
        objects = [_to_object(o, source, f"objects[{i}]") for i, o in enumerate(node.objects)]
    elif generator in ("clutter", "packed"):
        if len(node.objects):
            raise SceneError(
                f"{source}: 'objects' lists {len(node.objects)} objects but generator is '{generator}', which ignores them",
                fix="remove 'objects', or set generator: fixed to use exactly those objects",
            )
        seed = _seed_of(node, seed_fallback, source)
        generate = generate_clutter if generator == "clutter" else generate_packed
        objects = generate(int(node.num_objects), seed, _to_object(node[generator], source, generator), table)
    else:
        close = difflib.get_close_matches(generator, GENERATORS, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise SceneError(
            f"{source}: unknown scene generator '{generator}'{hint}; valid generators: {', '.join(GENERATORS)}",
            fix="set scene.generator to 'fixed' (use scene.objects), 'clutter' or 'packed' (seeded clutter or "
            "packed blocks of scene.num_objects objects), or set scene.file to a scene file",
        )
    for obj in objects:  # absolute mesh paths, so a robot backend does not depend on the working directory
        if obj.mesh:
            obj.mesh = str(_mesh_path(obj.mesh, base_dir))
    spec = SceneSpec(name=str(node.name), table=table, bin=bin_, objects=objects)
    validate_scene(spec, base_dir=base_dir, source=source)
    return spec


def _scene_node(cfg: Any) -> tuple[DictConfig, int | Callable[[], int | None] | None]:
    """A typed SceneConfig node for ``cfg`` and a lazy reader of its seed in its own context."""
    if isinstance(cfg, SceneConfig):
        node = OmegaConf.structured(cfg)
    elif isinstance(cfg, DictConfig) and OmegaConf.get_type(cfg) is SceneConfig:
        node = cfg
    elif isinstance(cfg, (DictConfig, dict)):
        if isinstance(cfg, DictConfig):
            try:
                data = OmegaConf.to_container(cfg, resolve=True)
            except OmegaConfBaseException:  # e.g. seed: ${seed} outside a full config
                data = OmegaConf.to_container(cfg, resolve=False)
        else:
            data = dict(cfg)
        original = cfg
        node = _structured_scene(data, source="the scene config", text=None)

        def seed_of_original() -> int | None:
            try:
                value = original.get("seed")
                return None if value is None or (isinstance(value, str) and "${" in value) else int(value)
            except (OmegaConfBaseException, ValueError, TypeError):
                return None

        return node, seed_of_original
    else:
        raise TypeError(f"resolve_scene expects a SceneConfig or a DictConfig, not {type(cfg).__name__}")
    return node, lambda: _try_seed(node)


def _try_seed(node: DictConfig) -> int | None:
    try:
        value = node.seed
    except (InterpolationResolutionError, MissingMandatoryValue):
        return None
    return None if value is None else int(value)


def _seed_of(node: DictConfig, fallback: int | Callable[[], int | None] | None, source: str) -> int:
    """The clutter seed: the node's own when set to a value, else the outer config's, else an error."""
    if not OmegaConf.is_interpolation(node, "seed"):
        seed = _try_seed(node)
        if seed is not None:
            return seed
    # seed is '${seed}': the outer config's seed (a file loaded from a config), else the interpolation in context.
    seed = (fallback() if callable(fallback) else int(fallback)) if fallback is not None else None
    if seed is None:
        seed = _try_seed(node)
    if seed is None:
        raise SceneError(
            f"{source}: generator '{node.generator}' needs a seed, but scene.seed is '${{seed}}' and there is no top-level seed",
            fix="set scene.seed=<int> (or seed: <int> in the scene file), or the top-level seed=<int>",
        )
    return seed


def _to_object(node: Any, source: str, where: str) -> Any:
    try:
        return OmegaConf.to_object(node)
    except OmegaConfBaseException as exc:
        key = getattr(exc, "full_key", "") or ""
        raise SceneError(
            f"{source}: cannot read '{where}{('.' + key) if key else ''}': {str(exc).splitlines()[0]}",
            fix=f"give '{where}' concrete values (an interpolation there does not resolve)",
        ) from exc


def _start_dir() -> Path:
    """The folder relative paths are resolved against: the working directory the run started in."""
    try:
        from hydra.core.hydra_config import HydraConfig
        from hydra.utils import get_original_cwd

        if HydraConfig.initialized():
            return Path(get_original_cwd())
    except (ImportError, ValueError):
        pass
    return Path(os.getcwd())


def _find_scene_file(file: str, start_dir: Path) -> Path:
    path = Path(file).expanduser()
    candidates = [path] if path.is_absolute() else [start_dir / path, SCENE_DATA_DIR / path]
    for candidate in candidates:
        if candidate.exists():
            return candidate
    looked = ", ".join(str(c) for c in candidates)
    raise SceneError(
        f"scene file not found: {file} (looked at: {looked})",
        fix="check scene.file: give an absolute path, or one relative to the working directory "
        "(every run writes its resolved scene as scene.yaml, a loadable scene file)",
    )


def _read_yaml(path: Path) -> tuple[dict, str]:
    """The mapping of a YAML scene file (``defaults`` dropped) and its text."""
    if not path.exists():
        raise SceneError(
            f"scene file not found: {path}",
            fix="check the path (relative paths are resolved against the working directory)",
        )
    try:  # size-capped and strict UTF-8 (tcf.files): /dev/zero or a binary file is one error line
        text = read_text_capped(path, limit=SCENE_FILE_MAX_BYTES, what="scene file", error=SceneError)
    except FileNotFoundError as exc:
        raise SceneError(f"scene file not found: {path}", fix="check the path") from exc
    try:
        data = load_yaml_bounded(text)  # aliases bounded: a "billion laughs" file is refused, not expanded
    except ValueError as exc:
        raise SceneError(
            f"scene file {path} is refused: {exc}",
            fix=f"write the objects of {path} out without anchors/aliases (&name / *name), or with fewer",
        ) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise SceneError(
            f"scene file {path} is not valid YAML{where}: {problem}",
            fix=f"fix the YAML syntax of {path} (indentation, ':' after keys, '-' before list items)",
        ) from exc
    if data is None:
        raise SceneError(f"scene file {path} is empty", fix="write at least 'objects:' (see tcf.scenes.write_scene)")
    if not isinstance(data, dict):
        raise SceneError(
            f"scene file {path} must hold a mapping (name, table, bin, objects, ...), not a {type(data).__name__}",
            fix=f"make the top level of {path} a mapping of SceneConfig keys",
        )
    data.pop("defaults", None)  # a conf/scene preset's Hydra defaults list
    return data, text


def _line_of(text: str | None, key: str) -> str:
    if not text:
        return ""
    match = re.search(rf"^[ \t-]*{re.escape(key)}\s*:", text, flags=re.MULTILINE)
    return f" (line {text.count(chr(10), 0, match.start()) + 1})" if match else ""


def _unknown_key(source: str, where: str, key: str, schema: type, text: str | None) -> SceneError:
    valid = [f.name for f in dataclasses.fields(schema)]
    close = difflib.get_close_matches(key, valid, n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    full = f"{where}.{key}" if where else key
    return SceneError(
        f"{source}: unknown key '{full}'{_line_of(text, key)}; valid keys of {schema.__name__}: {', '.join(valid)}",
        fix=f"{hint}correct or remove '{key}' in {source}",
    )


def _merge_checked(schema: type, value: Any, *, source: str, where: str, text: str | None) -> DictConfig:
    """``value`` merged onto ``schema``'s defaults; errors name ``where``.key and the source."""
    if not isinstance(value, dict):
        raise SceneError(
            f"{source}: '{where}' must be a mapping of {schema.__name__} keys, not {type(value).__name__} {value!r}",
            fix=f"write '{where}' as key: value lines ({', '.join(f.name for f in dataclasses.fields(schema))})",
        )
    try:
        return OmegaConf.merge(OmegaConf.structured(schema), value)
    except ConfigKeyError as exc:
        key = str(exc.key) if exc.key is not None else str(exc.full_key).split(".")[-1]
        err_schema = exc.object_type if dataclasses.is_dataclass(exc.object_type) else schema
        inner = str(exc.full_key).rsplit(".", 1)[0] if "." in str(exc.full_key) else ""
        raise _unknown_key(source, f"{where}.{inner}" if inner else where, key, err_schema, text) from exc
    except OmegaConfBaseException as exc:
        key = str(getattr(exc, "full_key", "") or "")
        raise SceneError(
            f"{source}: bad value for '{where}{('.' + key) if key else ''}': {str(exc).splitlines()[0]}",
            fix=f"give '{where}{('.' + key) if key else ''}' a value of the type {schema.__name__} declares",
        ) from exc


def _structured_scene(data: dict, *, source: str, text: str | None) -> DictConfig:
    """Validate a mapping against :class:`SceneConfig`, key by key, so each error names its key."""
    node = OmegaConf.structured(SceneConfig)
    fields = {f.name for f in dataclasses.fields(SceneConfig)}
    for key, value in data.items():
        key = str(key)
        if key not in fields:
            raise _unknown_key(source, "", key, SceneConfig, text)
        if key == "objects":
            value = [] if value is None else value
            if not isinstance(value, list):
                raise SceneError(
                    f"{source}: 'objects' must be a list of objects, not {type(value).__name__}",
                    fix="write objects as a YAML list: 'objects:' then '- name: ...' items",
                )
            items = []
            for i, item in enumerate(value):
                label = f"objects[{i}]" + (f" ({item['name']})" if isinstance(item, dict) and "name" in item else "")
                items.append(_merge_checked(ObjectSpec, item, source=source, where=label, text=text))
            node.objects = items
        elif key in _SCENE_SECTIONS:
            node[key] = _merge_checked(_SCENE_SECTIONS[key], value, source=source, where=key, text=text)
        else:
            try:
                node[key] = value
            except OmegaConfBaseException as exc:
                raise SceneError(
                    f"{source}: bad value for '{key}': {str(exc).splitlines()[0]}",
                    fix=f"give '{key}' a value of the type SceneConfig declares",
                ) from exc
    return node


def _mesh_path(mesh: str, base_dir: Path | None) -> Path:
    path = Path(mesh).expanduser()
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    return path.resolve() if path.exists() else path


# --- validation ---------------------------------------------------------------------------------


def object_extent(obj: ObjectSpec, base_dir: Path | None = None) -> np.ndarray:
    """Full x, y, z edges (m, the object's own frame) of ``obj``'s bounding box.

    A box's ``size``; a cylinder's (diameter, diameter, height); a mesh's scaled bounding box
    (for a mesh ``size`` holds scale factors, not lengths). The body frame of every backend is
    centred on this box.
    """
    extent = np.asarray(obj.size, dtype=float)
    if obj.shape == "mesh":
        return mesh_extent(_mesh_path(str(obj.mesh), base_dir), extent)
    if obj.shape == "cylinder":
        return np.array([extent[0], extent[0], extent[2]])
    return extent


def object_prism(obj: ObjectSpec, base_dir: Path | None = None) -> Footprint:
    """The vertical prism (footprint and z interval, ``world``, m) that approximates ``obj``."""
    extent = object_extent(obj, base_dir)
    return footprint(obj.shape, extent, np.asarray(obj.position, float), np.asarray(obj.rpy, float))


def _vector_problem(name: str, key: str, value: Iterable[float], length: int) -> str | None:
    try:
        values = [float(v) for v in value]
    except (TypeError, ValueError):
        return f"'{name}': {key} must be {length} numbers, not {value!r}"
    if len(values) != length or not all(np.isfinite(values)):
        return f"'{name}': {key} must be {length} finite numbers, not {values}"
    return None


def _field_problems(obj: ObjectSpec, base_dir: Path | None) -> list[str]:
    """Problems of one object on its own: names, shapes, sizes, masses, mesh files."""
    name = obj.name
    problems: list[str] = []
    if obj.shape not in SHAPES:
        close = difflib.get_close_matches(str(obj.shape), SHAPES, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        problems.append(f"'{name}': unknown shape '{obj.shape}'{hint}: use one of {', '.join(SHAPES)}")
    if obj.material not in MATERIALS:
        problems.append(f"'{name}': unknown material '{obj.material}': use one of {', '.join(MATERIALS)}")
    for key, length in (("size", 3), ("position", 3), ("rpy", 3), ("color", 4)):
        problem = _vector_problem(name, key, getattr(obj, key), length)
        if problem:
            problems.append(problem)
    if not problems:
        if min(obj.size) <= 0:
            problems.append(f"'{name}': size {list(obj.size)} must be positive (m): box x, y, z edges; "
                            "cylinder diameter, diameter, height; mesh scale factors")
        if obj.shape == "cylinder" and abs(obj.size[0] - obj.size[1]) > 1e-9:
            problems.append(f"'{name}': a cylinder's size is (diameter, diameter, height), got {list(obj.size)}: "
                            f"set both first values to the diameter")
        if not all(0.0 <= c <= 1.0 for c in obj.color):
            problems.append(f"'{name}': color {list(obj.color)} must be RGBA values in [0, 1]")
    if not obj.mass > 0:
        problems.append(f"'{name}': mass {obj.mass} must be positive (kg)")
    if not obj.friction >= 0 or not np.isfinite(obj.friction):  # NaN compares false: say so, do not simulate it
        problems.append(f"'{name}': friction {obj.friction} must be a finite number >= 0")
    if not np.isfinite(obj.mass):
        problems.append(f"'{name}': mass {obj.mass} must be a finite number (kg)")
    if obj.shape == "mesh":
        if not obj.mesh:
            problems.append(f"'{name}': shape 'mesh' needs 'mesh: <path of a .obj/.stl file>'")
        else:
            path = _mesh_path(obj.mesh, base_dir)
            if not path.is_file():
                where = f" (relative paths are resolved against {base_dir})" if base_dir else ""
                problems.append(f"'{name}': mesh file not found: {path}{where}: fix the 'mesh' path")
            else:
                try:
                    object_prism(obj, base_dir)
                except SceneError as exc:
                    problems.append(f"'{name}': {exc.one_line()}")
    elif obj.mesh:
        problems.append(f"'{name}': 'mesh: {obj.mesh}' is only used with shape 'mesh' (shape is '{obj.shape}'): "
                        "remove it or set shape: mesh")
    return problems


def _table_problems(table: TableSpec, bin_: BinSpec) -> list[str]:
    problems = []
    numbers = {"table: size": table.size, "table: center": table.center, "table: height": [table.height],
               "table: thickness": [table.thickness], "table: friction": [table.friction],
               "bin: size": bin_.size, "bin: center": bin_.center, "bin: rim_height": [bin_.rim_height],
               "bin: wall": [bin_.wall]}
    for key, values in numbers.items():  # NaN passes every comparison below as false: refuse it first
        if not all(np.isfinite(float(v)) for v in values):
            problems.append(f"{key} {list(values) if len(values) > 1 else values[0]} must be finite numbers (m)")
    if problems:
        return problems
    if len(table.size) != 2 or min(table.size) <= 0 or len(table.center) != 2:
        problems.append(
            f"table: size {list(table.size)} and center {list(table.center)} must be 2 values, size positive (m)"
        )
    if table.thickness <= 0:
        problems.append(f"table: thickness {table.thickness} must be positive (m)")
    if len(bin_.size) != 3 or min(bin_.size) <= 0 or len(bin_.center) != 2:
        problems.append(f"bin: size {list(bin_.size)} must be 3 positive values and center 2 values (m)")
    elif not 0 < bin_.wall < min(bin_.size[:2]) / 2:
        problems.append(f"bin: wall {bin_.wall} must be positive and below half the bin's width (m)")
    if problems:
        return problems
    # The bin stands beside the table: their solids must not interpenetrate.
    t_half, b_half = np.asarray(table.size) / 2, np.asarray(bin_.size[:2]) / 2
    t_lo, t_hi = np.asarray(table.center) - t_half, np.asarray(table.center) + t_half
    b_lo, b_hi = np.asarray(bin_.center) - b_half, np.asarray(bin_.center) + b_half
    overlap_xy = np.minimum(t_hi, b_hi) - np.maximum(t_lo, b_lo)
    overlap_z = min(table.height, bin_.rim_height) - max(table.height - table.thickness, bin_.rim_height - bin_.size[2])
    if min(overlap_xy.min(), overlap_z) > OVERLAP_TOL:
        problems.append(
            f"bin (x {b_lo[0]:.3f}..{b_hi[0]:.3f}, y {b_lo[1]:.3f}..{b_hi[1]:.3f}) overlaps the table "
            f"(x {t_lo[0]:.3f}..{t_hi[0]:.3f}, y {t_lo[1]:.3f}..{t_hi[1]:.3f}) by "
            f"{overlap_xy[0] * 1000:.0f} x {overlap_xy[1] * 1000:.0f} mm: move bin.center or shrink bin.size"
        )
    return problems


def validate_scene(
    spec: SceneSpec,
    *,
    base_dir: str | Path | None = None,
    source: str | None = None,
    overlap_tol: float = OVERLAP_TOL,
    support_tol: float = SUPPORT_TOL,
) -> None:
    """Check that a scene is physically plausible; raise one SceneError listing every problem.

    Checks: unique object names; known shapes and materials; positive sizes and masses; mesh
    files exist (relative to ``base_dir``); every footprint inside the table top; no two
    objects interpenetrating by more than ``overlap_tol`` (m) in 3D (a stacked object only
    touches the one below); every object resting on the table top or on other objects'
    tops (bottom within ``support_tol`` m) with its centre over what supports it.
    """
    where = f"scene '{spec.name}'" + (f" ({source})" if source else "")
    base = Path(base_dir) if base_dir is not None else None
    problems = _table_problems(spec.table, spec.bin)
    seen: dict[str, int] = {}
    for i, obj in enumerate(spec.objects):
        if not isinstance(obj.name, str) or not obj.name:
            problems.append(f"objects[{i}]: name must be a non-empty string")
        elif obj.name in seen:
            problems.append(
                f"objects[{seen[obj.name]}] and objects[{i}] are both named '{obj.name}': names must be unique"
            )
        else:
            seen[obj.name] = i
    bad: set[int] = set()
    for i, obj in enumerate(spec.objects):
        obj_problems = _field_problems(obj, base)
        if obj_problems:
            bad.add(i)
            problems.extend(obj_problems)
    good = [i for i in range(len(spec.objects)) if i not in bad]
    if not any(p.startswith("table") for p in problems):
        problems.extend(_geometry_problems(spec, good, base, overlap_tol, support_tol))
    if problems:
        shown = problems[:12] + ([f"... and {len(problems) - 12} more"] if len(problems) > 12 else [])
        raise SceneError(
            f"{where} is invalid: " + "; ".join(shown),
            fix="edit the listed items" + (f" in {source}" if source else "") + " (world frame, metres; "
            "position is the centre of the shape's bounding box)",
        )


def _geometry_problems(
    spec: SceneSpec, indices: list[int], base: Path | None, overlap_tol: float, support_tol: float
) -> list[str]:
    """Table containment, pairwise interpenetration and support of the objects at ``indices``."""
    problems: list[str] = []
    objs = [spec.objects[i] for i in indices]
    prisms = [object_prism(o, base) for o in objs]
    table = spec.table
    half = np.asarray(table.size, float) / 2
    lo, hi = np.asarray(table.center, float) - half, np.asarray(table.center, float) + half
    h = float(table.height)

    for obj, fp in zip(objs, prisms):
        margin = margin_inside_rect(fp, lo, hi)
        if margin < -TABLE_EDGE_TOL:
            fmin, fmax = fp.bounds()
            problems.append(
                f"'{obj.name}' is not inside the table top: its footprint spans x {fmin[0]:.3f}..{fmax[0]:.3f}, "
                f"y {fmin[1]:.3f}..{fmax[1]:.3f} but the table top is x {lo[0]:.3f}..{hi[0]:.3f}, "
                f"y {lo[1]:.3f}..{hi[1]:.3f} ({-margin * 1000:.1f} mm out): move it onto the table"
            )

    # Pairwise: cheap bounding-circle rejection over all pairs at once, exact test on the rest.
    if len(prisms) > 1:
        centers = np.array([p.center for p in prisms])
        radii = np.array([p.radius for p in prisms])
        near = np.linalg.norm(centers[:, None] - centers[None], axis=2) < (radii[:, None] + radii[None] + overlap_tol)
        for a, b in zip(*np.nonzero(np.triu(near, k=1))):
            depth = penetration(prisms[a], prisms[b])
            if depth > overlap_tol:
                problems.append(
                    f"'{objs[a].name}' and '{objs[b].name}' interpenetrate by {depth * 1000:.1f} mm: "
                    "move them apart, or stack one on the other (its bottom at the other's top)"
                )

    for k, (obj, fp) in enumerate(zip(objs, prisms)):
        bottom = fp.z_min
        rest_z = float(obj.position[2]) + (h - bottom)  # the z that puts its bottom on the table top
        if bottom < h - overlap_tol:
            problems.append(
                f"'{obj.name}' sinks {(h - bottom) * 1000:.1f} mm into the table top (its bottom is at z={bottom:.4f}, "
                f"the table top at z={h:.4f}): set its position z to {rest_z:.4f}"
            )
            continue
        if bottom <= h + support_tol:
            continue  # rests on the table
        supports = [
            j
            for j, other in enumerate(prisms)
            if j != k
            and abs(other.z_max - bottom) <= support_tol
            and signed_distance_2d(fp, other) < -overlap_tol
        ]
        if not supports:
            below = [other.z_max for j, other in enumerate(prisms) if j != k and other.z_max < bottom
                     and signed_distance_2d(fp, other) < -overlap_tol]
            surface = max(below, default=h)
            problems.append(
                f"'{obj.name}' floats: its bottom is at z={bottom:.4f}, {(bottom - surface) * 1000:.1f} mm above "
                f"the surface below it (z={surface:.4f}): set its position z to "
                f"{float(obj.position[2]) - (bottom - surface):.4f} to rest it there"
            )
            continue
        support_pts = np.concatenate([_polygon(prisms[j]) for j in supports])
        hull = convex_hull_2d(support_pts)
        if len(hull) >= 3 and not Footprint(hull.mean(0), hull, 0.0, 0.0, 0.0).contains(fp.center[None])[0]:
            names = ", ".join(f"'{objs[j].name}'" for j in supports)
            problems.append(
                f"'{obj.name}' would tip over: its centre ({fp.center[0]:.3f}, {fp.center[1]:.3f}) is not over "
                f"{names} which it rests on: move it so its centre is above the object below"
            )
    return problems


def _polygon(fp: Footprint, segments: int = 32) -> np.ndarray:
    """The footprint's outline as polygon vertices (a circle sampled at ``segments`` points)."""
    if not fp.is_circle:
        return fp.vertices
    t = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    return fp.center + fp.radius * np.stack([np.cos(t), np.sin(t)], axis=1)


def object_gaps(spec: SceneSpec, base_dir: str | Path | None = None) -> dict[tuple[str, str], float]:
    """Horizontal gap (m, negative: footprints overlap) of every pair whose z intervals overlap."""
    prisms = [object_prism(o, Path(base_dir) if base_dir else None) for o in spec.objects]
    gaps: dict[tuple[str, str], float] = {}
    for a in range(len(prisms)):
        for b in range(a + 1, len(prisms)):
            if z_overlap(prisms[a], prisms[b]) > OVERLAP_TOL:
                gaps[(spec.objects[a].name, spec.objects[b].name)] = signed_distance_2d(prisms[a], prisms[b])
    return gaps


# --- writing ------------------------------------------------------------------------------------


def _plain(value: Any) -> Any:
    """Python scalars/lists/dicts only (numpy values become floats), for YAML."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return float(value)
    if isinstance(value, (np.integer,)) or (isinstance(value, int) and not isinstance(value, bool)):
        return int(value)
    return value


def scene_to_dict(spec: SceneSpec) -> dict:
    """A plain mapping of the scene with :class:`SceneConfig` keys (``generator: fixed``), for YAML/JSON."""
    objects = []
    for obj in spec.objects:
        item = _plain(dataclasses.asdict(obj))
        if item.get("mesh") is None:
            item.pop("mesh", None)
        objects.append(item)
    return {
        "name": spec.name,
        "generator": "fixed",
        "table": _plain(dataclasses.asdict(spec.table)),
        "bin": _plain(dataclasses.asdict(spec.bin)),
        "objects": objects,
    }


class _SceneDumper(yaml.SafeDumper):
    """Lists of numbers on one line ([x, y, z]), everything else block style."""


def _represent_list(dumper: yaml.SafeDumper, data: list) -> yaml.Node:
    flow = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data) and len(data) > 0
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_SceneDumper.add_representer(list, _represent_list)


def write_scene(spec: SceneSpec, path: str | Path) -> Path:
    """Write ``spec`` as a YAML scene file that ``scene.file=<path>`` loads back unchanged.

    Mesh paths inside the destination folder are written relative to it (so the folder can be
    moved); others stay absolute. Returns the path written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = scene_to_dict(spec)
    folder = path.resolve().parent
    for item in data["objects"]:
        if item.get("mesh"):
            mesh = Path(item["mesh"]).resolve()
            if mesh.is_relative_to(folder):
                item["mesh"] = str(mesh.relative_to(folder))
    header = (
        f"# tcf scene '{spec.name}' ({len(spec.objects)} objects), written by tcf.scenes.write_scene.\n"
        "# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.\n"
    )
    path.write_text(header + yaml.dump(data, Dumper=_SceneDumper, sort_keys=False, allow_unicode=True))
    return path
