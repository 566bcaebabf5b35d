"""PDDL of the table-clearing domain (thesis Sec. 3.4, Listings 3.1 and 3.2), and plans back.

The texts are generated from the state's :class:`tcf.domain.Domain` (the run's action
kinds; the thesis's grasp and push by default), so a kind added by a plugin is written
without editing this module. Three writers, same semantics:

- **lifted** (default): one domain for every problem, actions ``(grasp ?o)`` and
  ``(push ?o ?d)``; the push cost is the static function ``(push-cost ?o ?d)`` set in the
  problem's init. The thesis could not express parameter-dependent costs (Sec. 3.4.4);
  Fast Downward's ``:action-costs`` can, through static numeric fluents.
- **grounded**: Listing 3.1's style, generated per problem: one parameterless action per
  object (``grasp-o0``) and per object and direction (``push-o0-dir1``) with the constant
  cost in the action. The objects are the domain's ``:constants``. Action names map back
  to ``(grasp o0)`` / ``(push o0 dir1)`` through :attr:`PddlTask.action_names`.
- **strips** (grounded, quantifier-free): the grounded actions with every quantifier
  expanded over the objects. Fast Downward then needs no axioms and no conditional
  effects, so LM-cut applies and even blind search is about twice as fast (an extension:
  the thesis's planner is the lifted/grounded ADL form).

Semantics of the thesis's kinds (Listing 3.1, read literally; :mod:`tcf.planning.semantics`
simulates any domain; each kind's schema is in :mod:`tcf.actions`):

- ``grasp o``, cost 1. Pre: nothing on o, nothing blocks grasping o, not
  ik_unfeasible_grasp(o). Eff: removed(o); for all x, d: not on(o,x), not
  block_grasp(o,x), not block_push(o,x,d); every ik_unfeasible fact of every object is
  deleted (the scene changed, the IK answers of Sec. 3.5 are stale).
- ``push o d``, cost push-cost(o,d). Pre: no block_push(x,o,d), nothing on o, o on
  nothing, not ik_unfeasible_dir(o,d). Eff: for all x, e: not block_push(o,x,e), not
  block_push(x,o,e), not block_grasp(o,x), not block_grasp(x,o); every ik_unfeasible fact
  is deleted.

The listing has no ``(not (removed ?o))`` precondition; it never changes an optimal plan
(every ik fact is gone after the first action and no action adds a fact, so acting again
on a removed object only adds cost) and is kept out to stay faithful.

Quantified effects use ONE ``forall`` over both variables: unified-planning's PDDL reader
rejects nested ``forall`` in effects.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path

from tcf.domain import ActionSchema, Atom, Domain, GroundAction, Predicate
from tcf.planning.errors import PlanParseError
from tcf.planning.state import validate_state
from tcf.symbolic import SymbolicState

DOMAIN_NAME = "table_clearing"
PROBLEM_NAME = "table_clearing_problem"
GRASP_COST = 1
_ADL = ":typing :negative-preconditions :existential-preconditions :universal-preconditions " \
       ":conditional-effects :action-costs"
REQUIREMENTS = _ADL


def _arg_names(pred: Predicate) -> list[str]:
    """Variable names for a predicate's declaration: ``?o`` (or ``?o1 ?o2``) and ``?d``."""
    n_obj = sum(t == "obj" for t in pred.types)
    names, k = [], 0
    for t in pred.types:
        if t == "obj":
            k += 1
            names.append("?o" if n_obj == 1 else f"?o{k}")
        else:
            names.append("?d")
    return names


def _predicates_text(domain: Domain) -> str:
    lines = []
    for pred in domain.predicates.values():
        args = " ".join(f"{v} - {t}" for v, t in zip(_arg_names(pred), pred.types))
        lines.append(f"    ({pred.name} {args})")
    return "  (:predicates\n" + "\n".join(lines) + "\n  )"


def _sub(atom: Atom, binding: dict[str, str]) -> str:
    return "(" + " ".join((atom.predicate, *(binding.get(a, a) for a in atom.args))) + ")"


def _quantified(domain: Domain, schema: ActionSchema, atom: Atom, binding: dict[str, str]) -> list[tuple[str, str]]:
    types = domain.variable_types(schema)
    return [(v, types[v]) for v in atom.variables() if v not in binding]


def _var_list(pairs: list[tuple[str, str]]) -> str:
    return " ".join(f"{v} - {t}" for v, t in pairs)


def _clear_ik(domain: Domain) -> list[str]:
    """Every ``ik_unfeasible_*`` fact of every object is stale after any action (Sec. 3.5)."""
    out = []
    for name in domain.unreachable_predicates:
        pred = domain.predicates[name]
        counters = {"obj": iter(["?x", "?y", "?z"]), "direction": iter(["?e", "?f"])}
        names = [next(counters[t]) for t in pred.types]
        atom = "(" + " ".join((name, *names)) + ")"
        out.append(f"      (forall ({_var_list(list(zip(names, pred.types)))})\n"
                   f"        (when {atom} (not {atom})))")
    return out


def _body(domain: Domain, schema: ActionSchema, binding: dict[str, str], cost: str) -> str:
    """Precondition and effect of ``schema`` with its parameters bound to variables or constants."""
    pre = []
    for atom in schema.forbidden:
        free = _quantified(domain, schema, atom, binding)
        text = _sub(atom, binding)
        pre.append(f"(not (exists ({_var_list(free)}) {text}))" if free else f"(not {text})")
    pre += [_sub(atom, binding) for atom in schema.required]
    if schema.unreachable_atom is not None:
        pre.append(f"(not {_sub(schema.unreachable_atom, binding)})")
    eff = [_sub(atom, binding) for atom in schema.adds]
    groups: dict[tuple[tuple[str, str], ...], list[str]] = {}
    for atom in domain.deletes(schema):  # one forall per variable set: UP's reader rejects nested foralls
        text = _sub(atom, binding)
        groups.setdefault(tuple(_quantified(domain, schema, atom, binding)), []).append(text)
    for free, atoms in groups.items():
        whens = [f"(when {a} (not {a}))" for a in atoms]
        inner = whens[0] if len(whens) == 1 else "(and " + "\n             ".join(whens) + ")"
        eff.append(f"(forall ({_var_list(list(free))})\n        {inner})" if free else
                   "\n      ".join(f"(not {a})" for a in atoms))
    pre_text = "\n      ".join(pre) if pre else ""
    eff_lines = ["      " + e for e in eff] + _clear_ik(domain) + [f"      (increase (total-cost) {cost})"]
    return (f"    :precondition (and\n      {pre_text})\n" if pre else "") + \
        "    :effect (and\n" + "\n".join(eff_lines) + ")"


def _lifted_cost(schema: ActionSchema) -> str:
    if schema.cost is not None:
        return str(schema.cost)
    return "(" + " ".join((schema.cost_function, *schema.param_names)) + ")"


def _functions(domain: Domain) -> str:
    funcs = ["(total-cost) - number"]
    for a in domain.actions:
        if a.cost is None:
            funcs.append(f"({a.cost_function} {_var_list(list(a.params))}) - number")
    return "  (:functions " + " ".join(funcs) + ")"


def _domain_of(state: SymbolicState | None, domain: Domain | None) -> Domain:
    if domain is not None:
        return domain
    if state is not None:
        return state.planning_domain
    from tcf.domain import thesis_domain

    return thesis_domain()


def lifted_domain(domain: Domain | None = None) -> str:
    """The lifted domain: the same text for every problem of ``domain`` (default: the thesis's)."""
    domain = _domain_of(None, domain)
    actions = []
    for a in domain.actions:
        binding = {v: v for v in a.param_names}
        actions.append(f"  (:action {a.name}\n    :parameters ({_var_list(list(a.params))})\n"
                       f"{_body(domain, a, binding, _lifted_cost(a))}\n  )")
    action_text = "\n".join(actions)
    return f"""(define (domain {DOMAIN_NAME})
  (:requirements {REQUIREMENTS})
  (:types obj direction)
{_predicates_text(domain)}
{_functions(domain)}
{action_text}
)
"""


def _init_facts(state: SymbolicState) -> list[str]:
    return ["(" + " ".join(f) + ")" for f in sorted(state.facts)]


def _goal(state: SymbolicState) -> str:
    atoms = " ".join(f"(removed {o})" for o in state.goal_objects)
    return f"(and {atoms})"


def _cost_args(domain: Domain, schema: ActionSchema, objects: list[str]) -> list[tuple[str, ...]]:
    return list(itertools.product(*(domain.values(t, objects) for _, t in schema.params)))


def lifted_problem(state: SymbolicState) -> str:
    """The problem of ``state`` for :func:`lifted_domain` (every variable cost listed, 1 when omitted)."""
    validate_state(state)
    domain = state.planning_domain
    objects = " ".join(state.objects)
    init = ["(= (total-cost) 0)", *_init_facts(state)]
    for a in domain.actions:
        if a.cost is None:
            init += [f"(= ({a.cost_function} {' '.join(args)}) {state.cost_of(a.name, args)})"
                     for args in _cost_args(domain, a, state.objects)]
    init_text = "\n    ".join(init)
    return f"""(define (problem {PROBLEM_NAME})
  (:domain {DOMAIN_NAME})
  (:objects {objects} - obj {" ".join(domain.directions)} - direction)
  (:init
    {init_text}
  )
  (:goal {_goal(state)})
  (:metric minimize (total-cost))
)
"""


def _ground(state: SymbolicState) -> list[GroundAction]:
    return state.planning_domain.ground(state.objects, state.cost_of)


def _ground_name(action: GroundAction) -> str:
    return "-".join((action.schema.name, *action.args))


def grounded_action_names(state: SymbolicState) -> dict[str, str]:
    """Grounded action name -> the plan string it stands for (``push-o0-dir1`` -> ``(push o0 dir1)``)."""
    return {_ground_name(a): a.text for a in _ground(state)}


def _constants(state: SymbolicState) -> str:
    return f"  (:constants {' '.join(state.objects)} - obj {' '.join(state.planning_domain.directions)} - direction)"


def grounded_domain(state: SymbolicState) -> str:
    """Listing 3.1's per-problem domain: one action per ground action, costs as constants."""
    validate_state(state)
    domain = state.planning_domain
    actions = []
    for g in _ground(state):
        binding = dict(zip(g.schema.param_names, g.args))
        actions.append(f"  (:action {_ground_name(g)}\n    :parameters ()\n"
                       f"{_body(domain, g.schema, binding, str(g.cost))}\n  )")
    action_text = "\n".join(actions)
    return f"""(define (domain {DOMAIN_NAME})
  (:requirements {REQUIREMENTS})
  (:types obj direction)
{_constants(state)}
{_predicates_text(domain)}
  (:functions (total-cost) - number)
{action_text}
)
"""


def _strips_actions(state: SymbolicState) -> list[str]:
    """The ground actions with every quantifier expanded over the objects.

    ``(when p (not p))`` is written ``(not p)`` (same meaning: deleting a false fact does
    nothing) and self-relations are left out (validation rejects them and no action adds
    them). The task then has neither axioms (Fast Downward compiles negated ``exists`` into
    axioms) nor conditional effects, so heuristics like LM-cut apply.
    """
    domain = state.planning_domain
    clear_ik = [f for name in domain.unreachable_predicates
                for f in domain.ground_atoms(domain.predicates[name], state.objects)]

    def lit(fact: tuple[str, ...]) -> str:
        return "(" + " ".join(fact) + ")"

    actions = []
    for g in _ground(state):
        pre = [f"(not {lit(f)})" for f in sorted(g.forbidden)] + [lit(f) for f in sorted(g.required)]
        eff = [lit(f) for f in sorted(g.adds)] + [f"(not {lit(f)})" for f in sorted(g.deletes | set(clear_ik))]
        pre_text = "\n      ".join(pre)
        eff_text = "\n      ".join([*eff, f"(increase (total-cost) {g.cost})"])
        actions.append(f"  (:action {_ground_name(g)}\n    :parameters ()\n    :precondition (and\n      {pre_text})"
                       f"\n    :effect (and\n      {eff_text})\n  )")
    return actions


def strips_domain(state: SymbolicState) -> str:
    """The grounded domain without quantifiers or conditional effects (see :func:`_strips_actions`)."""
    validate_state(state)
    action_text = "\n".join(_strips_actions(state))
    return f"""(define (domain {DOMAIN_NAME})
  (:requirements :typing :negative-preconditions :action-costs)
  (:types obj direction)
{_constants(state)}
{_predicates_text(state.planning_domain)}
  (:functions (total-cost) - number)
{action_text}
)
"""


def grounded_problem(state: SymbolicState) -> str:
    """The problem for :func:`grounded_domain` (its objects are the domain's constants)."""
    validate_state(state)
    init_text = "\n    ".join(["(= (total-cost) 0)", *_init_facts(state)])
    return f"""(define (problem {PROBLEM_NAME})
  (:domain {DOMAIN_NAME})
  (:init
    {init_text}
  )
  (:goal {_goal(state)})
  (:metric minimize (total-cost))
)
"""


@dataclass(frozen=True)
class PddlTask:
    """A domain and a problem text, and how plan action names map back to plan strings.

    ``action_names`` is empty for the lifted writer (plans already read ``(push o2 dir1)``).
    """

    domain: str
    problem: str
    grounded: bool = False
    action_names: dict[str, str] = field(default_factory=dict)
    planning_domain: Domain | None = None  # the kinds the plan steps may name (None: the thesis's)

    def write(self, directory: str | Path) -> tuple[Path, Path]:
        """Write ``domain.pddl`` and ``problem.pddl`` into ``directory`` (created); return their paths."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        domain, problem = directory / "domain.pddl", directory / "problem.pddl"
        domain.write_text(self.domain)
        problem.write_text(self.problem)
        return domain, problem

    def parse_plan(self, text: str) -> list[str]:
        """A planner's plan text (Fast Downward's ``sas_plan``) -> ``["(push o2 dir1)", ...]``."""
        return parse_plan(text, self.action_names or None, self.planning_domain)


def to_pddl(state: SymbolicState, grounded: bool = False, strips: bool = False) -> PddlTask:
    """The PDDL task of ``state`` (validated): lifted, grounded, or grounded quantifier-free (``strips``)."""
    validate_state(state)
    domain = state.planning_domain
    if strips:
        return PddlTask(strips_domain(state), grounded_problem(state), True, grounded_action_names(state), domain)
    if grounded:
        return PddlTask(grounded_domain(state), grounded_problem(state), True, grounded_action_names(state), domain)
    return PddlTask(lifted_domain(domain), lifted_problem(state), False, {}, domain)


def parse_action(text: str, action_names: dict[str, str] | None = None, domain: Domain | None = None) -> str:
    """One plan step (``(push o2 dir1)``, ``(PUSH O2 DIR1)``, ``push-o2-dir1``) -> ``"(push o2 dir1)"``.

    ``domain``: the kinds a step may name (default: the thesis's grasp and push).
    """
    domain = _domain_of(None, domain)
    body = text.strip()
    if body.startswith("(") and body.endswith(")"):
        body = body[1:-1]
    parts = body.lower().split()
    if not parts:
        raise PlanParseError(f"empty plan step {text!r}", f"a plan step reads {domain.usage()}")
    if action_names is not None and len(parts) == 1:
        try:
            return action_names[parts[0]]
        except KeyError:
            raise PlanParseError(
                f"plan step {text!r} is not an action of the grounded domain",
                "plan with the domain written for this state",
            ) from None
    parsed = domain.parse_step("(" + " ".join(parts) + ")")
    if parsed is not None:
        return parsed[0].text(parsed[1])
    raise PlanParseError("plan step " + domain.not_a_step(text), "check the planner's domain")


def parse_plan(text: str, action_names: dict[str, str] | None = None, domain: Domain | None = None) -> list[str]:
    """Plan text, one step per line, ``;`` comments ignored (Fast Downward's format) -> plan strings."""
    steps = []
    for line in text.splitlines():
        line = line.split(";", 1)[0].strip()
        if line:
            steps.append(parse_action(line, action_names, domain))
    return steps


def split_action(action: str) -> tuple[str, tuple[str, ...]]:
    """``"(push o2 dir1)"`` -> ``("push", ("o2", "dir1"))``."""
    parts = action.strip().strip("()").split()
    if not parts:
        raise PlanParseError(f"empty action {action!r}", "an action reads (grasp o) or (push o d)")
    return parts[0], tuple(parts[1:])
