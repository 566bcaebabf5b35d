"""Validating symbolic states and reading/writing the ``tcf-plan`` state file.

The state file is JSON::

    {"objects": ["o0", "o1", "o2"],
     "facts": ["(on o0 o1)", "(block_grasp o1 o0)", "(block_push o1 o0 dir2)", "(ik_unfeasible_grasp o2)"],
     "push_costs": {"o0 dir1": 75, "o2 dir3": 4},
     "goal": ["o0", "o2"],
     "description": "optional free text"}

``facts``, ``push_costs``, ``goal``, ``costs``, ``actions`` and ``description`` are optional:
omitted push costs are 1, an omitted goal is every object; ``costs`` holds the costs of
other kinds' ground actions (``{"nudge o0 dir1": 2}``) and ``actions`` the action kinds of
the domain (``["grasp", "push", "nudge"]``; default the thesis's grasp and push). Objects are lowercase PDDL names (``o0``...); the
directions are always ``dir1..dir4``. Every problem raises a :class:`StateError` (a
:class:`StateFileError` for files) naming the fact or key and the fix.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from tcf.domain import DIRECTIONS, Domain
from tcf.files import STATE_FILE_MAX_BYTES, read_text_capped
from tcf.planning.errors import StateError, StateFileError
from tcf.symbolic import SymbolicState, format_fact

# PDDL names are case-insensitive and Fast Downward lowercases them in plans, so only
# lowercase names map back unambiguously; no '-' so grounded action names stay parseable.
NAME_RE = re.compile(r"[a-z][a-z0-9_]*\Z")
STATE_KEYS = ("objects", "facts", "push_costs", "goal", "costs", "actions", "description")


def parse_fact(text: str) -> tuple[str, ...]:
    """``"(on o0 o1)"`` -> ``("on", "o0", "o1")`` (syntax only; see :func:`check_fact`)."""
    if not isinstance(text, str):
        raise StateError(f"fact {text!r} is not a string", 'write facts as strings like "(on o0 o1)"')
    body = text.strip()
    if not (body.startswith("(") and body.endswith(")")) or "(" in body[1:-1] or ")" in body[1:-1]:
        raise StateError(f"malformed fact {text!r}", 'write one parenthesised atom like "(block_grasp o1 o0)"')
    parts = tuple(body[1:-1].split())
    if not parts:
        raise StateError(f"malformed fact {text!r}: it is empty", 'write one atom like "(on o0 o1)"')
    return parts


def check_fact(fact: tuple[str, ...], objects: Iterable[str], domain: Domain | None = None) -> None:
    """Raise a :class:`StateError` unless ``fact`` is a predicate of ``domain`` (default: the thesis's)
    over known objects and directions."""
    from tcf.domain import thesis_domain

    _check_fact(fact, set(objects), _signatures(domain or thesis_domain()))


def _signatures(domain: Domain) -> dict[str, tuple[str, ...]]:
    return {p.name: p.types for p in domain.predicates.values()}


def _check_fact(fact: tuple[str, ...], objs: set[str] | frozenset[str], signatures: dict[str, tuple[str, ...]]) -> None:
    """:func:`check_fact` with the object set and the predicate signatures made once per state
    (a 200-object state has ~38k facts: rebuilding them per fact cost a second)."""
    pred, args = fact[0], fact[1:]
    if pred not in signatures:
        raise StateError(f"fact {format_fact(fact)}: unknown predicate {pred!r}", f"use one of {', '.join(signatures)}")
    sig = signatures[pred]
    if len(args) != len(sig):
        usage = "(" + " ".join([pred, *("?o" if t == "obj" else "?d" for t in sig)]) + ")"
        raise StateError(f"fact {format_fact(fact)}: {pred} takes {len(sig)} argument(s), got {len(args)}",
                         f"write {usage}")
    for arg, kind in zip(args, sig):
        if kind == "direction" and arg not in DIRECTIONS:
            raise StateError(f"fact {format_fact(fact)}: {arg!r} is not a direction",
                             f"use one of {', '.join(DIRECTIONS)}")
        if kind == "obj" and arg not in objs:
            raise StateError(
                f"fact {format_fact(fact)}: unknown object {arg!r}",
                f"add {arg!r} to objects or use one of {', '.join(sorted(objs))}",
            )
    if len(sig) >= 2 and sig[1] == "obj" and args[0] == args[1]:
        raise StateError(
            f"fact {format_fact(fact)} relates {args[0]} to itself",
            "drop it: an object never blocks or supports itself",
        )


def check_cost(key: str, cost: Any) -> int:
    """A push cost as a positive int (integral floats are accepted); else a :class:`StateError`."""
    if isinstance(cost, bool) or not isinstance(cost, (int, float)) or not math.isfinite(cost) or cost != int(cost):
        raise StateError(
            f"push cost {key!r}: {cost!r} is not an integer", "push costs are positive integers (Sec. 3.4.3)"
        )
    if cost < 1:
        raise StateError(
            f"push cost {key!r}: {cost!r} is not positive", "push costs are integers >= 1; omitted costs are 1"
        )
    return int(cost)


def validate_state(state: SymbolicState) -> SymbolicState:
    """Check names, facts, costs and goal of ``state``; return it unchanged or raise :class:`StateError`."""
    domain = state.planning_domain
    reserved = domain.reserved_names
    if not state.objects:
        raise StateError("the state has no objects", 'list them, e.g. "objects": ["o0", "o1"]')
    seen: set[str] = set()
    for name in state.objects:
        if not isinstance(name, str) or not NAME_RE.match(name):
            raise StateError(
                f"object name {name!r} is not a lowercase PDDL name", "use names like o0, o1 (letters, digits, '_')"
            )
        if name in reserved:
            raise StateError(f"object name {name!r} is reserved by the domain", "rename it, e.g. o0")
        if name in seen:
            raise StateError(f"object {name!r} is listed twice", "list each object once")
        seen.add(name)
    signatures = _signatures(domain)
    for fact in sorted(state.facts):
        _check_fact(fact, seen, signatures)
    for (obj, direction), cost in state.push_costs.items():
        key = f"{obj} {direction}"
        if obj not in seen:
            raise StateError(f"push cost {key!r}: unknown object {obj!r}", f"use one of {', '.join(state.objects)}")
        if direction not in DIRECTIONS:
            raise StateError(
                f"push cost {key!r}: unknown direction {direction!r}", f"use one of {', '.join(DIRECTIONS)}"
            )
        check_cost(key, cost)
    for key, cost in state.costs.items():
        shown = " ".join(key)
        parsed = domain.parse_step("(" + shown + ")")
        if parsed is None or parsed[0].cost is not None or key[1] not in seen:
            variable = [a.name for a in domain.actions if a.cost is None]
            raise StateError(f"cost {shown!r} names no ground action with a per-action cost",
                             f"write 'KIND OBJECT ...' for a kind of {variable} and a known object")
        check_cost(shown, cost)
    if state.goal is not None:
        for obj in state.goal:
            if obj not in seen:
                raise StateError(
                    f"goal object {obj!r} is not one of the objects", f"use a subset of {', '.join(state.objects)}"
                )
        if len(set(state.goal)) != len(state.goal):
            raise StateError("the goal lists an object twice", "list each goal object once")
    return state


def state_from_dict(data: Mapping[str, Any], domain: Domain | None = None) -> SymbolicState:
    """Build and validate a :class:`SymbolicState` from the state-file form (raises :class:`StateError`).

    ``domain``: the planning domain (the run's action kinds); else the file's ``actions``
    (built through the registry), else the thesis's.
    """
    if not isinstance(data, Mapping):
        raise StateError(f"the state is a JSON {type(data).__name__}, not an object", 'write {"objects": [...], ...}')
    unknown = sorted(set(data) - set(STATE_KEYS))
    if unknown:
        raise StateError(f"unknown key(s) {', '.join(map(repr, unknown))}", f"valid keys are {', '.join(STATE_KEYS)}")
    if "objects" not in data:
        raise StateError("key 'objects' is missing", 'add "objects": ["o0", "o1", ...]')
    objects = data["objects"]
    if not isinstance(objects, list):
        raise StateError("key 'objects' is not a list", 'write "objects": ["o0", "o1", ...]')
    facts_raw = data.get("facts", [])
    if not isinstance(facts_raw, list):
        raise StateError("key 'facts' is not a list", 'write "facts": ["(on o0 o1)", ...]')
    costs_raw = data.get("push_costs", {})
    if not isinstance(costs_raw, Mapping):
        raise StateError("key 'push_costs' is not an object", 'write "push_costs": {"o0 dir1": 75, ...}')
    push_costs: dict[tuple[str, str], int] = {}
    written: dict[tuple[str, ...], str] = {}  # normalised key -> as written, across both cost tables
    for key, cost in costs_raw.items():
        parts = key.split() if isinstance(key, str) else []
        if len(parts) != 2:
            raise StateError(f"push cost key {key!r} is not 'OBJECT DIRECTION'", 'write keys like "o0 dir1"')
        _one_key(written, ("push", *parts), f"push_costs {key!r}")
        push_costs[(parts[0], parts[1])] = check_cost(key, cost)
    goal = data.get("goal")
    if goal is not None and not (isinstance(goal, list) and all(isinstance(g, str) for g in goal)):
        raise StateError("key 'goal' is not a list of object names", 'write "goal": ["o0", ...] or omit it')
    description = data.get("description", "")
    if not isinstance(description, str):
        raise StateError("key 'description' is not a string", "write free text or omit it")
    costs_other = data.get("costs", {})
    if not isinstance(costs_other, Mapping) or not all(isinstance(k, str) for k in costs_other):
        raise StateError("key 'costs' is not an object of 'KIND OBJECT ...' keys", 'write "costs": {"nudge o0 dir1": 2}')
    kinds = data.get("actions")
    if kinds is not None:
        if not (isinstance(kinds, list) and all(isinstance(k, str) for k in kinds)):
            raise StateError("key 'actions' is not a list of action kind names", 'write "actions": ["grasp", "push"]')
        if domain is None:
            from tcf.actions.kinds import build_kinds
            from tcf.errors import TcfError

            try:
                domain = build_kinds(kinds).domain
            except TcfError as exc:  # an unknown or broken kind: say so as a problem of this state
                raise StateError(f"key 'actions': {exc.message}", exc.fix) from None
        elif [a.name for a in domain.actions] != kinds:
            raise StateError(f"the state's actions {kinds} differ from the run's {[a.name for a in domain.actions]}",
                             "give the run the same kinds (actions=[...]) or drop the key")
    for key in costs_other:
        _one_key(written, tuple(key.split()), f"costs {key!r}")
    facts = {parse_fact(f) for f in facts_raw}
    state = SymbolicState(
        objects=list(objects), facts=facts, push_costs=push_costs, goal=None if goal is None else list(goal),
        costs={tuple(k.split()): check_cost(k, c) for k, c in costs_other.items()}, domain=domain,
    )
    validate_state(state)
    _check_no_on_cycle(state.facts)
    return state


def _one_key(written: dict[tuple[str, ...], str], key: tuple[str, ...], shown: str) -> None:
    """Record a cost key; the same ground action named twice (``"o0 dir1"`` / ``"o0  dir1"``, or a
    push in both ``push_costs`` and ``costs``) is a :class:`StateError`, not a silent merge."""
    if key in written:
        first = written[key]
        where = (f"two keys of {shown.split()[0]} (spaced differently)" if first.split()[0] == shown.split()[0]
                 else f"{shown} and {first}")
        raise StateError(f"{where} give the cost of the same action ({' '.join(key)})",
                         "give each action's cost once (a push's in push_costs as \"o0 dir1\")")
    if key[:1] == ("push",) and shown.startswith("costs "):
        raise StateError(f"{shown}: the push's cost belongs in push_costs (costs holds other kinds' actions)",
                         f"write it as \"push_costs\": {{\"{' '.join(key[1:])}\": ...}}")
    written[key] = shown


def _check_no_on_cycle(facts: Iterable[tuple[str, ...]]) -> None:
    """A :class:`StateError` naming the facts when ``on`` facts form a cycle ((on a b), (on b a)).

    Checked for state files only: the state generator cannot make one (Sec. 4.4.1's areas are
    antisymmetric), and the planners accept any fact set.
    """
    below: dict[str, list[str]] = {}
    for fact in sorted(facts):
        if fact[0] == "on" and len(fact) == 3:
            below.setdefault(fact[1], []).append(fact[2])
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    for start in sorted(below):
        if state.get(start):
            continue
        path, stack = [start], [iter(below.get(start, []))]
        state[start] = 1
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                state[path.pop()] = 2
                stack.pop()
                continue
            if state.get(nxt) == 1:
                loop = path[path.index(nxt):] + [nxt]
                shown = ", ".join(f"(on {a} {b})" for a, b in zip(loop, loop[1:]))
                raise StateError(f"the facts {shown} form a cycle: an object would stand on itself",
                                 "drop the fact that is wrong: each stack has a bottom object")
            if not state.get(nxt):
                state[nxt] = 1
                path.append(nxt)
                stack.append(iter(below.get(nxt, [])))


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """``json.loads`` hook: a key given twice in one JSON object is an error, not "the last wins"."""
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise StateError(f"key {key!r} is given twice in one JSON object",
                             "give each key once (JSON keeps only the last, silently)")
        out[key] = value
    return out


def load_state(path: str | Path, domain: Domain | None = None) -> SymbolicState:
    """Read a ``tcf-plan`` state file; a :class:`StateFileError` names the file, the key and the fix."""
    path = Path(path)
    try:  # size-capped, strict UTF-8 (tcf.files)
        text = read_text_capped(path, limit=STATE_FILE_MAX_BYTES, what="state file", error=StateFileError)
    except FileNotFoundError:
        raise StateFileError(
            f"state file {str(path)!r} not found", "give an existing JSON file with state=PATH"
        ) from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as exc:
        raise StateFileError(
            f"state file {str(path)!r} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}",
            "fix the JSON syntax (see the format in tcf/planning/state.py)",
        ) from None
    except RecursionError:
        raise StateFileError(
            f"state file {str(path)!r} is nested too deeply for a state (over ~1000 levels of [ or {{)",
            "a state is one object of lists and strings (see the format in tcf/planning/state.py)",
        ) from None
    except StateError as exc:  # a key given twice
        raise StateFileError(f"state file {str(path)!r}: {exc.message}", exc.fix) from None
    try:
        return state_from_dict(data, domain)
    except StateError as exc:
        raise StateFileError(f"state file {str(path)!r}: {exc.message}", exc.fix) from None


def save_state(state: SymbolicState, path: str | Path, description: str = "") -> Path:
    """Write ``state`` (validated) as a ``tcf-plan`` state file; returns the path."""
    validate_state(state)
    data = state.to_dict()
    if description:
        data["description"] = description
    path = Path(path)
    path.write_text(json.dumps(data, indent=2) + "\n")
    return path


def push_cost(state: SymbolicState, obj: str, direction: str) -> int:
    """The cost of ``(push obj direction)``: the state's value, 1 when omitted."""
    return int(state.push_costs.get((obj, direction), 1))
