"""Planning: the thesis domain in PDDL, the state file, a reference simulator (Sec. 3.4-3.5).

- :mod:`tcf.planning.state`: validating symbolic states, the ``tcf-plan`` JSON state file.
- :mod:`tcf.planning.pddl`: the lifted, grounded (Listing 3.1) and quantifier-free writers,
  plans back to ``"(push o2 dir1)"`` strings.
- :mod:`tcf.planning.semantics`: an independent simulator of the domain (plan validation,
  optimal cost by uniform-cost search) that every planner's plans are checked against.
- :mod:`tcf.planning.random_states`: seeded random states for tests and benchmarks.

The test suite every planner backend passes is :mod:`tcf.testing.planner_contract`.

Planner backends are plugins (``tcf-fast-downward``, ``tcf-unified-planning``); nothing
here imports a planner.
"""

from tcf.planning.errors import (
    InvalidPlanError,
    PlannerFailedError,
    PlanningError,
    PlanParseError,
    StateError,
    StateFileError,
)
from tcf.planning.pddl import PddlTask, parse_plan, to_pddl
from tcf.planning.semantics import optimal_cost, validate_plan
from tcf.planning.state import DIRECTIONS, load_state, save_state, state_from_dict, validate_state

__all__ = [
    "DIRECTIONS",
    "InvalidPlanError",
    "PddlTask",
    "PlanParseError",
    "PlannerFailedError",
    "PlanningError",
    "StateError",
    "StateFileError",
    "load_state",
    "optimal_cost",
    "parse_plan",
    "save_state",
    "state_from_dict",
    "to_pddl",
    "validate_plan",
    "validate_state",
]
