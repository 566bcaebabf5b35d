"""``tcf``: the main Hydra app.

It resolves the configured scene, loads it into the configured robot backend, captures it
with the configured sensor and writes ``scene.yaml``, ``cloud.ply``, ``rgb.png``,
``depth.png`` and ``capture.json`` into the Hydra run directory. The last stdout line is
a JSON object with the key results and the run directory.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from tcf.cli.app import emit_result, hydra_app
from tcf.pipeline import make_world, write_capture, write_resolved

log = logging.getLogger("tcf")


def run_dir_of_job() -> Path:
    """The Hydra run (or sweep job) directory of the current job."""
    return Path(HydraConfig.get().runtime.output_dir)


def capture_task(cfg: DictConfig) -> dict:
    """Capture the configured scene once and write the run's files."""
    t_start = time.perf_counter()
    run_dir = run_dir_of_job()
    world = make_world(cfg, run_dir)
    try:
        write_resolved(cfg, world.scene, run_dir)
        capture = world.sensor.capture(world.robot)
        log.info(
            "sensor %s: %d valid points of %d in %.2f s",
            cfg.sensor.name,
            capture.cloud.num_valid,
            len(capture.cloud),
            sum(capture.timings.values()),
        )
        record = write_capture(capture, run_dir, cfg.output.images, cfg.output.cloud)
    finally:
        world.close()
    result = {
        "command": "tcf",
        "scene": world.scene.name,
        "objects": len(world.scene.objects),
        "robot": cfg.robot.name,
        "sensor": cfg.sensor.name,
        "points": record["points"],
        "valid_points": record["valid_points"],
        "seconds": round(time.perf_counter() - t_start, 3),
        "run_dir": str(run_dir.resolve()),
    }
    log.info("wrote %s", run_dir)
    emit_result(result)
    return result


main = hydra_app(capture_task, config_name="config", prog="tcf")


if __name__ == "__main__":
    main()
