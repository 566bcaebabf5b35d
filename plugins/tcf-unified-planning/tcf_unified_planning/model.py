"""The table-clearing domain built with the unified-planning API, from the state's :class:`tcf.domain.Domain`.

Same semantics as :mod:`tcf.planning.pddl` (see there), expressed as UP objects rather than
PDDL text: one Boolean fluent per predicate, one :class:`InstantaneousAction` per action
kind (forbidden atoms as ``Not(Exists(...))``, deletes as conditional ``forall`` effects,
every ``ik_unfeasible_*`` fact cleared), and the quality metric
:class:`MinimizeActionCosts`: a kind's constant cost, or a static integer fluent over its
parameters (``push_cost(o, d)``) for a per-ground-action cost. UP expresses
parameter-dependent action costs exactly so (kind STATIC_FLUENTS_IN_ACTIONS_COST). The
fluent is an unbounded ``IntType()``: a bounded type would add the BOUNDED_TYPES feature,
which Fast Downward's UP engine does not declare. A kind added by a plugin is modelled
without editing this module.
"""

from __future__ import annotations

import itertools

from unified_planning.model import Fluent, InstantaneousAction, Object, Problem, Variable
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.shortcuts import And, BoolType, Exists, Int, IntType, Not, UserType, get_environment

from tcf.domain import ActionSchema, Atom, Domain, thesis_domain
from tcf.planning.pddl import PROBLEM_NAME
from tcf.planning.state import validate_state
from tcf.symbolic import SymbolicState


def quiet_environment():  # type: ignore[no-untyped-def]
    """UP's global environment with the engine credits silenced (they print to stdout otherwise)."""
    env = get_environment()
    env.credits_stream = None
    return env


def _fluent_name(name: str) -> str:
    return name.replace("-", "_")


class TableClearingModel:
    """The domain's types, fluents and actions, built once per domain and reused for every problem."""

    def __init__(self, domain: Domain | None = None) -> None:
        self.env = quiet_environment()
        self.domain = domain or thesis_domain()
        self.types = {"obj": UserType("obj"), "direction": UserType("direction")}
        self.obj_type, self.dir_type = self.types["obj"], self.types["direction"]
        B = BoolType()
        self.fluents = {}
        for pred in self.domain.predicates.values():
            params = {f"a{k}": self.types[t] for k, t in enumerate(pred.types)}
            self.fluents[pred.name] = Fluent(pred.name, B, **params)
        self.cost_fluents = {
            a.name: Fluent(_fluent_name(a.cost_function), IntType(), **{v.lstrip("?"): self.types[t] for v, t in a.params})
            for a in self.domain.actions if a.cost is None
        }
        self.actions = {a.name: self._action(a) for a in self.domain.actions}

    def _action(self, schema: ActionSchema) -> InstantaneousAction:
        types = self.domain.variable_types(schema)
        a = InstantaneousAction(schema.name, **{v.lstrip("?"): self.types[t] for v, t in schema.params})
        terms = {v: a.parameter(v.lstrip("?")) for v in schema.param_names}
        variables = {v: Variable(v.lstrip("?"), self.types[t]) for v, t in types.items() if v not in terms}

        def expr(atom: Atom):  # type: ignore[no-untyped-def]
            return self.fluents[atom.predicate](*(terms.get(x) or variables[x] for x in atom.args))

        for atom in schema.forbidden:
            free = [variables[v] for v in atom.variables() if v in variables]
            a.add_precondition(Not(Exists(expr(atom), *free)) if free else Not(expr(atom)))
        for atom in schema.required:
            a.add_precondition(expr(atom))
        if schema.unreachable_atom is not None:
            a.add_precondition(Not(expr(schema.unreachable_atom)))
        for atom in schema.adds:
            a.add_effect(expr(atom), True)
        for atom in self.domain.deletes(schema):
            free = [variables[v] for v in atom.variables() if v in variables]
            a.add_effect(expr(atom), False, expr(atom), forall=free)
        for name in self.domain.unreachable_predicates:  # every IK answer is stale after any action (Sec. 3.5)
            pred = self.domain.predicates[name]
            qs = [Variable(f"u{k}", self.types[t]) for k, t in enumerate(pred.types)]
            atom = self.fluents[name](*qs)
            a.add_effect(atom, False, atom, forall=qs)
        return a

    def problem(self, state: SymbolicState) -> Problem:
        """The UP problem of ``state`` (validated): objects, initial facts, action costs, goal, metric."""
        validate_state(state)
        problem = Problem(PROBLEM_NAME, self.env)
        for fluent in self.fluents.values():
            problem.add_fluent(fluent, default_initial_value=False)
        for fluent in self.cost_fluents.values():
            problem.add_fluent(fluent, default_initial_value=1)
        for action in self.actions.values():
            problem.add_action(action)
        objs = {name: Object(name, self.obj_type, self.env) for name in state.objects}
        dirs = {name: Object(name, self.dir_type, self.env) for name in self.domain.directions}
        problem.add_objects([*objs.values(), *dirs.values()])
        consts = {**objs, **dirs}
        for fact in sorted(state.facts):
            problem.set_initial_value(self.fluents[fact[0]](*[consts[a] for a in fact[1:]]), True)
        costs = {}
        for schema in self.domain.actions:
            action = self.actions[schema.name]
            if schema.cost is not None:
                costs[action] = Int(schema.cost)
                continue
            fluent = self.cost_fluents[schema.name]
            for args in itertools.product(*(self.domain.values(t, state.objects) for _, t in schema.params)):
                c = state.cost_of(schema.name, args)
                if c != 1:
                    problem.set_initial_value(fluent(*[consts[x] for x in args]), c)
            costs[action] = fluent(*action.parameters)
        problem.add_goal(And(*[self.fluents["removed"](objs[o]) for o in state.goal_objects]))
        problem.add_quality_metric(MinimizeActionCosts(costs, environment=self.env))
        return problem


def plan_strings(plan) -> list[str]:  # type: ignore[no-untyped-def]
    """A UP SequentialPlan -> ``["(push o2 dir1)", "(grasp o0)", ...]``."""
    return ["(" + " ".join([ai.action.name, *(str(p) for p in ai.actual_parameters)]) + ")" for ai in plan.actions]
