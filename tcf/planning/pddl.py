"""PDDL of the table-clearing domain (thesis Sec. 3.4, Listings 3.1 and 3.2), and plans back.

Three writers, same semantics:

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

Semantics (Listing 3.1, read literally; :mod:`tcf.planning.semantics` simulates it):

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

from dataclasses import dataclass, field
from pathlib import Path

from tcf.planning.errors import PlanParseError
from tcf.planning.state import DIRECTIONS, push_cost, validate_state
from tcf.symbolic import SymbolicState

DOMAIN_NAME = "table_clearing"
PROBLEM_NAME = "table_clearing_problem"
GRASP_COST = 1
REQUIREMENTS = (
    ":typing :negative-preconditions :existential-preconditions :universal-preconditions "
    ":conditional-effects :action-costs"
)

_PREDICATES = """  (:predicates
    (removed ?o - obj)
    (on ?o1 - obj ?o2 - obj)
    (block_grasp ?o1 - obj ?o2 - obj)
    (block_push ?o1 - obj ?o2 - obj ?d - direction)
    (ik_unfeasible_dir ?o - obj ?d - direction)
    (ik_unfeasible_grasp ?o - obj)
  )"""

# Effects that every action has: all IK facts are stale after any action.
_CLEAR_IK = """      (forall (?x - obj ?e - direction)
        (when (ik_unfeasible_dir ?x ?e) (not (ik_unfeasible_dir ?x ?e))))
      (forall (?x - obj)
        (when (ik_unfeasible_grasp ?x) (not (ik_unfeasible_grasp ?x))))"""


def _grasp_body(o: str, cost: str) -> str:
    """Precondition and effect of grasping ``o`` (a variable ``?o`` or a constant)."""
    return f"""    :precondition (and
      (not (exists (?x - obj) (on ?x {o})))
      (not (exists (?x - obj) (block_grasp ?x {o})))
      (not (ik_unfeasible_grasp {o})))
    :effect (and
      (removed {o})
      (forall (?x - obj)
        (when (on {o} ?x) (not (on {o} ?x))))
      (forall (?x - obj)
        (when (block_grasp {o} ?x) (not (block_grasp {o} ?x))))
      (forall (?x - obj ?e - direction)
        (when (block_push {o} ?x ?e) (not (block_push {o} ?x ?e))))
{_CLEAR_IK}
      (increase (total-cost) {cost}))"""


def _push_body(o: str, d: str, cost: str) -> str:
    """Precondition and effect of pushing ``o`` along ``d`` (variables or constants)."""
    return f"""    :precondition (and
      (not (exists (?x - obj) (block_push ?x {o} {d})))
      (not (exists (?x - obj) (on ?x {o})))
      (not (exists (?x - obj) (on {o} ?x)))
      (not (ik_unfeasible_dir {o} {d})))
    :effect (and
      (forall (?x - obj ?e - direction)
        (and (when (block_push {o} ?x ?e) (not (block_push {o} ?x ?e)))
             (when (block_push ?x {o} ?e) (not (block_push ?x {o} ?e)))))
      (forall (?x - obj)
        (and (when (block_grasp {o} ?x) (not (block_grasp {o} ?x)))
             (when (block_grasp ?x {o}) (not (block_grasp ?x {o})))))
{_CLEAR_IK}
      (increase (total-cost) {cost}))"""


def lifted_domain() -> str:
    """The lifted domain: the same text for every problem."""
    return f"""(define (domain {DOMAIN_NAME})
  (:requirements {REQUIREMENTS})
  (:types obj direction)
{_PREDICATES}
  (:functions (total-cost) - number (push-cost ?o - obj ?d - direction) - number)
  (:action grasp
    :parameters (?o - obj)
{_grasp_body("?o", str(GRASP_COST))}
  )
  (:action push
    :parameters (?o - obj ?d - direction)
{_push_body("?o", "?d", "(push-cost ?o ?d)")}
  )
)
"""


def _init_facts(state: SymbolicState) -> list[str]:
    return ["(" + " ".join(f) + ")" for f in sorted(state.facts)]


def _goal(state: SymbolicState) -> str:
    atoms = " ".join(f"(removed {o})" for o in state.goal_objects)
    return f"(and {atoms})"


def lifted_problem(state: SymbolicState) -> str:
    """The problem of ``state`` for :func:`lifted_domain` (every push cost listed, 1 when omitted)."""
    validate_state(state)
    objects = " ".join(state.objects)
    init = ["(= (total-cost) 0)", *_init_facts(state)]
    init += [f"(= (push-cost {o} {d}) {push_cost(state, o, d)})" for o in state.objects for d in DIRECTIONS]
    init_text = "\n    ".join(init)
    return f"""(define (problem {PROBLEM_NAME})
  (:domain {DOMAIN_NAME})
  (:objects {objects} - obj {" ".join(DIRECTIONS)} - direction)
  (:init
    {init_text}
  )
  (:goal {_goal(state)})
  (:metric minimize (total-cost))
)
"""


def grounded_action_names(state: SymbolicState) -> dict[str, str]:
    """Grounded action name -> the plan string it stands for (``push-o0-dir1`` -> ``(push o0 dir1)``)."""
    names = {f"grasp-{o}": f"(grasp {o})" for o in state.objects}
    names.update({f"push-{o}-{d}": f"(push {o} {d})" for o in state.objects for d in DIRECTIONS})
    return names


def grounded_domain(state: SymbolicState) -> str:
    """Listing 3.1's per-problem domain: one action per grasp and per push, costs as constants."""
    validate_state(state)
    actions = []
    for o in state.objects:
        actions.append(f"  (:action grasp-{o}\n    :parameters ()\n{_grasp_body(o, str(GRASP_COST))}\n  )")
        for d in DIRECTIONS:
            body = _push_body(o, d, str(push_cost(state, o, d)))
            actions.append(f"  (:action push-{o}-{d}\n    :parameters ()\n{body}\n  )")
    action_text = "\n".join(actions)
    return f"""(define (domain {DOMAIN_NAME})
  (:requirements {REQUIREMENTS})
  (:types obj direction)
  (:constants {" ".join(state.objects)} - obj {" ".join(DIRECTIONS)} - direction)
{_PREDICATES}
  (:functions (total-cost) - number)
{action_text}
)
"""


def _strips_actions(state: SymbolicState) -> list[str]:
    """Listing 3.1's actions with every quantifier expanded over the objects.

    ``(when p (not p))`` is written ``(not p)`` (same meaning: deleting a false fact does
    nothing) and ``x = o`` terms are left out (self facts are rejected by validation and no
    action adds facts). The task then has neither axioms (Fast Downward compiles negated
    ``exists`` into axioms) nor conditional effects, so heuristics like LM-cut apply.
    """
    objs, actions = state.objects, []
    clear_ik = [f"(not (ik_unfeasible_dir {x} {e}))" for x in objs for e in DIRECTIONS]
    clear_ik += [f"(not (ik_unfeasible_grasp {x}))" for x in objs]

    def action(name: str, pre: list[str], eff: list[str], cost: int) -> str:
        pre_text = "\n      ".join(pre)
        eff_text = "\n      ".join([*eff, f"(increase (total-cost) {cost})"])
        return f"  (:action {name}\n    :parameters ()\n    :precondition (and\n      {pre_text})\n    :effect (and\n      {eff_text})\n  )"

    for o in objs:
        others = [x for x in objs if x != o]
        pre = [f"(not (on {x} {o}))" for x in others] + [f"(not (block_grasp {x} {o}))" for x in others]
        pre.append(f"(not (ik_unfeasible_grasp {o}))")
        eff = [f"(removed {o})", *(f"(not (on {o} {x}))" for x in others)]
        eff += [f"(not (block_grasp {o} {x}))" for x in others]
        eff += [f"(not (block_push {o} {x} {e}))" for x in others for e in DIRECTIONS]
        actions.append(action(f"grasp-{o}", pre, eff + clear_ik, GRASP_COST))
        for d in DIRECTIONS:
            pre = [f"(not (block_push {x} {o} {d}))" for x in others] + [f"(not (on {x} {o}))" for x in others]
            pre += [f"(not (on {o} {x}))" for x in others] + [f"(not (ik_unfeasible_dir {o} {d}))"]
            eff = [f"(not (block_push {o} {x} {e}))" for x in others for e in DIRECTIONS]
            eff += [f"(not (block_push {x} {o} {e}))" for x in others for e in DIRECTIONS]
            eff += [f"(not (block_grasp {o} {x}))" for x in others] + [f"(not (block_grasp {x} {o}))" for x in others]
            actions.append(action(f"push-{o}-{d}", pre, eff + clear_ik, push_cost(state, o, d)))
    return actions


def strips_domain(state: SymbolicState) -> str:
    """The grounded domain without quantifiers or conditional effects (see :func:`_strips_actions`)."""
    validate_state(state)
    action_text = "\n".join(_strips_actions(state))
    return f"""(define (domain {DOMAIN_NAME})
  (:requirements :typing :negative-preconditions :action-costs)
  (:types obj direction)
  (:constants {" ".join(state.objects)} - obj {" ".join(DIRECTIONS)} - direction)
{_PREDICATES}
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
        return parse_plan(text, self.action_names or None)


def to_pddl(state: SymbolicState, grounded: bool = False, strips: bool = False) -> PddlTask:
    """The PDDL task of ``state`` (validated): lifted, grounded, or grounded quantifier-free (``strips``)."""
    validate_state(state)
    if strips:
        return PddlTask(strips_domain(state), grounded_problem(state), True, grounded_action_names(state))
    if grounded:
        return PddlTask(grounded_domain(state), grounded_problem(state), True, grounded_action_names(state))
    return PddlTask(lifted_domain(), lifted_problem(state), False, {})


def parse_action(text: str, action_names: dict[str, str] | None = None) -> str:
    """One plan step (``(push o2 dir1)``, ``(PUSH O2 DIR1)``, ``push-o2-dir1``) -> ``"(push o2 dir1)"``."""
    body = text.strip()
    if body.startswith("(") and body.endswith(")"):
        body = body[1:-1]
    parts = body.lower().split()
    if not parts:
        raise PlanParseError(f"empty plan step {text!r}", "a plan step reads (grasp o) or (push o d)")
    if action_names is not None and len(parts) == 1:
        try:
            return action_names[parts[0]]
        except KeyError:
            raise PlanParseError(
                f"plan step {text!r} is not an action of the grounded domain",
                "plan with the domain written for this state",
            ) from None
    name, args = parts[0], parts[1:]
    if name == "grasp" and len(args) == 1:
        return f"(grasp {args[0]})"
    if name == "push" and len(args) == 2 and args[1] in DIRECTIONS:
        return f"(push {args[0]} {args[1]})"
    raise PlanParseError(f"plan step {text!r} is neither (grasp o) nor (push o d)", "check the planner's domain")


def parse_plan(text: str, action_names: dict[str, str] | None = None) -> list[str]:
    """Plan text, one step per line, ``;`` comments ignored (Fast Downward's format) -> plan strings."""
    steps = []
    for line in text.splitlines():
        line = line.split(";", 1)[0].strip()
        if line:
            steps.append(parse_action(line, action_names))
    return steps


def split_action(action: str) -> tuple[str, tuple[str, ...]]:
    """``"(push o2 dir1)"`` -> ``("push", ("o2", "dir1"))``."""
    parts = action.strip().strip("()").split()
    if not parts:
        raise PlanParseError(f"empty action {action!r}", "an action reads (grasp o) or (push o d)")
    return parts[0], tuple(parts[1:])
