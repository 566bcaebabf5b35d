"""The symbolic domain of table clearing, declared once (thesis Sec. 3.4.3, Listing 3.1).

Every planner representation is generated from a :class:`Domain`: the PDDL texts
(:mod:`tcf.planning.pddl`: lifted, grounded, quantifier-free), the reference semantics
(:mod:`tcf.planning.semantics`), the native planner's bit masks and the unified-planning
model. A domain is the base predicates (``removed``, ``on``) plus one
:class:`ActionSchema` per action kind (:mod:`tcf.actions`), each bringing the predicates
that block it and the ``ik_unfeasible_*`` predicate that marks it unreachable (Sec. 3.5).

The rules every schema follows (they make the domain *monotone*: no action adds a fact a
precondition forbids, so an applicable action stays applicable; the native planner's
pruning and dead-end test rest on it, and :meth:`Domain.check` enforces it):

- preconditions are ``forbidden`` atoms ("no fact matches", variables that are not
  parameters are existential: ``(not (exists (?x - obj) (on ?x ?o)))``), the kind's own
  ``ik_unfeasible`` atom over its parameters, and ``required`` atoms over parameters of
  predicates no action changes (static facts, e.g. a pair that touches);
- effects add atoms over the parameters (only of predicates no precondition forbids:
  ``removed``) and delete every fact matching a ``deletes`` pattern (other variables are
  universal; patterns of predicates that no chosen kind brings are dropped; an action that
  removes its object, or ``clears`` it of its neighbours, also deletes the blocking facts that
  implies, whichever kind brought them); every action also deletes every ``ik_unfeasible_*``
  fact (the scene changed, the IK answers are stale);
- the cost is a constant or, with ``cost=None``, a per-ground-action value of the state
  (:meth:`tcf.symbolic.SymbolicState.cost_of`), written as the PDDL function ``cost_function``.

Facts are tuples of strings (``("block_push", "o1", "o0", "dir2")``). Ground atoms that
relate an object to itself (first two arguments the same object) never exist and are left
out of grounding. No engine and no numpy here.
"""

from __future__ import annotations

import itertools
import operator
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import cached_property

from tcf.errors import ConfigError

Fact = tuple[str, ...]
TYPES = ("obj", "direction")
DIRECTIONS: tuple[str, ...] = ("dir1", "dir2", "dir3", "dir4")
GOAL_PREDICATE = "removed"


class DomainError(ConfigError):
    """A schema breaks the domain's rules (a third-party kind's author sees this at start-up)."""

    def __init__(self, message: str, fix: str | None = None) -> None:
        super().__init__(message, fix or "fix the action kind's ActionSchema (rules: tcf/domain.py)")


@dataclass(frozen=True)
class Predicate:
    """A predicate with its argument types (``obj`` / ``direction``)."""

    name: str
    types: tuple[str, ...]
    doc: str = ""

    @property
    def self_relation(self) -> bool:
        """True when its first two arguments are objects (an object never relates to itself)."""
        return len(self.types) >= 2 and self.types[0] == self.types[1] == "obj"


@dataclass(frozen=True)
class Atom:
    """A predicate over variables (``?o``) and constants (``dir1``)."""

    predicate: str
    args: tuple[str, ...]

    @staticmethod
    def parse(text: str) -> Atom:
        """``"(block_push ?x ?o ?d)"`` -> ``Atom("block_push", ("?x", "?o", "?d"))``."""
        parts = text.strip().strip("()").split()
        if not parts:
            raise DomainError(f"empty atom {text!r}")
        return Atom(parts[0], tuple(parts[1:]))

    def variables(self) -> tuple[str, ...]:
        """The variables of the atom, in order, without repeats."""
        return tuple(dict.fromkeys(a for a in self.args if a.startswith("?")))

    def text(self) -> str:
        """``(block_push ?x ?o ?d)``."""
        return "(" + " ".join((self.predicate, *self.args)) + ")"

    def ground(self, binding: dict[str, str]) -> Fact:
        """The fact for a binding of every variable."""
        return (self.predicate, *(binding.get(a, a) for a in self.args))


def _covers(pattern: Atom, atom: Atom, params: tuple[str, ...]) -> bool:
    """True when delete ``pattern`` matches every fact ``atom`` does (same parameters in the same
    places, free variables elsewhere)."""
    if pattern.predicate != atom.predicate or len(pattern.args) != len(atom.args):
        return False
    return all(p == a if a in params else (p.startswith("?") and p not in params)
               for p, a in zip(pattern.args, atom.args))


def _atoms(items: tuple | list) -> tuple[Atom, ...]:
    return tuple(a if isinstance(a, Atom) else Atom.parse(a) for a in items)


@dataclass(frozen=True)
class ActionSchema:
    """One action kind's symbolic part: parameters, preconditions, effects and cost.

    Attributes:
        name: the PDDL action name (``push``); the plan reads ``(push o0 dir1)``.
        params: ``(variable, type)`` pairs, the acted-on object first: ``(("?o", "obj"), ("?d", "direction"))``.
        forbidden: atoms no fact may match (extra variables existential).
        deletes: fact patterns deleted (extra variables universal).
        adds: atoms over the parameters made true (only predicates nothing forbids).
        required: static atoms over the parameters that must hold.
        unreachable: the predicate that marks a ground action unreachable (same parameters).
        cost: the constant cost, or None for a per-ground-action cost read from the state.
        cost_function: the PDDL function name of a per-ground-action cost (``push-cost``).
        predicates: the predicates this kind brings (its blocking predicates and ``unreachable``).
        doc: one line for the domain listing.
        clears: the action moves its object clear of every neighbour (a push): every blocking
            fact with the object in either place is deleted (:meth:`Domain.deletes`).
    """

    name: str
    params: tuple[tuple[str, str], ...]
    forbidden: tuple[Atom, ...] = ()
    deletes: tuple[Atom, ...] = ()
    adds: tuple[Atom, ...] = ()
    required: tuple[Atom, ...] = ()
    unreachable: str = ""
    cost: int | None = 1
    cost_function: str = ""
    predicates: tuple[Predicate, ...] = ()
    doc: str = ""
    clears: bool = False

    @staticmethod
    def make(name: str, params: str, *, forbidden: list[str] = (), deletes: list[str] = (), adds: list[str] = (),
             required: list[str] = (), unreachable: str = "", cost: int | None = 1, cost_function: str = "",
             predicates: tuple[Predicate, ...] = (), doc: str = "", clears: bool = False) -> ActionSchema:
        """A schema from PDDL-like text: ``params="?o - obj ?d - direction"``, atoms as ``"(on ?x ?o)"``."""
        words = params.split()
        if len(words) % 3 or any(words[i + 1] != "-" for i in range(0, len(words), 3)):
            raise DomainError(f"action {name}: parameters {params!r} are not '?v - type ...'")
        pairs = [(words[i], words[i + 2]) for i in range(0, len(words), 3)]
        return ActionSchema(name, tuple(pairs), _atoms(forbidden), _atoms(deletes), _atoms(adds), _atoms(required),
                            unreachable, cost, cost_function, tuple(predicates), doc, clears)

    @property
    def param_names(self) -> tuple[str, ...]:
        """The parameter variables in order."""
        return tuple(v for v, _ in self.params)

    @property
    def unreachable_atom(self) -> Atom | None:
        """``(ik_unfeasible_dir ?o ?d)``: the atom that marks this ground action unreachable."""
        return Atom(self.unreachable, self.param_names) if self.unreachable else None

    def text(self, args: tuple[str, ...]) -> str:
        """The plan step of a ground action: ``(push o0 dir1)``."""
        return "(" + " ".join((self.name, *args)) + ")"


@dataclass(frozen=True)
class GroundAction:
    """One ground action: its plan text, ground preconditions and effects, and cost."""

    schema: ActionSchema
    args: tuple[str, ...]
    forbidden: frozenset[Fact]
    required: frozenset[Fact]
    adds: frozenset[Fact]
    deletes: frozenset[Fact]  # the action's own deletes (the ik facts are cleared by every action besides)
    cost: int

    @property
    def text(self) -> str:
        """``(push o0 dir1)``."""
        return self.schema.text(self.args)

    @property
    def obj(self) -> str:
        """The object acted on (the first parameter)."""
        return self.args[0]


BASE_PREDICATES = (
    Predicate("removed", ("obj",), "the object is off the table (in the bin)"),
    Predicate("on", ("obj", "obj"), "(on a b): a stands on b (Eq. 4.4.1)"),
)


@dataclass(frozen=True)
class Domain:
    """The base predicates and the action kinds' schemas, in the order the kinds were chosen."""

    actions: tuple[ActionSchema, ...]
    directions: tuple[str, ...] = DIRECTIONS
    name: str = "table_clearing"
    base_predicates: tuple[Predicate, ...] = BASE_PREDICATES
    def __post_init__(self) -> None:
        self.check()

    @cached_property
    def predicates(self) -> dict[str, Predicate]:
        """Every predicate by name: the base ones, then each kind's."""
        out: dict[str, Predicate] = {}
        for p in (*self.base_predicates, *(p for a in self.actions for p in a.predicates)):
            if p.name in out and out[p.name] != p:
                raise DomainError(f"predicate {p.name} is declared twice with different arguments: "
                                  f"{out[p.name].types} and {p.types}")
            out[p.name] = p
        return out

    @cached_property
    def schemas(self) -> dict[str, ActionSchema]:
        """Action schemas by name."""
        return {a.name: a for a in self.actions}

    @cached_property
    def unreachable_predicates(self) -> tuple[str, ...]:
        """The ``ik_unfeasible_*`` predicates (deleted by every action)."""
        return tuple(dict.fromkeys(a.unreachable for a in self.actions if a.unreachable))

    @cached_property
    def static_predicates(self) -> frozenset[str]:
        """Predicates no action adds or deletes (facts fixed for the whole problem)."""
        changed = {atom.predicate for a in self.actions for atom in (*a.adds, *self.deletes(a))}
        changed |= set(self.unreachable_predicates)
        return frozenset(p for p in self.predicates if p not in changed)

    @cached_property
    def reserved_names(self) -> frozenset[str]:
        """Names an object may not take: the domain's own symbols."""
        names = {*self.directions, *self.predicates, *self.schemas, *TYPES, "total-cost"}
        names |= {a.cost_function for a in self.actions if a.cost_function}
        return frozenset(names)

    @cached_property
    def blocking_predicates(self) -> tuple[Predicate, ...]:
        """The kinds' relations of two objects (``(block_grasp a b)``: a blocks b): not the base
        predicates, not ``ik_unfeasible_*``, not static facts some kind requires."""
        base = {p.name for p in self.base_predicates}
        skip = base | set(self.unreachable_predicates) | {atom.predicate for a in self.actions for atom in a.required}
        return tuple(p for p in self.predicates.values() if p.self_relation and p.name not in skip)

    def deletes(self, schema: ActionSchema) -> tuple[Atom, ...]:
        """``schema``'s delete patterns over this domain's predicates, and the ones every kind implies.

        Patterns of a predicate only an absent kind brings (grasp deletes ``block_push`` in a
        run without pushes) are dropped. Implied: an action that removes its object deletes
        every blocking fact the object is the blocker of (a gone object blocks nothing), and
        one that ``clears`` its object (moves it clear of every neighbour) every blocking fact
        it is in, either way. So a kind with its own blocking predicate needs no edit of the
        other kinds' schemas.
        """
        own = [atom for atom in schema.deletes if atom.predicate in self.predicates]
        o = schema.param_names[0]
        removes = any(atom.predicate == GOAL_PREDICATE and atom.args[:1] == (o,) for atom in schema.adds)
        implied = []
        for p in self.blocking_predicates:
            rest = tuple(f"?_{k}" for k in range(len(p.types) - 1))
            if removes or schema.clears:
                implied.append(Atom(p.name, (o, *rest)))
            if schema.clears:
                implied.append(Atom(p.name, (rest[0], o, *rest[1:])))
        for atom in implied:
            if not any(_covers(e, atom, schema.param_names) for e in own):
                own.append(atom)
        return tuple(own)

    def schema(self, name: str) -> ActionSchema:
        """The schema called ``name`` (a :class:`DomainError` lists the kinds)."""
        try:
            return self.schemas[name]
        except KeyError:
            raise DomainError(f"no action kind {name!r} in this domain (kinds: {', '.join(self.schemas)})") from None

    def variable_types(self, schema: ActionSchema) -> dict[str, str]:
        """Every variable of ``schema`` (parameters and quantified ones) with its type."""
        types = dict(schema.params)
        for atom in (*schema.forbidden, *self.deletes(schema), *schema.adds, *schema.required):
            pred = self.predicates.get(atom.predicate)
            if pred is None:
                raise DomainError(f"action {schema.name}: unknown predicate {atom.predicate!r} in {atom.text()}")
            if len(atom.args) != len(pred.types):
                raise DomainError(f"action {schema.name}: {atom.text()} has {len(atom.args)} argument(s); "
                                  f"{pred.name} takes {len(pred.types)}")
            for arg, t in zip(atom.args, pred.types):
                if not arg.startswith("?"):
                    if t == "direction" and arg not in self.directions:
                        raise DomainError(f"action {schema.name}: {arg!r} in {atom.text()} is no direction")
                    continue
                if types.setdefault(arg, t) != t:
                    raise DomainError(f"action {schema.name}: variable {arg} is used as {types[arg]} and as {t}")
        return types

    def check(self) -> None:
        """Raise a :class:`DomainError` unless every schema follows the rules of the module docstring."""
        if not self.actions:
            raise DomainError("the domain has no action kinds", "choose some, e.g. actions=[grasp,push]")
        names = [a.name for a in self.actions]
        if len(set(names)) != len(names):
            raise DomainError(f"action kinds listed twice: {names}")
        preds = self.predicates
        forbidden_preds = {atom.predicate for a in self.actions for atom in a.forbidden}
        forbidden_preds |= set(self.unreachable_predicates)
        for a in self.actions:
            if not a.params or a.params[0][1] != "obj":
                raise DomainError(f"action {a.name}: its first parameter must be the object acted on (type obj)")
            for v, t in a.params:
                if t not in TYPES:
                    raise DomainError(f"action {a.name}: parameter {v} has unknown type {t!r} (use obj or direction)")
            self.variable_types(a)
            params = set(a.param_names)
            for atom in (*a.adds, *a.required):
                extra = set(atom.variables()) - params
                if extra:
                    raise DomainError(f"action {a.name}: {atom.text()} uses {sorted(extra)}, not parameters")
            for atom in a.adds:
                if atom.predicate in forbidden_preds:
                    raise DomainError(
                        f"action {a.name} adds {atom.text()}, which a precondition forbids: the domain would not be "
                        "monotone (see tcf.domain)", )
            if a.unreachable:
                p = preds.get(a.unreachable)
                if p is None or p.types != tuple(t for _, t in a.params):
                    raise DomainError(f"action {a.name}: declare predicate {a.unreachable} with the action's "
                                      f"parameter types {tuple(t for _, t in a.params)} in its predicates")
            if a.cost is None and not a.cost_function:
                raise DomainError(f"action {a.name}: a per-ground-action cost needs a cost_function name")
            if a.cost is not None and (not isinstance(a.cost, int) or a.cost < 1):
                raise DomainError(f"action {a.name}: cost {a.cost!r} is not a positive integer")
        static = self.static_predicates
        for a in self.actions:
            for atom in a.required:
                if atom.predicate not in static:
                    raise DomainError(f"action {a.name} requires {atom.text()}, but some action changes "
                                      f"{atom.predicate}: required facts must be static")

    # grounding ---------------------------------------------------------------------------
    def values(self, t: str, objects: list[str] | tuple[str, ...]) -> tuple[str, ...]:
        """The constants of type ``t``."""
        return tuple(objects) if t == "obj" else self.directions

    def ground_atoms(self, pred: Predicate, objects: list[str] | tuple[str, ...],
                     tick: Callable[[], None] | None = None) -> list[Fact]:
        """Every ground fact of ``pred`` over ``objects`` (self-relations left out), in
        ``itertools.product`` order; ``tick`` is called before each value of the first argument
        (a caller's deadline check, as in :meth:`ground`)."""
        if not pred.types:
            return [(pred.name,)]
        first, *rest = (self.values(t, objects) for t in pred.types)
        name, self_relation = pred.name, pred.self_relation
        out: list[Fact] = []
        for a in first:
            if tick is not None:
                tick()
            if self_relation:
                out += [(name, a, *args) for args in itertools.product(*rest) if args[0] != a]
            else:
                out += [(name, a, *args) for args in itertools.product(*rest)]
        return out

    def _expand(self, atom: Atom, binding: dict[str, str], types: dict[str, str],
                objects: tuple[str, ...]) -> list[Fact]:
        """Every fact matching ``atom`` under ``binding``, its other variables over their types' constants."""
        free = [v for v in atom.variables() if v not in binding]
        fixed = atom.ground(binding)  # the predicate, then each argument: its value, or the free variable's name
        if not free:
            facts = [fixed]
        else:
            # fact = pick(fixed + values): each place takes its fixed value or its free variable's value
            pick = operator.itemgetter(*(len(fixed) + free.index(a) if a in free else i
                                         for i, a in enumerate(fixed)))
            facts = [pick(fixed + values)
                     for values in itertools.product(*(self.values(types[v], objects) for v in free))]
        if self.predicates[atom.predicate].self_relation:
            return [f for f in facts if f[1] != f[2]]
        return facts

    @cached_property
    def _structures(self) -> dict[tuple[str, ...], list[GroundAction]]:
        return {}

    def _ground_structure(self, objects: tuple[str, ...], tick: Callable[[], None] | None = None) -> list[GroundAction]:
        """The ground actions over ``objects`` with cost 1 for per-ground-action costs (cached: one
        planning decision grounds the same objects for every replanning call). ``tick`` is called
        before each ground action is built (a caller's deadline check; what it raises ends the
        grounding, and nothing is cached)."""
        hit = self._structures.get(objects)
        if hit is not None:
            return hit
        out: list[GroundAction] = []
        typed = [(a, self.variable_types(a), self.deletes(a)) for a in self.actions]
        # An atom's facts depend only on the values of its bound variables: (ik_unfeasible_dir ?x ?d)
        # is the same n x 4 facts in every action's deletes. Expanding each (atom, values) once, and
        # sharing its fact tuples, makes grounding 7x faster at 60 objects and ~15x at 200 (13 s before).
        expanded: dict[tuple[str, Atom, tuple[str | None, ...]], list[Fact]] = {}

        def expand(schema: ActionSchema, atom: Atom, binding: dict[str, str], types: dict[str, str]) -> list[Fact]:
            key = (schema.name, atom, tuple(binding.get(a) for a in atom.args))
            facts = expanded.get(key)
            if facts is None:
                facts = expanded[key] = self._expand(atom, binding, types, objects)
            return facts

        for obj in objects:
            for schema, types, deletes in typed:
                rest = schema.params[1:]
                for values in itertools.product(*(self.values(t, objects) for _, t in rest)):
                    if tick is not None:
                        tick()
                    args = (obj, *values)
                    binding = dict(zip(schema.param_names, args))
                    if any(binding[v] == binding[w] for (v, tv), (w, tw) in itertools.combinations(schema.params, 2)
                           if tv == tw == "obj"):
                        continue  # one object twice (a pair of an object with itself)
                    forbidden = {f for atom in schema.forbidden for f in expand(schema, atom, binding, types)}
                    if schema.unreachable_atom is not None:
                        forbidden.add(schema.unreachable_atom.ground(binding))
                    out.append(GroundAction(
                        schema, args, frozenset(forbidden),
                        frozenset(atom.ground(binding) for atom in schema.required),
                        frozenset(atom.ground(binding) for atom in schema.adds),
                        frozenset(f for atom in deletes for f in expand(schema, atom, binding, types)),
                        schema.cost if schema.cost is not None else 1,
                    ))
        if len(self._structures) > 32:
            self._structures.clear()
        self._structures[objects] = out
        return out

    def ground(self, objects: list[str] | tuple[str, ...], cost_of=None,  # type: ignore[no-untyped-def]
               tick: Callable[[], None] | None = None) -> list[GroundAction]:
        """Every ground action over ``objects``, object-major: for each object, each kind, each binding.

        ``cost_of(name, args) -> int`` gives the per-ground-action costs (1 when None). The
        order (grasp o0, push o0 dir1..dir4, grasp o1, ...) fixes planners' tie-breaking.
        ``tick``: see :meth:`_ground_structure` (a planner's time limit).
        """
        structure = self._ground_structure(tuple(objects), tick)
        if cost_of is None:
            return list(structure)
        return [g if g.schema.cost is not None else replace(g, cost=int(cost_of(g.schema.name, g.args)))
                for g in structure]

    def parse_step(self, text: str) -> tuple[ActionSchema, tuple[str, ...]] | None:
        """``"(push o2 dir1)"`` -> (schema, args) when the name and arity fit a kind, else None."""
        parts = text.strip().strip("()").lower().split()
        if not parts or parts[0] not in self.schemas:
            return None
        schema = self.schemas[parts[0]]
        args = tuple(parts[1:])
        if len(args) != len(schema.params):
            return None
        for a, (_, t) in zip(args, schema.params):
            if t == "direction" and a not in self.directions:
                return None
        return schema, args

    def not_a_step(self, text: str) -> str:
        """The message for a plan step that names no ground action of this domain."""
        forms = self.usage().split(" or ")
        if len(forms) == 1:
            return f"{text!r} is not {forms[0]}"
        if len(forms) == 2:
            return f"{text!r} is neither {forms[0]} nor {forms[1]}"
        return f"{text!r} is none of {', '.join(forms)}"

    def usage(self) -> str:
        """How plan steps read: ``(grasp o) or (push o d)``."""
        forms = ["(" + " ".join([a.name, *("o" if t == "obj" else "d" for _, t in a.params)]) + ")"
                 for a in self.actions]
        return " or ".join(forms)


_THESIS: Domain | None = None


def thesis_domain() -> Domain:
    """The thesis's domain: the built-in ``grasp`` and ``push`` kinds (Listing 3.1)."""
    global _THESIS
    if _THESIS is None:
        from tcf.actions.kinds import thesis_kinds

        _THESIS = thesis_kinds().domain
    return _THESIS
