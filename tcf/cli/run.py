"""``tcf``: the main Hydra app, one table-clearing episode (thesis Alg. 1).

It resolves the configured scene, loads it into the configured robot backend and runs the
decision loop (:func:`tcf.loop.run_episode`): capture, perceive, plan with backtracking,
execute, until the table is clear or a stop rule fires. It writes into the Hydra run
directory ``scene.yaml``, ``config.yaml``, the first capture (``cloud.ply``, ``rgb.png``,
``depth.png``, ``capture.json``), ``trace.json``, ``summary.json``, ``iter_NN.png`` and the
planner files ``iter_NN/plan_KK/``. The last stdout line is a JSON object with the summary
and the run directory.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from tcf.cli.app import emit_result, hydra_app

log = logging.getLogger("tcf")


def run_dir_of_job() -> Path:
    """The Hydra run (or sweep job) directory of the current job."""
    return Path(HydraConfig.get().runtime.output_dir)


def episode_task(cfg: DictConfig) -> dict:
    """Run one episode on the configured scene and print its summary."""
    from tcf.loop import run_episode

    t_start = time.perf_counter()
    run_dir = run_dir_of_job()
    summary = run_episode(cfg, run_dir)
    result = {
        "command": "tcf",
        "scene": cfg.scene.name,
        "objects": summary.objects_initial,
        "robot": cfg.robot.name,
        "sensor": cfg.sensor.name,
        **{k: v for k, v in summary.to_dict().items() if k not in ("run_dir", "times")},
        "seconds": round(time.perf_counter() - t_start, 3),
        "run_dir": str(run_dir.resolve()),
    }
    log.info("wrote %s", run_dir)
    emit_result(result)
    return result


main = hydra_app(episode_task, config_name="config", prog="tcf")


if __name__ == "__main__":
    main()
