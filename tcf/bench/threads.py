"""The per-stage thread measurement behind :mod:`tcf.threads` (docs/results.md, "Start-up and threads").

``python -m tcf.bench.threads [--runs N] [OVERRIDE ...]`` runs the first iteration of an episode
(``tcf loop.max_iterations=1``, the default scene unless overrides say otherwise) under each
thread setting in turn, A B C A B C ..., each in a fresh process and a fresh run folder, and
prints the median seconds (wall clock, from the trace's ``timings``) of the stages capture,
perception (with its sub-stages), state generation and reachability (inverse kinematics), with
each setting's ratio to the first. The settings are environment variables read by the libraries
when they load:

``default``   no variable: tcf's own choice (:data:`tcf.threads.BLAS_THREADS`), OpenMP's default;
``blas2``     ``TCF_BLAS_THREADS=2``: OpenBLAS on both cores, as without tcf's choice;
``omp1``      ``OMP_NUM_THREADS=1`` besides tcf's choice: open3d's OpenMP on one thread too.

The last stdout line is one JSON object: setting -> stage -> median seconds, and the runs.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

SETTINGS: dict[str, dict[str, str]] = {
    "default": {},
    "blas2": {"TCF_BLAS_THREADS": "2"},
    "omp1": {"OMP_NUM_THREADS": "1"},
}
STAGES = ("capture", "perception", "state", "reachability")
_CLEARED = ("TCF_BLAS_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS")


def stage_seconds(trace: dict) -> dict[str, float]:
    """Wall seconds of the first iteration's stages and perception sub-stages, from a ``trace.json``."""
    timings = trace["iterations"][0]["timings"]
    out = {k: float(timings[k]) for k in STAGES if k in timings}
    for k, v in timings.get("perception_stages", {}).items():
        if k != "total":
            out[f"perception.{k}"] = float(v)
    return out


def run_once(setting: str, overrides: list[str], folder: Path) -> dict[str, float]:
    """One ``tcf loop.max_iterations=1`` episode under ``setting``; its stage seconds."""
    env = {k: v for k, v in os.environ.items() if k not in _CLEARED}
    env.update(SETTINGS[setting])
    tcf = Path(sys.executable).parent / "tcf"
    args = [str(tcf), "loop.max_iterations=1", "output.images=false", "output.cloud=false", "loop.images=false",
            f"hydra.run.dir={folder}", *overrides]
    proc = subprocess.run(args, capture_output=True, text=True, env=env, timeout=900)
    if proc.returncode != 0:
        raise SystemExit(f"tcf.bench.threads: error: {setting} run failed: {proc.stderr.strip().splitlines()[-1:]}")
    return stage_seconds(json.loads((folder / "trace.json").read_text()))


def main(argv: list[str] | None = None) -> dict:
    """Run the settings in turn ``--runs`` times and print the medians (s) and ratios to ``default``."""
    parser = argparse.ArgumentParser(prog="python -m tcf.bench.threads", description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs of each setting (default 3)")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides of the episode, e.g. scene.num_objects=9")
    args = parser.parse_args(argv)
    runs: dict[str, list[dict[str, float]]] = {s: [] for s in SETTINGS}
    with tempfile.TemporaryDirectory(prefix="tcf_threads_") as tmp:
        for r in range(args.runs):
            for setting in SETTINGS:
                runs[setting].append(run_once(setting, args.overrides, Path(tmp) / f"{setting}_{r}"))
    stages = sorted({k for rs in runs.values() for r in rs for k in r}, key=lambda k: (k.split(".")[0] not in STAGES, k))
    medians = {s: {k: statistics.median(r[k] for r in rs if k in r) for k in stages} for s, rs in runs.items()}
    names = list(SETTINGS)
    print(f"median seconds of {args.runs} runs each (ratio to default)")
    print(f"{'stage':<28}" + "".join(f"{n:>22}" for n in names))
    for k in stages:
        base = medians["default"][k]
        cells = [f"{medians[n][k]:.3f}" + (f" ({medians[n][k] / base:.2f})" if n != "default" and base > 0 else "")
                 for n in names]
        print(f"{k:<28}" + "".join(f"{c:>22}" for c in cells))
    result = {"medians": medians, "runs": runs}
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
