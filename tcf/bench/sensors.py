"""``tcf-bench bench=sensors``: the depth-sensor study of thesis Sec. 4.2.3 (Fig. 4.19-4.21, Tab. 4.2).

Every scene of ``bench.scenes`` (``conf/scene`` presets or scene files: by default the cluttered
blocks with a stack, the transparent bottle and the metallic jar) is loaded into the configured
robot backend and captured by every sensor of ``bench.sensors`` (by default the Kinect and the
stereo rig with block matching and with semi-global block matching), each built through the
registry exactly as ``sensor=NAME sensor.KEY=VALUE`` would build it. A sensor that is not
registered or cannot be built is reported ``unavailable`` with the reason.

Reported per sensor and scene, against the renderer's ground truth of the same capture
(``Capture.truth``, pixel-aligned with the measured depth):

``rmse_mm``       depth RMSE (mm, z-depth in the camera frame) over the object pixels the sensor
                  measured (object pixels: the ground truth shows a scene object there);
``completeness``  fraction of the object pixels with a measured depth;
``edge_*``        the same over the object pixels within ``bench.edge_band_px`` of an object's
                  outline in the ground truth (``interior_rmse_mm``: the other object pixels);
``iou``           per object, the IoU of its best perceived object with its ground-truth pixels
                  (the perception pipeline with ``bench.segmenter``, :func:`tcf.pipeline.perceive_state`;
                  matching by :func:`tcf.evaluation.segmentation.object_ious`, over all image
                  pixels, so a pixel without depth counts as missed); the table shows the mean and
                  the worst object;
``on``            for scenes with stacked objects (ground truth :func:`tcf.evaluation.resting.resting_on`):
                  whether state generation gives ``(on top bottom)`` for every stacked pair, the
                  perceived objects matched to the scene's by IoU >= ``bench.match_iou``;
``capture_ms``    wall-clock time of ``sensor.capture`` (render included), and ``matching_ms`` the
                  sensor's own stereo-matching stage (``Capture.timings`` keys containing ``match``).

Outputs in the run directory: ``sensors.md`` (the tables), ``sensors_<scene>.png`` per scene
(one row per sensor, the ground truth first: RGB, depth, the cloud seen from the side), and the
figures in ``bench.json``.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tcf.bench.common import format_table
from tcf.config import CONF_DIR
from tcf.errors import ConfigError, PluginError, TcfError
from tcf.evaluation.resting import resting_on
from tcf.evaluation.segmentation import object_ious
from tcf.interfaces.sensor import Capture
from tcf.pipeline import build, make_world, perceive_state
from tcf.registry import BuildContext
from tcf.scenes.resolve import load_scene_file
from tcf.scenes.spec import SceneSpec

log = logging.getLogger("tcf.bench")

NOT_OBJECTS = ("table", "bin", "robot")


@dataclass
class SensorsBenchConfig:
    """Scenes, sensors and the perception used to score them.

    ``sensors``: each entry a sensor config (``{name: stereo, matcher: bm}``: ``name`` selects the
    registered sensor, the other keys override its defaults; for the sensor the main config
    selects, they override ``sensor.*`` of the main config) or just a name.
    ``scenes``: ``conf/scene`` preset names or scene-file paths.
    """

    name: str = "sensors"
    scenes: List[str] = field(
        default_factory=lambda: ["sensor_blocks_stack", "sensor_bottle", "sensor_metal_jar"]
    )
    sensors: List[Any] = field(
        default_factory=lambda: [
            {"name": "kinect"},
            {"name": "stereo", "matcher": "bm"},
            {"name": "stereo", "matcher": "sgbm"},
        ]
    )
    segmenter: str = "lccp"
    min_object_pixels: int = 30  # objects with fewer ground-truth pixels are not scored (IoU)
    match_iou: float = 0.5  # a perceived object stands for a scene object from this IoU on
    edge_band_px: int = 3  # object pixels within this many px of an object's outline are "edge" pixels
    pictures: bool = True
    side_view_margin: float = 0.05  # m around the objects' bounding box in the side views
    seed: Optional[int] = None  # seed of every capture (sensor noise) and perception (RANSAC); None: the top-level seed


# --- configuration helpers ---------------------------------------------------------------
def sensor_node(entry: Any, cfg: DictConfig) -> tuple[str, dict[str, Any]]:
    """(label, sensor config mapping) of one ``bench.sensors`` entry; the label is
    ``name`` or ``name(key=value,...)``."""
    if isinstance(entry, str):
        entry = {"name": entry}
    node = OmegaConf.to_container(entry, resolve=True) if OmegaConf.is_config(entry) else dict(entry)
    if not isinstance(node, dict) or "name" not in node:
        raise ConfigError(
            f"bench.sensors entry {entry!r} has no 'name'",
            "write each entry as a sensor name or {name: NAME, KEY: VALUE}, e.g. {name: stereo, matcher: bm}",
        )
    name = str(node.pop("name"))
    label = name + (f"({','.join(f'{k}={v}' for k, v in node.items())})" if node else "")
    base = cfg.get("sensor")
    if base is not None and base.get("name") == name:
        merged = OmegaConf.merge(base, node)
        node = OmegaConf.to_container(merged, resolve=True)  # type: ignore[assignment]
    return label, {**node, "name": name}


def scene_path(scene: str) -> Path:
    """The scene file of a ``bench.scenes`` entry: a ``conf/scene`` preset name or a path."""
    path = Path(scene).expanduser()
    if path.suffix in (".yaml", ".yml") and path.exists():
        return path
    preset = CONF_DIR / "scene" / f"{scene}.yaml"
    if preset.exists():
        return preset
    presets = sorted(p.stem for p in (CONF_DIR / "scene").glob("*.yaml") if p.stem != "base")
    raise ConfigError(f"bench.scenes: no scene preset or file {scene!r}", f"use a file path or one of {', '.join(presets)}")


def run_config(cfg: DictConfig, scene_file: Path, sensor: dict[str, Any], seed: int) -> DictConfig:
    """``cfg`` with ``scene`` loaded from ``scene_file``, ``sensor`` replaced and ``seed`` set."""
    copy = OmegaConf.create(OmegaConf.to_container(cfg, resolve=False))
    OmegaConf.set_struct(copy, False)
    copy.scene.file = str(scene_file)
    copy.sensor = sensor
    copy.seed = seed
    return copy


# --- metrics -------------------------------------------------------------------------------
def object_pixels(capture: Capture, scene: SceneSpec) -> tuple[np.ndarray, list[str]]:
    """(H, W) int64 ground-truth object index per pixel (index into the scene's object names,
    -1 elsewhere) of the capture's rendered truth, and the names."""
    truth = capture.truth
    if truth is None:
        raise TcfError("the sensor's capture has no ground truth (Capture.truth)", "the sensor must keep the rendered frame")
    names = [o.name for o in scene.objects]
    index = {n: k for k, n in enumerate(names)}
    seg = np.asarray(truth.segmentation)
    gt = np.full(seg.shape, -1, dtype=np.int64)
    for body, name in truth.body_names.items():
        if name in index:
            gt[seg == body] = index[name]
    gt[~np.isfinite(truth.depth)] = -1
    return gt, names


def depth_errors(capture: Capture, mask: np.ndarray) -> tuple[float, float, int]:
    """(RMSE in m, completeness, pixels) of the measured depth against the truth over ``mask``."""
    n = int(mask.sum())
    if n == 0:
        return math.nan, math.nan, 0
    measured = np.asarray(capture.depth)[mask]
    true = np.asarray(capture.truth.depth)[mask]  # type: ignore[union-attr]
    valid = np.isfinite(measured)
    rmse = float(np.sqrt(np.mean((measured[valid] - true[valid]) ** 2))) if valid.any() else math.nan
    return rmse, float(valid.mean()), n


def outline_band(gt: np.ndarray, band: int) -> np.ndarray:
    """(H, W) bool: the object pixels (``gt`` >= 0) within ``band`` px of a change of the
    ground-truth label (an object's outline against the table or another object)."""
    from scipy.ndimage import binary_dilation

    change = np.zeros(gt.shape, dtype=bool)
    horiz = gt[:, 1:] != gt[:, :-1]
    vert = gt[1:, :] != gt[:-1, :]
    change[:, 1:] |= horiz
    change[:, :-1] |= horiz
    change[1:, :] |= vert
    change[:-1, :] |= vert
    if band > 0:
        change = binary_dilation(change, np.ones((2 * band + 1, 2 * band + 1), dtype=bool))
    return change & (gt >= 0)


def expected_on(scene: SceneSpec) -> list[tuple[str, str]]:
    """The scene's ground-truth ``on`` pairs (top, bottom)."""
    return sorted((top, bottom) for top, bottoms in resting_on(scene).items() for bottom in bottoms)


@dataclass
class Measurement:
    """One sensor's figures on one scene (see the module docstring); ``status`` ``ok``,
    ``unavailable`` or ``failed`` with ``reason``."""

    sensor: str
    scene: str
    status: str = "ok"
    reason: str = ""
    rmse_mm: float = math.nan
    completeness: float = math.nan
    edge_rmse_mm: float = math.nan
    edge_completeness: float = math.nan
    interior_rmse_mm: float = math.nan
    objects: dict[str, dict[str, Any]] = field(default_factory=dict)
    perceived: int = 0
    on_expected: list[tuple[str, str]] = field(default_factory=list)
    on_recovered: Optional[bool] = None
    capture_ms: float = math.nan
    matching_ms: Optional[float] = None
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def mean_iou(self) -> float:
        ious = [o["iou"] for o in self.objects.values() if o.get("iou") is not None]
        return float(np.mean(ious)) if ious else math.nan

    @property
    def worst(self) -> str:
        scored = [(o["iou"], n) for n, o in self.objects.items() if o.get("iou") is not None]
        if not scored:
            return "-"
        iou, name = min(scored)
        return f"{name} {iou:.2f}"

    def to_dict(self) -> dict[str, Any]:
        return {
            "sensor": self.sensor, "scene": self.scene, "status": self.status, "reason": self.reason,
            "rmse_mm": _num(self.rmse_mm), "completeness": _num(self.completeness), "mean_iou": _num(self.mean_iou),
            "edge_rmse_mm": _num(self.edge_rmse_mm), "edge_completeness": _num(self.edge_completeness),
            "interior_rmse_mm": _num(self.interior_rmse_mm),
            "objects": self.objects, "perceived_objects": self.perceived,
            "on_expected": [list(p) for p in self.on_expected], "on_recovered": self.on_recovered,
            "capture_ms": _num(self.capture_ms), "matching_ms": self.matching_ms, "timings_s": self.timings,
        }


def _num(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else round(float(x), 4)


def score(capture: Capture, scene: SceneSpec, cfg: DictConfig, bench: SensorsBenchConfig,
          segmenter: Any, checker: Any, m: Measurement) -> Any:
    """Fill ``m`` with the depth, segmentation and ``on`` figures of ``capture``; returns the
    :class:`tcf.pipeline.SceneState` (None when perception failed, with ``m.reason``)."""
    gt, names = object_pixels(capture, scene)
    if gt.shape != np.shape(capture.depth):
        raise TcfError(f"the ground truth {gt.shape} and the measured depth {np.shape(capture.depth)} differ in shape",
                       "Capture.truth must be rendered from the depth image's camera")
    rmse, complete, _ = depth_errors(capture, gt >= 0)
    m.rmse_mm, m.completeness = rmse * 1000.0, complete
    edge = outline_band(gt, bench.edge_band_px)
    e_rmse, e_complete, _ = depth_errors(capture, edge)
    i_rmse, _, _ = depth_errors(capture, (gt >= 0) & ~edge)
    m.edge_rmse_mm, m.edge_completeness, m.interior_rmse_mm = e_rmse * 1000.0, e_complete, i_rmse * 1000.0
    materials = {o.name: o.material for o in scene.objects}
    for k, name in enumerate(names):
        e, c, n = depth_errors(capture, gt == k)
        m.objects[name] = {"material": materials[name], "pixels": n, "rmse_mm": _num(e * 1000.0),
                           "completeness": _num(c), "iou": None, "perceived_as": None}
    try:
        result = perceive_state(capture.cloud, segmenter, checker, cfg)
    except TcfError as exc:  # e.g. no table plane in a poor cloud: a figure of the sensor, not a crash
        m.reason = f"perception failed: {exc}"
        for o in m.objects.values():
            o["iou"] = 0.0 if o["pixels"] >= bench.min_object_pixels else None
        m.on_recovered = False if m.on_expected else None
        return None
    perception = result.perception
    m.perceived = len(perception.objects)
    labels = np.asarray(perception.labels)
    if labels.shape[0] != gt.size:
        m.reason = f"the cloud ({labels.shape[0]} points) is not organized like the image ({gt.size} pixels): no IoU"
        return result
    seg = np.where(labels >= 1, labels - 1, -1)
    matched: dict[str, str] = {}
    for s in object_ious(seg, gt.reshape(-1), min_points=bench.min_object_pixels):
        name = names[s.object_id]
        m.objects[name]["iou"] = round(s.iou, 4)
        if s.segment >= 0 and s.iou >= bench.match_iou:
            matched[name] = perception.objects[s.segment].name
            m.objects[name]["perceived_as"] = matched[name]
    if m.on_expected:
        facts = result.state.state.facts if result.state is not None else set()
        m.on_recovered = all(
            top in matched and bottom in matched and ("on", matched[top], matched[bottom]) in facts
            for top, bottom in m.on_expected
        )
    return result


# --- pictures --------------------------------------------------------------------------------
def _side_points(cloud_xyz: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The finite points (m, world) inside the box [lo, hi]."""
    xyz = cloud_xyz[np.all(np.isfinite(cloud_xyz), axis=1)]
    keep = np.all((xyz >= lo) & (xyz <= hi), axis=1)
    return xyz[keep]


def image_window(capture: Capture, lo: np.ndarray, hi: np.ndarray, pad: int = 10) -> tuple[slice, slice]:
    """(rows, cols) of the capture's image that show the world box [lo, hi] (m), ``pad`` px
    wider, clipped to the image; the whole image when the box is behind the camera."""
    h, w = np.shape(capture.depth)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    cam = capture.pose.inverse().apply(corners)
    if np.any(cam[:, 2] <= 0):
        return slice(0, h), slice(0, w)
    k = capture.intrinsics
    u = k.fx * cam[:, 0] / cam[:, 2] + k.cx
    v = k.fy * cam[:, 1] / cam[:, 2] + k.cy
    u0, u1 = int(np.clip(np.floor(u.min()) - pad, 0, w - 1)), int(np.clip(np.ceil(u.max()) + pad, 1, w))
    v0, v1 = int(np.clip(np.floor(v.min()) - pad, 0, h - 1)), int(np.clip(np.ceil(v.max()) + pad, 1, h))
    if u1 <= u0 or v1 <= v0:
        return slice(0, h), slice(0, w)
    return slice(v0, v1), slice(u0, u1)


def write_pictures(path: Path, scene: SceneSpec, rows: list[tuple[str, Capture]], margin: float) -> Path:
    """One PNG: a row per (label, capture) with the RGB image and the depth image cropped to the
    objects (:func:`image_window`; the same colour range for every row, black = no depth) and the cloud seen from the side (looking along world
    +y: world x decreasing to the right, as the camera at large x sees the table, z up; m), within
    ``margin`` (m) of the objects' bounding box. matplotlib when installed, else cv2 tiles."""
    from tcf.scenes.resolve import object_prism

    prisms = [object_prism(o) for o in scene.objects]
    bounds = [p.bounds() for p in prisms]
    lo = np.array([*np.min([b[0] for b in bounds], axis=0) - margin, scene.table.height - 0.01])
    hi = np.array([*np.max([b[1] for b in bounds], axis=0) + margin, max(p.z_max for p in prisms) + margin])
    depths = [np.asarray(c.depth)[image_window(c, lo, hi)] for _, c in rows]
    finite = np.concatenate([d[np.isfinite(d)] for d in depths]) if depths else np.zeros(0)
    dmin, dmax = (float(np.percentile(finite, 1)), float(np.percentile(finite, 99))) if finite.size else (0.0, 1.0)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return _write_pictures_cv2(path, rows, lo, hi, dmin, dmax)

    fig, axes = plt.subplots(len(rows), 3, figsize=(15, 3.4 * len(rows)), squeeze=False,
                             gridspec_kw={"wspace": 0.35})
    for r, (label, cap) in enumerate(rows):
        win = image_window(cap, lo, hi)
        axes[r, 0].imshow(cap.rgb[win])
        axes[r, 0].set_title(f"{label}: RGB", fontsize=9)
        depth = np.ma.masked_invalid(np.asarray(cap.depth)[win])
        cmap = plt.get_cmap("viridis").copy()
        cmap.set_bad("black")
        im = axes[r, 1].imshow(depth, cmap=cmap, vmin=dmin, vmax=dmax)
        axes[r, 1].set_title(f"{label}: depth (m), black = none", fontsize=9)
        fig.colorbar(im, ax=axes[r, 1], fraction=0.046)
        for ax in axes[r, :2]:
            ax.set_xticks([])
            ax.set_yticks([])
        pts = _side_points(cap.cloud.xyz, lo, hi)
        colours = None
        if cap.cloud.rgb is not None and len(pts):
            finite = np.all(np.isfinite(cap.cloud.xyz), axis=1)
            xyz = cap.cloud.xyz[finite]
            inside = np.all((xyz >= lo) & (xyz <= hi), axis=1)
            colours = np.asarray(cap.cloud.rgb)[finite][inside] / 255.0
        axes[r, 2].scatter(pts[:, 0], pts[:, 2], s=0.3, c=colours if colours is not None else "k")
        axes[r, 2].set_xlim(hi[0], lo[0])  # the camera looks towards -x: near objects on the right
        axes[r, 2].set_ylim(lo[2], hi[2])
        axes[r, 2].set_aspect("equal")
        axes[r, 2].set_xlabel("world x (m)")
        axes[r, 2].set_ylabel("world z (m)")
        axes[r, 2].set_title(f"{label}: cloud from the side ({len(pts)} points)", fontsize=9)
    fig.suptitle(f"scene {scene.name}")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def _write_pictures_cv2(path: Path, rows: list[tuple[str, Capture]], lo: np.ndarray, hi: np.ndarray,
                        dmin: float, dmax: float) -> Path:
    """The same tiles as :func:`write_pictures` without matplotlib: cv2 images with captions."""
    import cv2

    tiles = []
    for label, cap in rows:
        win = image_window(cap, lo, hi)
        d = np.asarray(cap.depth)[win]
        h, w = d.shape
        rgb = cv2.cvtColor(np.ascontiguousarray(cap.rgb[win]), cv2.COLOR_RGB2BGR)
        scaled = np.clip((d - dmin) / max(dmax - dmin, 1e-6), 0, 1)
        depth = cv2.applyColorMap((np.nan_to_num(scaled) * 255).astype(np.uint8), cv2.COLORMAP_VIRIDIS)
        depth[~np.isfinite(d)] = 0
        side = np.full((h, w, 3), 255, np.uint8)
        pts = _side_points(cap.cloud.xyz, lo, hi)
        if len(pts):
            scale = min(w / (hi[0] - lo[0]), h / (hi[2] - lo[2]))
            u = ((hi[0] - pts[:, 0]) * scale).astype(int).clip(0, w - 1)
            v = (h - 1 - (pts[:, 2] - lo[2]) * scale).astype(int).clip(0, h - 1)
            side[v, u] = 0
        row = np.hstack([rgb, depth, side])
        cv2.putText(row, label, (10, 25), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (0, 0, 255), 2)
        tiles.append(row)
    width = max(t.shape[1] for t in tiles)
    tiles = [np.pad(t, ((0, 0), (0, width - t.shape[1]), (0, 0)), constant_values=255) for t in tiles]
    cv2.imwrite(str(path), np.vstack(tiles))
    return path


def _truth_capture(capture: Capture) -> Capture:
    """A :class:`Capture` of the ground truth itself (for the pictures' first row)."""
    from tcf.camera import cloud_from_depth

    t = capture.truth
    return Capture(cloud_from_depth(t.depth, t.rgb[..., :3], t.camera), t.rgb[..., :3], t.depth,  # type: ignore[union-attr]
                   capture.intrinsics, capture.pose, t)


# --- the benchmark -----------------------------------------------------------------------------
def _fmt(x: Any, spec: str = ".1f") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return format(x, spec)


def _tables(results: list[Measurement]) -> str:
    main = [[m.sensor, m.scene, m.status if not m.reason or m.status != "ok" else "ok*",
             _fmt(m.rmse_mm), _fmt(m.interior_rmse_mm), _fmt(m.edge_rmse_mm), _fmt(m.completeness, ".3f"),
             _fmt(m.edge_completeness, ".3f"), _fmt(m.mean_iou, ".2f"), m.worst,
             "-" if m.on_recovered is None else ("yes" if m.on_recovered else "no"),
             _fmt(m.capture_ms, ".0f"), _fmt(m.matching_ms, ".0f")] for m in results]
    text = format_table(["sensor", "scene", "status", "rmse mm", "inner mm", "edge mm", "complete", "edge compl",
                         "mean IoU", "worst IoU", "on",
                         "capture ms", "matching ms"], main)
    per_object = [[m.sensor, m.scene, name, o["material"], o["pixels"], _fmt(o["rmse_mm"]),
                   _fmt(o["completeness"], ".3f"), _fmt(o["iou"], ".2f"), o["perceived_as"] or "-"]
                  for m in results if m.status == "ok" for name, o in m.objects.items()]
    text += "\n\nper object (object pixels of the ground truth):\n" + format_table(
        ["sensor", "scene", "object", "material", "pixels", "rmse mm", "complete", "IoU", "perceived"], per_object)
    notes = [f"- {m.sensor} on {m.scene}: {m.status}: {m.reason}" for m in results if m.reason]
    if notes:
        text += "\n\nnotes (* in status):\n" + "\n".join(notes)
    return text


def _run_dir(run_dir: Path | None) -> Path:
    if run_dir is not None:
        return run_dir
    try:
        from tcf.app import run_dir_of_job

        return run_dir_of_job()
    except ValueError:  # not inside a Hydra job
        return Path.cwd()


def run(cfg: DictConfig, bench: SensorsBenchConfig, run_dir: Path | None = None) -> dict[str, Any]:
    """Run the study; returns the table and the JSON-ready figures, and writes ``sensors.md``
    and the pictures into ``run_dir`` (default: the Hydra job's run directory)."""
    out_dir = _run_dir(run_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    seed = int(cfg.seed if bench.seed is None else bench.seed)
    ctx = BuildContext(seed=seed, run_dir=out_dir)
    # The main config's segmenter (with its overrides) when it is the one asked for.
    chosen = cfg.segmenter if cfg.get("segmenter") is not None and cfg.segmenter.name == bench.segmenter else None
    segmenter = build("segmenter", OmegaConf.create({"segmenter": chosen or {"name": bench.segmenter}}), ctx)
    checker = build("collision", cfg, ctx)
    sensors = [sensor_node(entry, cfg) for entry in bench.sensors]
    results: list[Measurement] = []
    pictures: list[str] = []
    for scene_name in bench.scenes:
        path = scene_path(scene_name)
        scene_spec = load_scene_file(path, seed=seed)
        rows: list[tuple[str, Capture]] = []
        for label, node in sensors:
            m = Measurement(label, scene_spec.name, on_expected=expected_on(scene_spec))
            results.append(m)
            job = run_config(cfg, path, node, seed)
            try:
                world = make_world(job, out_dir)
            except PluginError as exc:
                m.status, m.reason = "unavailable", str(exc).splitlines()[0]
                log.warning("bench sensors: %s unavailable: %s", label, m.reason)
                continue
            except TcfError as exc:
                m.status, m.reason = "failed", f"building the world or sensor: {exc}".splitlines()[0]
                log.warning("bench sensors: %s on %s failed: %s", label, scene_spec.name, m.reason)
                continue
            try:
                t0 = time.perf_counter()
                capture = world.sensor.capture(world.robot)
                m.capture_ms = (time.perf_counter() - t0) * 1000.0
                m.timings = {k: round(float(v), 4) for k, v in capture.timings.items()}
                matching = [v for k, v in capture.timings.items() if "match" in k]
                m.matching_ms = round(1000.0 * float(sum(matching)), 1) if matching else None
                score(capture, world.scene, job, bench, segmenter, checker, m)
            except TcfError as exc:
                m.status, m.reason = "failed", str(exc).splitlines()[0]
                log.warning("bench sensors: %s on %s failed: %s", label, scene_spec.name, m.reason)
                continue
            finally:
                world.close()
            if not rows:
                rows.append((f"truth ({label} view)", _truth_capture(capture)))
            rows.append((label, capture))
            log.info("bench sensors: %s on %s: rmse %.1f mm, complete %.3f, mean IoU %.2f, on %s, %.0f ms",
                     label, scene_spec.name, m.rmse_mm, m.completeness, m.mean_iou, m.on_recovered, m.capture_ms)
        if bench.pictures and rows:
            pictures.append(write_pictures(out_dir / f"sensors_{scene_spec.name}.png", scene_spec, rows,
                                           bench.side_view_margin).name)

    table = _tables(results)
    header = (f"# tcf-bench bench=sensors\n\nThesis Sec. 4.2.3 / Tab. 4.2. Seed {seed}, segmenter "
              f"{bench.segmenter}. Depth RMSE and completeness over the object pixels of the rendered "
              "ground truth; IoU of each object's best perceived object over all its ground-truth pixels; "
              "`on`: every stacked pair recovered by state generation.\n\n")
    pics = "".join(f"![{p}]({p})\n" for p in pictures)
    (out_dir / "sensors.md").write_text(header + "```\n" + table + "\n```\n\n" + pics)
    return {"table": table,
            "figures": {"sensors": [m.to_dict() for m in results], "pictures": pictures,
                        "sensors_md": str((out_dir / "sensors.md").resolve())}}
