"""``tcf-perceive``: perception and state generation of one point cloud.

``tcf-perceive input=FILE`` reads a ``.pcd``/``.ply``/``.xyz``/``.npz`` cloud (organized or
not, NaNs allowed; ``input=FILE`` is shorthand for ``input.file=FILE``); without ``input``
it captures the configured simulated scene with the configured sensor. It writes, to the
Hydra run directory or ``output_dir=DIR``:

- ``perception.json``: the plane (coefficients in the input frame), table inlier count, the
  objects (id, point count, centroid, box dims, dir1..dir4), every predicate with push lengths
  and costs, and the stage timings;
- ``labels.npy``: int32, one per input point in file order: -1 unassigned or filtered, 0 table,
  k >= 1 object ``o{k-1}``;
- ``segmented.ply``: the cloud coloured by label; ``objects.png``: a top view of the object
  models with their pushing directions; ``overlay.png`` (organized clouds with colour): the
  colour image with each segment tinted and named, and a legend;
- ``state.json``: the symbolic state in the format ``tcf-plan state=FILE`` reads (not for a bare table).

An RGB-D pair (``input.depth=`` ``input.intrinsics=`` [``input.color=`` ``input.depth_scale=``]),
``input.scale``, ``input.max_depth`` and ``input.crop``: :mod:`tcf.perception.inputs`.
"""

from __future__ import annotations

import json
import logging
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from tcf.app import emit_result, hydra_app, run_dir_of_job
from tcf.cloud import PointCloud
from tcf.errors import ConfigError, InputFileError
from tcf.perception.inputs import load_input
from tcf.pipeline import build, make_world, perceive_state
from tcf.pose import Pose
from tcf.registry import BuildContext
from tcf.rundir import claim_run_dir
from tcf.symbolic import format_fact

log = logging.getLogger("tcf")
_INPUT_KEYS = ("file", "depth", "color", "intrinsics")


def _has_input(inp: Any) -> bool:
    """True when the run perceives a file or an RGB-D pair, not a fresh simulated capture."""
    return any(inp.get(k) for k in _INPUT_KEYS)


def parse_extrinsics(value: Any) -> Pose:
    """The camera pose ``world`` <- ``camera`` from 16, 7 or 6 numbers or a .npy/.txt 4x4 file (m, rad)."""
    if isinstance(value, str):
        path = Path(value).expanduser()
        if not path.is_file():
            raise InputFileError(f"extrinsics file not found: {path}", "give input.extrinsics=PATH of a 4x4 .npy or .txt matrix")
        try:
            matrix = np.load(path) if path.suffix == ".npy" else np.loadtxt(path)
            values = np.asarray(matrix, float).reshape(-1)
        except (OSError, ValueError, TypeError, UnicodeDecodeError) as exc:
            raise InputFileError(f"cannot read extrinsics {path}: {exc}", "write a 4x4 matrix with numpy.save or savetxt") from exc
    else:
        values = np.asarray(OmegaConf.to_container(value) if OmegaConf.is_config(value) else value, float).reshape(-1)
    if values.size == 16:
        return Pose.from_matrix(values.reshape(4, 4), "world", "camera", what="input.extrinsics")
    if values.size == 7:
        return Pose.from_quat(values[:3], values[3:], "world", "camera")
    if values.size == 6:
        return Pose.from_rpy(values[:3], values[3:], "world", "camera")
    raise ConfigError(
        f"input.extrinsics has {values.size} numbers",
        "give 16 (row-major 4x4), 7 (x y z qx qy qz qw) or 6 (x y z roll pitch yaw) numbers, or a file path",
    )


def label_colours(labels: np.ndarray) -> np.ndarray:
    """(N, 3) uint8: table grey, unassigned black, objects from the drawing palette."""
    from tcf.drawing import PALETTE

    palette = np.array(PALETTE, np.uint8)
    rgb = np.zeros((len(labels), 3), np.uint8)
    rgb[labels == 0] = (150, 150, 150)
    obj = labels > 0
    rgb[obj] = palette[(labels[obj] - 1) % len(palette)]
    return rgb


def state_record(state: Any) -> dict[str, Any]:
    """JSON form of a StateResult: facts, push lengths/costs, timings, query counts."""
    pushes = {
        f"{o} {d}": {"length": round(float(state.push_lengths[(o, d)]), 4), "cost": int(state.push_costs[(o, d)])}
        for (o, d) in sorted(state.push_lengths)
    }
    return {
        "facts": sorted(format_fact(f) for f in state.state.facts),
        "pushes": pushes,
        "timings": {k: float(v) for k, v in state.timings.items()},
        "narrow_phase_queries": int(state.narrow_phase_queries),
    }


def perceive_task(cfg: DictConfig) -> dict:
    """Perceive the input cloud (or a fresh capture) and write the run's files."""
    t_start = time.perf_counter()
    run_dir = Path(cfg.output_dir) if cfg.output_dir else run_dir_of_job()
    claim_run_dir(run_dir, exclusive=False, key="output_dir")  # created and writable, or one error line
    ctx = BuildContext(seed=int(cfg.seed), run_dir=run_dir)
    to_input_frame: Pose | None = None
    robot_gripper = None  # a cloud file comes without a robot: the configured state.gripper as is
    if _has_input(cfg.input):
        cloud, source = load_input(cfg.input)
        name = source.get("file") or source.get("depth")
        if cfg.input.extrinsics is not None and cloud.frame != "camera":  # never ignored silently
            raise ConfigError(
                f"input.extrinsics is given but input.frame is {cloud.frame!r}: the cloud would not be moved",
                "add input.frame=camera when the file's points are in the sensor frame, or drop input.extrinsics")
        if cfg.input.extrinsics is not None and cloud.frame == "camera":
            camera_in_world = parse_extrinsics(cfg.input.extrinsics)
            cloud = cloud.transformed(camera_in_world)
            to_input_frame = camera_in_world.inverse()
            source["extrinsics"] = camera_in_world.to_dict()
        log.info("read %s: %d points (%d finite) in %s", name, len(cloud), cloud.num_valid, source["frame"])
        invalid = len(cloud) - cloud.num_valid
        if invalid and cloud.num_valid:
            # A notice, not an error: organized clouds mark missing depth with NaN. No point at
            # all left is an error of perception (NoValidPointsError), raised below.
            log.warning("%s: %d of %d points are NaN or infinite: ignored (label -1 in labels.npy)",
                        name, invalid, len(cloud))
    else:
        world = make_world(cfg, run_dir)
        try:
            cloud = world.sensor.capture(world.robot).cloud
            robot_gripper = world.robot.arm.gripper
        finally:
            world.close()
        source = {"scene": world.scene.name, "sensor": cfg.sensor.name, "robot": cfg.robot.name, "frame": cloud.frame}

    segmenter = build("segmenter", cfg, ctx)
    checker = build("collision", cfg, ctx)
    result = perceive_state(cloud, segmenter, checker, cfg, robot_gripper)
    perception = result.perception
    plane = perception.plane if to_input_frame is None else perception.plane.transformed(to_input_frame)

    labels = perception.labels.astype(np.int32)
    np.save(run_dir / "labels.npy", labels)
    PointCloud(cloud.xyz if to_input_frame is None else to_input_frame.apply(cloud.xyz), plane.frame,
               label_colours(labels)).write_ply(run_dir / "segmented.ply")
    from tcf.drawing import draw_overlay, draw_top_view
    from tcf.planning.state import save_state

    draw_top_view(perception.objects, perception.plane, run_dir / "objects.png", perception.tabletop.hull_3d)
    if cloud.shape is not None and cloud.rgb is not None:
        draw_overlay(run_dir / "overlay.png", cloud.rgb.reshape(*cloud.shape, 3), labels,
                     [o.name for o in perception.objects])
    if perception.objects:  # a bare table has no state to plan (tcf-plan rejects an empty one)
        save_state(result.state.state, run_dir / "state.json",
                   description=f"tcf-perceive of {source.get('file') or source.get('depth') or source.get('scene')}")
    else:
        log.info("no objects on the table: no state.json written")

    record = {
        "input": source,
        "frame": plane.frame,
        "plane": plane.to_dict(),
        "table_inliers": int((labels == 0).sum()),
        "warnings": list(perception.tabletop.warnings),
        "table_candidates": list(perception.tabletop.candidates),
        "objects": [
            {**o.to_dict(), "id": o.name, "label": k + 1} for k, o in enumerate(perception.objects)
        ],
        "predicates": state_record(result.state),
        "timings": {
            "perception": {k: float(v) for k, v in perception.timings.items()},
            "state": {k: float(v) for k, v in result.state.timings.items()},
            "total": time.perf_counter() - t_start,
        },
        "segmenter": cfg.segmenter.name,
        "collision": cfg.collision.name,
    }
    (run_dir / "perception.json").write_text(json.dumps(record, indent=2) + "\n")
    log.info("wrote %s", run_dir)
    summary = {
        "command": "tcf-perceive",
        "objects": len(perception.objects),
        "table_inliers": record["table_inliers"],
        "facts": len(record["predicates"]["facts"]),
        "warnings": [w["code"] for w in record["warnings"]],
        "seconds": round(record["timings"]["total"], 3),
        "run_dir": str(run_dir.resolve()),
    }
    emit_result(summary)
    return summary


def _shorthand(argv: list[str]) -> list[str]:
    """``input=FILE`` -> ``input.file=FILE`` (``input`` is a group of keys, not a value)."""
    return [("input.file=" + a[len("input="):]) if a.startswith("input=") else a for a in argv]


_app = hydra_app(perceive_task, config_name="perceive", prog="tcf-perceive")


def main() -> None:
    """Console entry point of ``tcf-perceive``."""
    sys.argv = [sys.argv[0], *_shorthand(sys.argv[1:])]
    _app()


if __name__ == "__main__":
    main()
