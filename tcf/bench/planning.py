"""``tcf-bench bench=planning``: per-call planning time of every planner on the same states.

Rows: every size in ``sizes`` with the whole goal, and every size in ``subgoal_sizes`` with
sub-goal states (``subgoal_fraction`` of the objects in the goal: what the loop plans when the
full goal deadlocks). Each row draws seeded random states (``tcf.planning.random_states``)
until it holds ``states`` of them; a state the ``reference`` planner *proves* unsolvable is
drawn again (the loop's workload is solvable: deadlocks end in sub-goals), one it does not
finish in ``time_limit`` is kept and counted, so a planner's blow-up shows in the table
instead of being hidden. At most ``max_draws`` states are drawn per row: a row may end with
fewer states (the log says so), never in an endless search for solvable ones.

Every planner in ``planners`` plans every state of a row in the same run: ``repeats`` calls
for in-process planners (only the first when it does not solve the state) and one for
subprocess planners up to ``subprocess_max_objects``. Reported per planner and row: how many
states it solved, timed out on or ended otherwise; the wall-clock time per call, timeouts
included at the time they took (what the loop pays, the subprocess included): the median
over the states of each state's median call (a row whose states mostly time out has a
timeout's median) and the longest call; the median nodes expanded where the planner
reports them; and the ratio of the ``baseline`` planner's median to each planner's on the
states both solved.
Every plan is validated by the reference semantics, and the planners (all optimal) must
agree on each state: the same cost where they solve it, no "unsolvable" where one solved it.
"""

from __future__ import annotations

import logging
import statistics
import time
from dataclasses import dataclass, field
from typing import Any, List

from omegaconf import DictConfig

from tcf.bench.common import format_table
from tcf.errors import ConfigError, TcfError
from tcf.planning.random_states import random_state
from tcf.planning.semantics import validate_plan
from tcf.progress import progress
from tcf.registry import BuildContext, get_registry
from tcf.symbolic import PlanResult, SymbolicState

log = logging.getLogger("tcf.bench")
IN_PROCESS = ("native",)


@dataclass
class PlanningBenchConfig:
    """Rows (sizes, sub-goal sizes), states per row, planners and limits of the planning benchmark (s)."""

    name: str = "planning"
    sizes: List[int] = field(default_factory=lambda: [8, 12, 16, 20, 24, 28, 32, 36, 40])
    subgoal_sizes: List[int] = field(default_factory=lambda: [12, 24, 40])  # rows with sub-goal states
    subgoal_fraction: float = 0.5  # share of the objects in a sub-goal state's goal
    states: int = 5  # per row
    max_draws: int = 500  # states drawn per row at most (proven-unsolvable ones are drawn again)
    repeats: int = 3  # calls per state for in-process planners
    planners: List[str] = field(default_factory=lambda: ["native", "fast_downward", "unified_planning"])
    baseline: str = "fast_downward"
    reference: str = "native"  # proves the states it rejects unsolvable; must be installed
    time_limit: float = 10.0  # s per call
    subprocess_max_objects: int = 12  # larger states are not given to subprocess planners
    seed: int = 10_000

    def __post_init__(self) -> None:
        if not self.states >= 1:
            raise ConfigError(f"bench.states must be at least 1, got {self.states}", "e.g. bench.states=5")
        if not self.max_draws >= self.states:
            raise ConfigError(f"bench.max_draws ({self.max_draws}) is below bench.states ({self.states})",
                              f"give at least bench.max_draws={self.states}")
        if not self.repeats >= 1:
            raise ConfigError(f"bench.repeats must be at least 1, got {self.repeats}", "e.g. bench.repeats=3")
        if not self.time_limit > 0:
            raise ConfigError(f"bench.time_limit must be positive, got {self.time_limit}", "give seconds, e.g. 10")
        if not 0 < self.subgoal_fraction <= 1:
            raise ConfigError(f"bench.subgoal_fraction must be in (0, 1], got {self.subgoal_fraction}",
                              "e.g. bench.subgoal_fraction=0.5 (half the objects in the goal)")
        bad = [n for n in [*self.sizes, *self.subgoal_sizes] if not int(n) >= 1]
        if bad:
            raise ConfigError(f"bench sizes must be object counts >= 1, got {bad}", "e.g. bench.sizes=[8,16]")


@dataclass
class Row:
    """The states of one row of the table: ``objects`` objects, ``goal_fraction`` of them in the goal."""

    objects: int
    goal_fraction: float
    states: list[SymbolicState]
    draws: int  # states drawn
    rejected: int  # of them proved unsolvable by the reference planner (drawn again)


def draw_row(objects: int, goal_fraction: float, seed: int, bench: PlanningBenchConfig, reference: Any) -> Row:
    """Draw the states of one row from ``seed`` on: every state but those ``reference`` proves
    unsolvable (status ``unsolvable``), up to ``bench.states`` states or ``bench.max_draws`` draws."""
    states: list[SymbolicState] = []
    draws = rejected = 0
    while len(states) < bench.states and draws < bench.max_draws:
        state = random_state(objects, seed + draws, goal_fraction=goal_fraction)
        draws += 1
        if reference.plan(state).status == "unsolvable":
            rejected += 1
            continue
        states.append(state)  # solved or not finished in time: kept, the table counts it
    if len(states) < bench.states:
        log.warning("bench planning: %d objects (goal %g): %d of %d states in %d draws (%d proved unsolvable); "
                    "raise bench.max_draws for more", objects, goal_fraction, len(states), bench.states, draws,
                    rejected)
    return Row(objects, goal_fraction, states, draws, rejected)


def _call(planner: Any, state: SymbolicState, repeats: int) -> tuple[list[float], PlanResult]:
    """Wall-clock seconds of up to ``repeats`` calls (one when the first does not solve) and the last result."""
    walls: list[float] = []
    result: PlanResult | None = None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        result = planner.plan(state)
        walls.append(time.perf_counter() - t0)
        if result.status != "solved":
            break
    assert result is not None
    return walls, result


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def run(cfg: DictConfig, bench: PlanningBenchConfig) -> dict[str, Any]:
    """Run the benchmark; returns the JSON-ready figures (seconds, counts)."""
    registry = get_registry()
    names = list(dict.fromkeys([bench.reference, *bench.planners]))
    planners = {n: registry.create("planner", {"name": n, "time_limit": bench.time_limit}, BuildContext()) for n in names}
    for p in planners.values():
        p.plan(random_state(3, 0))  # warm-up: imports, file caches
    kinds = [(n, 1.0, bench.seed + 1000 * n) for n in bench.sizes]
    kinds += [(n, bench.subgoal_fraction, bench.seed + 1000 * n + 500) for n in bench.subgoal_sizes]
    rows, figures = [], []
    for objects, fraction, seed in progress(kinds, total=len(kinds), desc="tcf-bench planning", unit="row", cfg=cfg, work=True):
        row = draw_row(objects, fraction, seed, bench, planners[bench.reference])
        per_state: dict[str, list[float | None]] = {n: [] for n in names}  # median wall of solved calls
        walls: dict[str, list[float]] = {n: [] for n in names}  # per state: the median of its calls' walls
        longest: dict[str, float] = {}  # the longest call
        statuses: dict[str, list[str]] = {n: [] for n in names}
        nodes: dict[str, list[float]] = {n: [] for n in names}
        for index, state in enumerate(row.states):
            costs, outcomes = set(), {}
            for name, planner in planners.items():
                if name not in IN_PROCESS and objects > bench.subprocess_max_objects:
                    per_state[name].append(None)
                    continue
                times, result = _call(planner, state, bench.repeats if name in IN_PROCESS else 1)
                walls[name].append(statistics.median(times))
                longest[name] = max(longest.get(name, 0.0), *times)
                statuses[name].append(result.status)
                outcomes[name] = result.status
                if "expanded" in result.timings:
                    nodes[name].append(result.timings["expanded"])
                if result.status != "solved":
                    per_state[name].append(None)
                    continue
                validate_plan(state, result.plan)
                costs.add(result.cost)
                per_state[name].append(statistics.median(times))
            where = f"{objects}-object state {index} (goal {fraction:g}, seed {seed}+)"
            if len(costs) > 1:
                raise TcfError(f"planners disagree on the optimal cost of the {where}: {sorted(costs)}")
            if costs and "unsolvable" in outcomes.values():
                raise TcfError(f"planners disagree on the {where}: {outcomes}")
        base = per_state.get(bench.baseline, [])
        for name in names:
            skipped = name not in IN_PROCESS and objects > bench.subprocess_max_objects
            solved = sum(s == "solved" for s in statuses[name])
            timeouts = sum(s == "timeout" for s in statuses[name])
            other = len(statuses[name]) - solved - timeouts
            paired = [(b, t) for b, t in zip(base, per_state[name]) if b is not None and t is not None]
            ratio = (statistics.median(b for b, _ in paired) / statistics.median(t for _, t in paired)) if paired else None
            median = _median(walls[name])
            entry = {
                "planner": name,
                "objects": objects,
                "goal_fraction": fraction,
                "states": len(row.states),
                "draws": row.draws,
                "rejected_unsolvable": row.rejected,
                "solved": None if skipped else solved,
                "timeouts": None if skipped else timeouts,
                "other": None if skipped else other,
                "median_s": median,
                "max_s": longest.get(name),
                "nodes_expanded_median": _median(nodes[name]),
                f"speedup_vs_{bench.baseline}": ratio,
            }
            figures.append(entry)
            rows.append([name, objects, "all" if fraction == 1.0 else f"{fraction:g}",
                         "skipped" if skipped else f"{solved}/{len(row.states)}",
                         "-" if skipped else timeouts,
                         "-" if median is None else median * 1000,
                         "-" if entry["max_s"] is None else entry["max_s"] * 1000,
                         "-" if entry["nodes_expanded_median"] is None else entry["nodes_expanded_median"],
                         "-" if ratio is None else f"{ratio:.0f}x"])
        log.info("bench planning: %d objects (goal %g) done", objects, fraction)
    table = format_table(["planner", "objects", "goal", "solved", "timeouts", "median ms", "max ms", "nodes",
                          f"vs {bench.baseline}"], rows)
    head = (f"time limit {bench.time_limit:g} s per call (timeouts count in the medians at the time they took); "
            f"subprocess planners up to {bench.subprocess_max_objects} objects; states proved unsolvable by "
            f"{bench.reference} are drawn again, at most {bench.max_draws} draws per row\n")
    return {"table": head + table, "figures": {"planning": figures}}
