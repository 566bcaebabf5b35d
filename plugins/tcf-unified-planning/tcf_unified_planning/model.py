"""The table-clearing domain (thesis Sec. 3.4.3) built with the unified-planning API.

Same semantics as :mod:`tcf.planning.pddl` (see there), expressed as UP objects rather
than PDDL text: fluents for the six predicates, two :class:`InstantaneousAction` with
conditional ``forall`` effects, and the quality metric :class:`MinimizeActionCosts` with
cost 1 for ``grasp`` and the static fluent ``push_cost(o, d)`` for ``push``. UP expresses
parameter-dependent action costs exactly so: an expression over the action's parameters,
here a fluent never changed by any action (kind STATIC_FLUENTS_IN_ACTIONS_COST). The
fluent is an unbounded ``IntType()``: a bounded type would add the BOUNDED_TYPES feature,
which Fast Downward's UP engine does not declare.
"""

from __future__ import annotations

from unified_planning.model import (
    Fluent,
    InstantaneousAction,
    Object,
    Problem,
    Variable,
)
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.shortcuts import And, BoolType, Exists, Int, IntType, Not, UserType, get_environment

from tcf.planning.pddl import GRASP_COST, PROBLEM_NAME
from tcf.planning.state import DIRECTIONS, push_cost, validate_state
from tcf.symbolic import SymbolicState


def quiet_environment():  # type: ignore[no-untyped-def]
    """UP's global environment with the engine credits silenced (they print to stdout otherwise)."""
    env = get_environment()
    env.credits_stream = None
    return env


class TableClearingModel:
    """The domain's types, fluents and actions, built once and reused for every problem."""

    def __init__(self) -> None:
        self.env = quiet_environment()
        Obj, Dir = UserType("obj"), UserType("direction")
        self.obj_type, self.dir_type = Obj, Dir
        B = BoolType()
        self.removed = Fluent("removed", B, o=Obj)
        self.on = Fluent("on", B, o1=Obj, o2=Obj)
        self.block_grasp = Fluent("block_grasp", B, o1=Obj, o2=Obj)
        self.block_push = Fluent("block_push", B, o1=Obj, o2=Obj, d=Dir)
        self.ik_unfeasible_dir = Fluent("ik_unfeasible_dir", B, o=Obj, d=Dir)
        self.ik_unfeasible_grasp = Fluent("ik_unfeasible_grasp", B, o=Obj)
        self.push_cost = Fluent("push_cost", IntType(), o=Obj, d=Dir)
        self.fluents = {
            "removed": self.removed,
            "on": self.on,
            "block_grasp": self.block_grasp,
            "block_push": self.block_push,
            "ik_unfeasible_dir": self.ik_unfeasible_dir,
            "ik_unfeasible_grasp": self.ik_unfeasible_grasp,
        }
        self.grasp = self._grasp()
        self.push = self._push()

    def _clear_ik(self, action: InstantaneousAction, x: Variable, e: Variable) -> None:
        """Every ik_unfeasible fact of every object is stale after any action (Sec. 3.5)."""
        action.add_effect(self.ik_unfeasible_dir(x, e), False, self.ik_unfeasible_dir(x, e), forall=[x, e])
        action.add_effect(self.ik_unfeasible_grasp(x), False, self.ik_unfeasible_grasp(x), forall=[x])

    def _grasp(self) -> InstantaneousAction:
        a = InstantaneousAction("grasp", o=self.obj_type)
        o = a.parameter("o")
        x, e = Variable("x", self.obj_type), Variable("e", self.dir_type)
        a.add_precondition(Not(Exists(self.on(x, o), x)))
        a.add_precondition(Not(Exists(self.block_grasp(x, o), x)))
        a.add_precondition(Not(self.ik_unfeasible_grasp(o)))
        a.add_effect(self.removed(o), True)
        a.add_effect(self.on(o, x), False, self.on(o, x), forall=[x])
        a.add_effect(self.block_grasp(o, x), False, self.block_grasp(o, x), forall=[x])
        a.add_effect(self.block_push(o, x, e), False, self.block_push(o, x, e), forall=[x, e])
        self._clear_ik(a, x, e)
        return a

    def _push(self) -> InstantaneousAction:
        a = InstantaneousAction("push", o=self.obj_type, d=self.dir_type)
        o, d = a.parameter("o"), a.parameter("d")
        x, e = Variable("x", self.obj_type), Variable("e", self.dir_type)
        a.add_precondition(Not(Exists(self.block_push(x, o, d), x)))
        a.add_precondition(Not(Exists(self.on(x, o), x)))
        a.add_precondition(Not(Exists(self.on(o, x), x)))
        a.add_precondition(Not(self.ik_unfeasible_dir(o, d)))
        a.add_effect(self.block_push(o, x, e), False, self.block_push(o, x, e), forall=[x, e])
        a.add_effect(self.block_push(x, o, e), False, self.block_push(x, o, e), forall=[x, e])
        a.add_effect(self.block_grasp(o, x), False, self.block_grasp(o, x), forall=[x])
        a.add_effect(self.block_grasp(x, o), False, self.block_grasp(x, o), forall=[x])
        self._clear_ik(a, x, e)
        return a

    def problem(self, state: SymbolicState) -> Problem:
        """The UP problem of ``state`` (validated): objects, initial facts, push costs, goal, metric."""
        validate_state(state)
        problem = Problem(PROBLEM_NAME, self.env)
        for fluent in self.fluents.values():
            problem.add_fluent(fluent, default_initial_value=False)
        problem.add_fluent(self.push_cost, default_initial_value=1)
        problem.add_action(self.grasp)
        problem.add_action(self.push)
        objs = {name: Object(name, self.obj_type, self.env) for name in state.objects}
        dirs = {name: Object(name, self.dir_type, self.env) for name in DIRECTIONS}
        problem.add_objects([*objs.values(), *dirs.values()])
        for fact in sorted(state.facts):
            args = [objs[a] if a in objs else dirs[a] for a in fact[1:]]
            problem.set_initial_value(self.fluents[fact[0]](*args), True)
        for o in state.objects:
            for d in DIRECTIONS:
                c = push_cost(state, o, d)
                if c != 1:
                    problem.set_initial_value(self.push_cost(objs[o], dirs[d]), c)
        problem.add_goal(And(*[self.removed(objs[o]) for o in state.goal_objects]))
        push_cost_expr = self.push_cost(self.push.parameter("o"), self.push.parameter("d"))
        problem.add_quality_metric(
            MinimizeActionCosts({self.grasp: Int(GRASP_COST), self.push: push_cost_expr}, environment=self.env)
        )
        return problem


def plan_strings(plan) -> list[str]:  # type: ignore[no-untyped-def]
    """A UP SequentialPlan -> ``["(push o2 dir1)", "(grasp o0)", ...]``."""
    return ["(" + " ".join([ai.action.name, *(str(p) for p in ai.actual_parameters)]) + ")" for ai in plan.actions]
