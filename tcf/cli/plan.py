"""``tcf-plan``: plan once from a symbolic state file with the configured planner.

``tcf-plan state=FILE.json [planner=NAME] [planner.KEY=VALUE ...] [actions=[grasp,push,...]]``
reads the state (format in :mod:`tcf.planning.state`; ``actions`` names the action kinds of
the domain when the file does not), plans with the selected planner backend, checks the plan
against the reference semantics (:mod:`tcf.planning.semantics`) and prints it. The run
directory gets ``state.json``, the planner's files (``domain.pddl``, ``problem.pddl``,
``planner.log``) and ``plan.json``. The last stdout line is one JSON object with ``plan``,
``cost``, ``status``, ``planner``, ``seconds``, ``run_dir`` (and ``timings``).

Exit status: 0 when the planner answered (``solved``, ``unsolvable`` or ``timeout``: the
JSON says which), non-zero with one stderr line for a bad state file, a bad config or a
planner ``error``.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf

from tcf.app import emit_result, hydra_app
from tcf.errors import ConfigError
from tcf.planning.errors import InvalidPlanError, PlannerFailedError
from tcf.planning.semantics import validate_plan
from tcf.planning.state import load_state, save_state
from tcf.registry import BuildContext, get_registry

log = logging.getLogger("tcf")


def _number(value: float | None) -> int | float | None:
    """Costs are integers in this domain; print them so."""
    if value is None:
        return None
    return int(value) if float(value).is_integer() else float(value)


def plan_task(cfg: DictConfig) -> dict:
    """Load the state, plan, validate, print the plan and the JSON result line."""
    t_start = time.perf_counter()
    if OmegaConf.is_missing(cfg, "state"):
        raise ConfigError("no state file given", "run tcf-plan state=FILE.json (format: tcf/planning/state.py)")
    if cfg.get("planner") is None:
        names = ", ".join(get_registry().names("planner")) or "none installed"
        raise ConfigError("no planner selected", f"choose one with planner=NAME; available: {names}")
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    domain = None
    if cfg.get("actions"):  # the action kinds to plan with; else the file's "actions", else grasp and push
        from tcf.pipeline import action_kinds

        domain = action_kinds(cfg).domain
    state = load_state(to_absolute_path(str(cfg.state)), domain)
    save_state(state, run_dir / "state.json")
    planner = get_registry().create("planner", cfg.planner, BuildContext(seed=int(cfg.seed), run_dir=run_dir))
    log.info(
        "planning %d objects (goal: %s) with %s", len(state.objects), " ".join(state.goal_objects), cfg.planner.name
    )
    result = planner.plan(state, workdir=run_dir)
    timings = {k: round(v, 4) for k, v in getattr(result, "timings", {}).items()}
    if result.status == "error":
        first = next((line for line in result.output.splitlines() if line.strip()), "no output")
        raise PlannerFailedError(
            f"planner {result.planner} failed: {first}", f"see {run_dir / 'planner.log'} for the planner's output"
        )
    if result.plan is not None:
        cost = validate_plan(state, result.plan)  # never print a plan the domain does not allow
        if result.cost is not None and abs(cost - result.cost) > 1e-6:
            raise InvalidPlanError(
                f"planner {result.planner} reports cost {result.cost:g}, the plan costs {cost}",
                "the planner's cost model differs from Sec. 3.4.3; report this as a bug",
            )
        print(f"plan ({len(result.plan)} actions, cost {cost}):")
        for i, action in enumerate(result.plan, 1):
            print(f"  {i}. {action}")
    else:
        print(f"no plan: {result.status}")
        log.info("planner output:\n%s", result.output)
    out = {
        "command": "tcf-plan",
        "plan": result.plan,
        "cost": _number(result.cost),
        "status": result.status,
        "planner": cfg.planner.name,
        "objects": len(state.objects),
        "goal": state.goal_objects,
        "planner_seconds": round(result.time, 4),
        "timings": timings,
        "seconds": round(time.perf_counter() - t_start, 3),
        "run_dir": str(run_dir.resolve()),
    }
    (run_dir / "plan.json").write_text(json.dumps(out, indent=2) + "\n")
    emit_result(out)
    return out


main = hydra_app(plan_task, config_name="plan", prog="tcf-plan")


if __name__ == "__main__":
    main()
