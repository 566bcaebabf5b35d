"""The native planner: the state's domain solved in-process by A* over bitset states.

Semantics
---------
Exactly those of :mod:`tcf.planning.semantics` for the state's :class:`tcf.domain.Domain`
(the run's action kinds; Listing 3.1's grasp and push by default), so a kind added by a
plugin is planned without editing this module. The domain is monotone (:mod:`tcf.domain`):
every precondition is a forbidden fact or a static required one, and every effect adds
facts no precondition forbids (``removed``) or deletes facts, so a ground action is masks:

    applicable(s)  <=>  s & pre == 0      (static required facts are checked once, when grounding)
    apply(s)        =   (s & keep) | add

and every action deletes every ``ik_unfeasible_*`` fact. Goal: ``removed(o)`` for every goal
object (sub-goals: only those). Actions on removed objects are allowed (the listing has no
``(not (removed ?o))``); an initial state with ``removed`` facts is planned literally.

Encoding
--------
A state is ONE Python int: one bit per ground atom of the domain's predicates (the
``removed`` atoms first, bit o for object o; self-relations left out). Ints hash and compare
fast, so the closed set is keyed by the state itself.

Search
------
A* with duplicate detection (best g per state; a state reached again more cheaply is
reopened, so an admissible heuristic keeps the plan optimal). Ties of f are broken by larger
g, then by insertion order; successors are generated in the domain's ground order (grasp o0,
push o0 dir1..dir4, grasp o1, ...): the same state gives the same plan, whatever the
machine's speed. ``max_nodes`` bounds expansions and ``time_limit`` the wall clock; both end
in status ``timeout``.

With pruning (the default) the search runs over *settled* states: after every action the
forced actions (below) are applied until none is left (:meth:`Encoding.settle`), so a chain
of forced grasps is one step of the search, its cost the sum, the heuristic evaluated at
its end only; ``expanded`` counts settled states. A settled state without ik facts expands
the applicable actions of one strong stubborn set (below) instead of all of them.

The time limit covers the whole :meth:`NativePlanner.plan` call (grounding, masks, search)
and is read at a fixed wall-clock granularity, not every k expansions: a :class:`_Clock`
is ticked at every expansion, at every ground action built, in every round of the dead-end
fixpoint and of ``mandatory``, at every action a stubborn set reads, and at every branch of
the exact vertex cover / hitting set of the heuristic (the evaluation that can take seconds on a dense 60-object state). The longest
stretch without a clock read is one of those steps (a few milliseconds at 200 objects), so
a 1 s limit ends the call within milliseconds of 1 s. Ticks count too: the search's node
budget (``max_nodes``) and the clock are the only two ways a call ends early, and with the
default limits every state the loop meets is solved or proved unsolvable long before either
(the decision does not depend on the machine's speed; README "Time limits").

Pruning (``prune=True``, the default; each keeps an optimal path from every state):

- Self-loops (``apply(s) == s``) are skipped: they only add cost.
- **Same effect.** Applicable actions with the same effect masks (a push of o along each
  direction) lead to the same state: only the cheapest is generated (ties: the first).
- **Mandatory actions** M(s) (below): if one is applicable it is the only successor. Move
  its first occurrence in an optimal plan to the front: every precondition is negative and
  every effect deletes a fixed set of facts (plus adds no forbidden fact), so every later
  state holds a subset of the facts it held before: the plan stays valid, same cost and
  final state.
- **Irrelevant actions.** Backward relevance from the initial state with its ik facts
  dropped: the achievers of the goal are relevant, and so is every action deleting an
  initial fact in the precondition of a relevant action. From a state without ik facts the
  relevant actions alone form a plan no dearer, so irrelevant ones are not generated once
  the ik facts are gone (the first action may be any: it clears them).
- **Dead ends** (:meth:`Encoding.dead_end`): with no ik fact left the problem is monotone
  and applying everything applicable to a fixpoint decides solvability; the initial state
  is tested (with its ik facts dropped: a relaxation). Below it no state is tested: when no
  action deletes a fact an action adds (``removed``; :attr:`Encoding.commutative`), a plan
  from a state s without ik facts stays valid from every successor t of s (t holds a subset
  of s's facts plus facts no precondition forbids, and the plan's deletes and adds are
  fixed masks), and a successor of the initial state holds a subset of its facts without
  the ik ones plus such facts: every state the search generates is solvable. Outside such
  domains every new state is tested and dead ends are dropped.
- **Strong stubborn sets** (:meth:`Encoding.stubborn_successors`, commutative domains, no
  ik fact left). No action adds a fact another forbids or deletes a fact another adds or
  requires, so every two actions commute and none disables another: a set T of actions is
  strong stubborn when it holds a disjunctive action landmark (a member of M, or the
  achievers of a goal object left) and, for each of its actions not applicable, all
  relevant deleters of one fact of s that action forbids (its necessary enabling set).
  Expanding only the applicable actions of T keeps an optimal plan: a plan from s of
  relevant actions holds an action of T (the landmark); the first one, a, is applicable in
  s (were it not, T would hold every relevant deleter of a fact of s that a forbids, and
  the plan would run one of them before a), and a commutes with the actions before it, so
  it moves to the front at the same cost (Alkhazraji, Wehrle,
  Mattmueller and Helmert 2012; Wehrle and Helmert 2014). Duplicate detection and
  reopening stay sound: the pruning depends on the state only. The landmark whose set has
  the fewest applicable actions wins (ties: the first; stop at one).

Mandatory actions and the heuristic ``blocking`` (default)
---------------------------------------------------------
M(s) (ik facts ignored: a relaxation): the sole achiever of ``removed(o)`` for each goal
object o not removed, closed under "the sole deleter of a fact of s that a member of M
forbids" (the fact must go before that member runs, and no fact is ever added back). For
the thesis's kinds M is the grasps of the goal objects and of everything standing on them.
Every plan contains all of M, so cost(M) is a lower bound. Every plan also contains, outside
M, an action deleting each fact f of s forbidden by a member A of M when no member of M
deletes f (type 1), and for a 2-cycle (f forbidden by A deleted in M only by B, g forbidden
by B deleted in M only by A) an action outside M deleting f or g (type 2). Group the actions
outside M by the object they act on; each such requirement is a hyperedge over groups, and
the plan's extra actions hit every hyperedge: h = cost(M) + the minimum weight hitting set,
a group weighing its cheapest action outside M, is **admissible**. For the thesis's kinds
the hyperedges are the pairs of Sec. "conflict edges" of the thesis domain (a blocker of a
grasp and the grasped object) and the weights min push cost (object in M's objects) or 1,
and the hitting set is the exact minimum weight vertex cover (branch on a maximum-degree
vertex: it or all its neighbours), memoised per call.

Heuristic ``grasps``: the goal objects not removed times the cheapest achiever (admissible
when each action removes at most one object, else 0). ``zero``: uniform-cost search.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from tcf.planning.pddl import to_pddl
from tcf.planning.state import validate_state
from tcf.registry import BuildContext
from tcf.symbolic import PlanResult, SymbolicState
from tcf_native_planner.config import NativeConfig

PLANNER_NAME = "native"
_SKELETONS: dict[tuple, tuple] = {}  # (domain, objects, usable actions) -> Encoding._skeleton


_CHUNK = 8192  # atoms entered into the bit index between two clock reads
_BIG = 4096  # bits: above, iterate via the binary string (each ``mask ^= low`` copies the whole int)


def _bits(mask: int) -> list[int]:
    """The indices of the set bits of ``mask``, lowest first.

    Sparse masks (the usual case: a precondition met by a state) peel the lowest bit off;
    dense large ones are read from the binary string (each ``mask ^= low`` copies the int).
    """
    if mask.bit_length() > _BIG and mask.bit_count() > 64:
        text = bin(mask)[:1:-1]  # lowest bit first, without the "0b"
        out = []
        i = text.find("1")
        while i >= 0:
            out.append(i)
            i = text.find("1", i + 1)
        return out
    out = []
    while mask:
        low = mask & -mask
        out.append(low.bit_length() - 1)
        mask ^= low
    return out


class _OutOfTime(Exception):
    """Raised by :meth:`_Clock.tick` past the deadline; :meth:`NativePlanner.plan` makes it a ``timeout``."""


class _Clock:
    """The planner call's deadline, read at every :meth:`tick` (``time.perf_counter`` s).

    A tick costs about 0.1 microsecond; the steps between two ticks cost microseconds to
    milliseconds, so the deadline is read at a wall-clock granularity of at most a few ms.
    ``deadline=inf`` never expires (the encoding built outside a timed call).
    """

    __slots__ = ("deadline",)

    def __init__(self, deadline: float = float("inf")) -> None:
        self.deadline = deadline

    def tick(self) -> None:
        """Raise :class:`_OutOfTime` when the deadline has passed."""
        if time.perf_counter() > self.deadline:
            raise _OutOfTime


_NO_CLOCK = _Clock()


@dataclass(frozen=True)
class Action:
    """One ground action as masks over the state bits."""

    text: str
    pre: int  # bits that must all be false
    keep: int  # AND mask of the effect (deletes)
    add: int  # OR mask of the effect
    cost: int
    obj: int  # the object acted on (its group in the heuristic)


class Encoding:
    """A problem in bitset form: the initial state, the ground actions, the goal and the heuristics."""

    def __init__(self, state: SymbolicState, clock: _Clock = _NO_CLOCK) -> None:
        """Encode ``state``; ``clock`` bounds the encoding and every later search step
        (:class:`_OutOfTime` past its deadline)."""
        validate_state(state)
        self.state = state
        self.clock = clock
        domain = state.planning_domain
        self.objects = list(state.objects)
        n = self.n = len(self.objects)
        self.index = {o: i for i, o in enumerate(self.objects)}
        self.full = (1 << n) - 1
        ground = domain.ground(self.objects, tick=clock.tick)  # the cached structure: costs below
        facts = state.facts
        usable = tuple(i for i, g in enumerate(ground) if not g.required or g.required <= facts)  # static facts
        key = (domain, tuple(self.objects), usable)
        skeleton = _SKELETONS.get(key)
        if skeleton is None:  # every call with these objects shares it (replanning, later iterations)
            skeleton = self._skeleton(domain, [ground[i] for i in usable])
            if len(_SKELETONS) > 64:
                _SKELETONS.clear()
            _SKELETONS[key] = skeleton
        (self.atoms, self.bit, self.ik_all, masks, self._effect_group, self.sole_achiever,
         achievers, self.single_removal, self.deleters, self.sole_deleter, self.commutative, self._sole_pre) = skeleton
        cost_of = state.cost_of
        costs = [int(g.cost) if g.schema.cost is not None else int(cost_of(g.schema.name, g.args))
                 for g in (ground[i] for i in usable)]
        self.actions = actions = [Action(t, pre, keep, add, c, o) for (t, pre, keep, add, o), c in zip(masks, costs)]
        self.min_achiever = [min((actions[i].cost for i in ach), default=0) for ach in achievers]
        by_group: list[list[int]] = [[] for _ in range(n)]
        for i, a in enumerate(actions):
            by_group[a.obj].append(i)
        self.group_actions = [sorted(g, key=lambda i: actions[i].cost) for g in by_group]
        self.initial = self.encode(state.facts)
        self.goal = sum(1 << self.index[o] for o in state.goal_objects)
        self._vc_memo: dict[tuple, int] = {}
        self._groups_memo: dict[int, int] = {}
        self.relevant = self._relevant_actions(self.initial & ~self.ik_all)
        self.relevant_actions = [a for a, r in zip(self.actions, self.relevant) if r]
        self.relevant_mask = sum(1 << i for i, r in enumerate(self.relevant) if r)
        self.rel_deleters: dict[int, int] = {}  # fact bit -> its relevant deleters (filled on demand)
        # landmarks of the stubborn sets: the relevant achievers of each goal object's removal
        self.goal_achievers = [sum(1 << i for i in ach if self.relevant[i]) for ach in achievers]
        members: dict[int, list[int]] = {}
        for i, g in enumerate(self._effect_group):
            members.setdefault(g, []).append(i)
        # effect group -> its actions, cheapest first (ties: ground order)
        self.group_members = {g: sorted(ms, key=lambda i: actions[i].cost) for g, ms in members.items()}

    def _skeleton(self, domain, ground) -> tuple:  # type: ignore[no-untyped-def]
        """Everything that depends on the objects and the usable actions only (not on facts or costs)."""
        n, idx = self.n, self.index
        tick = self.clock.tick
        atoms: list[tuple[str, ...]] = [("removed", o) for o in self.objects]
        for pred in domain.predicates.values():
            if pred.name != "removed":
                atoms += domain.ground_atoms(pred, self.objects, tick=tick)
        self.atoms = atoms
        # 240k atoms at 200 objects: built in chunks, so the clock is read every few milliseconds
        self.bit = bit = {}
        for start in range(0, len(atoms), _CHUNK):
            tick()
            bit.update(zip(atoms[start:start + _CHUNK], range(start, start + _CHUNK)))
        unreachable = set(domain.unreachable_predicates)
        ik_all = self._mask(a for a in atoms if a[0] in unreachable)
        tick()
        everything = (1 << len(atoms)) - 1
        masks = []
        for g in ground:
            tick()
            keep = everything & ~(self._mask(g.deletes) | ik_all)
            masks.append((g.text, self._mask(g.forbidden), keep, self._mask(g.adds), idx[g.args[0]]))
        self.actions = actions = [Action(t, pre, keep, add, 1, o) for t, pre, keep, add, o in masks]
        effect_group = self._effect_groups()
        # achievers of removed(o); the sole one is mandatory while o is a goal object on the table
        achievers: list[list[int]] = [[] for _ in range(n)]
        for i, a in enumerate(actions):
            for o in _bits(a.add & self.full):
                achievers[o].append(i)
        sole_achiever = [ach[0] if len(ach) == 1 else -1 for ach in achievers]
        single_removal = all((a.add & self.full).bit_count() <= 1 for a in actions)
        deleters: dict[int, int] = {}  # fact bit -> mask of the actions deleting it (ik facts aside)
        for i, a in enumerate(actions):
            tick()
            for b in _bits(~a.keep & everything & ~ik_all):
                deleters[b] = deleters.get(b, 0) | (1 << i)
        sole_deleter = {b: m.bit_length() - 1 for b, m in deleters.items() if m & (m - 1) == 0}
        added = 0
        for a in actions:
            added |= a.add
        # No action deletes a fact an action adds (``removed``): with the monotone rules of
        # tcf.domain every two actions commute and none disables another (module docstring).
        commutative = all(not (added & ~a.keep) for a in actions)
        sole_bits = 0
        for b in sole_deleter:
            sole_bits |= 1 << b
        sole_pre = [a.pre & sole_bits for a in actions]  # the facts of each precondition one action deletes
        return (atoms, self.bit, ik_all, masks, effect_group, sole_achiever, achievers, single_removal,
                deleters, sole_deleter, commutative, sole_pre)

    def _mask(self, facts) -> int:  # type: ignore[no-untyped-def]
        """The state bits of ``facts`` (facts without a bit are left out)."""
        bits = [b for b in map(self.bit.get, facts) if b is not None]
        if len(bits) <= 8:
            m = 0
            for b in bits:
                m |= 1 << b
            return m
        # Many bits of a large state (200 objects: ~240k atoms): ``m |= 1 << b`` copies the whole
        # int every time (seconds per encoding); a byte buffer is set in place and converted once.
        buf = bytearray((max(bits) >> 3) + 1)
        for b in bits:
            buf[b >> 3] |= 1 << (b & 7)
        return int.from_bytes(buf, "little")

    def _effect_groups(self) -> list[int]:
        """An id per action; actions with the same effect masks share it."""
        ids: dict[tuple[int, int], int] = {}
        return [ids.setdefault((a.keep, a.add), len(ids)) for a in self.actions]

    def _relevant_actions(self, s: int) -> list[bool]:
        """Backward relevance from ``s``: the achievers of the goal objects left, and every action
        that deletes a fact of ``s`` in the precondition of a relevant action (fixpoint)."""
        relevant = [bool(a.add & self.goal & ~s) for a in self.actions]
        facts = 0
        for a, r in zip(self.actions, relevant):
            if r:
                facts |= a.pre & s
        changed = True
        while changed:
            changed = False
            self.clock.tick()
            for i, a in enumerate(self.actions):
                if not relevant[i] and ~a.keep & facts:
                    relevant[i], changed = True, True
                    facts |= a.pre & s
        return relevant

    # facts <-> bits ------------------------------------------------------------------
    def fact_bit(self, fact: tuple[str, ...]) -> int:
        """The bit index of ``fact`` (validated facts only)."""
        return self.bit[tuple(fact)]

    def facts(self, s: int) -> frozenset[tuple[str, ...]]:
        """The facts of bit state ``s`` (the inverse of the encoding; for tests and traces)."""
        return frozenset(self.atoms[b] for b in _bits(s))

    def encode(self, facts: set[tuple[str, ...]] | frozenset[tuple[str, ...]]) -> int:
        """The bit state of a fact set over this problem's objects."""
        s = 0
        for fact in facts:
            s |= 1 << self.fact_bit(fact)
        return s

    def is_goal(self, s: int) -> bool:
        """Every goal object removed."""
        return s & self.goal == self.goal

    def successors(self, s: int, prune: bool = True) -> list[tuple[int, int]]:
        """(action index, next state) of the actions A* expands from ``s`` (module docstring).

        Without ``prune``: every applicable action except self-loops. With it: only the
        first applicable mandatory action, when there is one; else the cheapest applicable
        action of each effect, and, once no ik fact is left, no irrelevant action.
        """
        if not prune:
            out: list[tuple[int, int]] = []
            for i, a in enumerate(self.actions):
                if not s & a.pre:
                    t = (s & a.keep) | a.add
                    if t != s:  # a self-loop only adds cost
                        out.append((i, t))
            return out
        forced = self.forced_grasp(s)
        if forced is not None:
            return [forced]
        return self.unforced_successors(s)

    def mandatory(self, s: int) -> int:
        """M(s) as a mask over action indices (module docstring; ik facts ignored)."""
        sole_pre, sole = self._sole_pre, self.sole_deleter
        m = 0
        todo = []
        for o in _bits(self.goal & ~s & self.full):
            i = self.sole_achiever[o]
            if i >= 0 and not m >> i & 1:
                m |= 1 << i
                todo.append(i)
        tick = self.clock.tick
        while todo:
            tick()
            i = todo.pop()
            pre = sole_pre[i] & s  # ik facts have no sole deleter
            if not pre:
                continue
            for b in _bits(pre):
                j = sole.get(b, -1)
                if j >= 0 and j != i and not m >> j & 1:
                    m |= 1 << j
                    todo.append(j)
        return m

    def forced_grasp(self, s: int, m: int | None = None) -> tuple[int, int] | None:
        """(action index, next state) of the first applicable mandatory action, if any
        (``m``: M(s) when the caller has it)."""
        for i in _bits(self.mandatory(s) if m is None else m):
            a = self.actions[i]
            if not s & a.pre:
                t = (s & a.keep) | a.add
                if t != s:
                    return (i, t)
        return None

    def settle(self, s: int) -> tuple[int, list[int], int, int]:
        """Apply forced actions until none is left: (state, their indices, their cost, M(state)).

        A state with a forced action has that one successor (module docstring), so A* would
        expand the chain one state at a time; the search takes it as one step instead (same
        plan, same cost, the heuristic evaluated at its end only).
        """
        actions = self.actions
        done: list[int] = []
        cost = 0
        while True:
            m = self.mandatory(s)
            step = self.forced_grasp(s, m)
            if step is None:
                return s, done, cost, m
            i, s = step
            done.append(i)
            cost += actions[i].cost

    def stubborn_successors(self, s: int, m: int) -> list[tuple[int, int]] | None:
        """The successors of a strong stubborn set of ``s`` (no ik facts, no forced action; ``m`` = M(s)).

        Every two actions commute and none disables another (:attr:`commutative`), so a set
        T holding a disjunctive action landmark and, for each action of T not applicable, all
        the (relevant) deleters of one fact of ``s`` it forbids, is strong stubborn: expanding
        only the applicable actions of T keeps an optimal plan (Alkhazraji et al. 2012, Wehrle
        and Helmert 2014: the first action of T in any plan is applicable and moves to the front).
        The landmarks tried are the members of M and the relevant achievers of each goal
        object left; the set with the fewest successors wins (ties: the first). The facts
        chosen are those with the fewest deleters not yet in T. None: no landmark found.
        """
        actions, tick = self.actions, self.clock.tick
        rel_deleters = self.rel_deleters
        landmarks = [1 << i for i in _bits(m)]
        for o in _bits(self.goal & ~s & self.full):
            if self.sole_achiever[o] < 0:
                landmarks.append(self.goal_achievers[o])
        blocked: dict[int, list[int]] = {}  # action -> the bits of s it is blocked by (this call)
        best: int | None = None
        best_count = 0
        for start in landmarks:
            tick()
            t = start
            todo = _bits(start)
            applicable = 0
            while todo:
                i = todo.pop()
                facts = blocked.get(i)
                if facts is None:
                    tick()
                    facts = blocked[i] = _bits(actions[i].pre & s)
                if not facts:
                    applicable |= 1 << i
                    continue
                new = -1
                for b in facts:
                    d = rel_deleters.get(b)
                    if d is None:
                        d = rel_deleters[b] = self.deleters.get(b, 0) & self.relevant_mask
                    d &= ~t
                    if new < 0 or d.bit_count() < new.bit_count():
                        new = d
                        if not d:
                            break
                if new > 0:
                    t |= new
                    todo += _bits(new)
            count = applicable.bit_count()
            if count and (best is None or count < best_count):
                best, best_count = applicable, count
                if count == 1:
                    break
        if best is None:
            return None
        groups, members = self._effect_group, self.group_members
        seen: set[int] = set()
        out: list[tuple[int, int]] = []
        for i in _bits(best):
            g = groups[i]
            if g in seen:
                continue
            seen.add(g)
            j = next(j for j in members[g] if not s & actions[j].pre)  # the cheapest applicable, i at worst
            a = actions[j]
            nxt = (s & a.keep) | a.add
            if nxt != s:
                out.append((j, nxt))
        return out

    def unforced_successors(self, s: int) -> list[tuple[int, int]]:
        """The pruned successors of a state without a forced action (see :meth:`successors`)."""
        best: dict[int, int] = {}  # effect group -> cheapest applicable action
        actions, groups = self.actions, self._effect_group
        post_root = not s & self.ik_all
        relevant = self.relevant
        order: list[int] = []
        for i, a in enumerate(actions):
            if (relevant[i] or not post_root) and not s & a.pre:
                g = groups[i]
                j = best.get(g)
                if j is None:
                    best[g] = i
                    order.append(g)
                elif a.cost < actions[j].cost:
                    best[g] = i
        out: list[tuple[int, int]] = []
        for g in order:
            i = best[g]
            a = actions[i]
            t = (s & a.keep) | a.add
            if t != s:
                out.append((i, t))
        return out

    def dead_end(self, s: int) -> bool:
        """True when no plan exists from ``s`` (sound, and exact once the ik facts are gone).

        Without ik facts every precondition is negative and no action adds a precondition
        fact, so an applicable action stays applicable: applying everything applicable to a
        fixpoint removes every object any plan can remove. Dropping the ik facts first
        relaxes the problem, so the test stays sound in the initial state.
        """
        s &= ~self.ik_all
        goal = self.goal
        pending = self.relevant_actions  # a plan exists iff a relevant one does
        while s & goal != goal:
            self.clock.tick()
            waiting = [a for a in pending if s & a.pre]
            if len(waiting) == len(pending):
                return True
            for a in pending:
                if not s & a.pre:  # applied once for all: a second time deletes nothing new
                    s = (s & a.keep) | a.add
            pending = waiting
        return False

    # heuristics ----------------------------------------------------------------------
    def h_zero(self, s: int, m: int | None = None) -> int:
        """Uniform-cost search."""
        return 0

    def h_grasps(self, s: int, m: int | None = None) -> int:
        """The cheapest achiever of each goal object still on the table (0 if an action removes two)."""
        if not self.single_removal:
            return 0
        return sum(self.min_achiever[o] for o in _bits(self.goal & ~s & self.full))

    def h_blocking(self, s: int, m: int | None = None) -> int:
        """cost(M) + the minimum weight hitting set of the conflict hyperedges (module docstring;
        ``m``: M(s) when the caller has it)."""
        actions = self.actions
        if m is None:
            m = self.mandatory(s)
        base = sum(actions[i].cost for i in _bits(m))
        plain = s & ~self.ik_all
        deleters = self.deleters
        edges: set[int] = set()
        tick = self.clock.tick
        groups = self._groups
        for a_i in _bits(m):
            tick()
            for b in _bits(actions[a_i].pre & plain):
                dm = deleters.get(b, 0)
                inside = dm & m
                if not inside:
                    e = groups(dm)
                elif inside & (inside - 1) == 0:  # deleted in M only by B: a 2-cycle needs an extra action
                    b_i = inside.bit_length() - 1
                    if b_i == a_i:
                        continue
                    e = 0
                    for c in _bits(actions[b_i].pre & plain):
                        dc = deleters.get(c, 0)
                        if dc & m == 1 << a_i:
                            e = groups((dm | dc) & ~m)
                            break
                    if not e:
                        continue
                else:
                    continue
                if e:
                    edges.add(e)
        if not edges:
            return base
        verts = 0
        for e in edges:
            verts |= e
        w = {}
        for v in _bits(verts):
            w[v] = next((actions[i].cost for i in self.group_actions[v] if not m >> i & 1), 0)
        return base + self._hitting_set(edges, w)

    def _groups(self, mask: int) -> int:
        """The groups (objects acted on) of the actions in ``mask``, as an object mask (memoised)."""
        out = self._groups_memo.get(mask)
        if out is None:
            out = 0
            actions = self.actions
            for i in _bits(mask):
                out |= 1 << actions[i].obj
            if len(self._groups_memo) > 200_000:
                self._groups_memo.clear()
            self._groups_memo[mask] = out
        return out

    def _hitting_set(self, edges: set[int], w: dict[int, int]) -> int:
        """The minimum weight of a set of groups meeting every hyperedge (group masks; ``w``: weights).

        A one-group edge takes its group; the rest splits into connected components, each
        solved exactly once per (edges, weights) for the whole call (memoised: a successor
        changes the components near its action only): a vertex cover when every edge is a
        pair, else a hitting set.
        """
        tick = self.clock.tick
        total = 0
        forced = 0
        for e in edges:
            if not e & (e - 1):
                forced |= e
        if forced:
            total = sum(w[v] for v in _bits(forced))
            edges = {e for e in edges if not e & forced}
        comps: list[tuple[int, list[int]]] = []  # (vertices, edges)
        for e in edges:
            verts, es = e, [e]
            rest = []
            for cv, ce in comps:
                if cv & e:
                    verts |= cv
                    es += ce
                else:
                    rest.append((cv, ce))
            rest.append((verts, es))
            comps = rest
        memo = self._vc_memo
        for verts, es in comps:
            es.sort()
            vs = _bits(verts)
            key = (tuple(es), tuple(w[v] for v in vs))
            cover = memo.get(key)
            if cover is None:
                if len(es) == 1:
                    cover = min(w[v] for v in vs)
                elif all(e.bit_count() == 2 for e in es):
                    adj = {v: 0 for v in vs}
                    for e in es:
                        x, y = _bits(e)
                        adj[x] |= 1 << y
                        adj[y] |= 1 << x
                    cover = _min_weight_cover(adj, w, verts, {}, tick)
                else:
                    cover = _min_weight_hitting_set(tuple(es), w, {}, tick)
                if len(memo) > 500_000:
                    memo.clear()
                memo[key] = cover
            total += cover
        return total

    def heuristic(self, name: str) -> Callable[..., int]:
        """The heuristic function called ``name``."""
        return {"blocking": self.h_blocking, "grasps": self.h_grasps, "zero": self.h_zero}[name]


def _min_weight_hitting_set(edges: tuple[int, ...], w: dict[int, int], memo: dict[tuple[int, ...], int],
                            tick: Callable[[], None]) -> int:
    """Exact minimum weight set of groups meeting every hyperedge (group bit masks); ``tick`` at every branch."""
    if not edges:
        return 0
    if edges in memo:
        return memo[edges]
    tick()
    e = min(edges, key=lambda x: x.bit_count())
    best = None
    for v in _bits(e):
        rest = tuple(x for x in edges if not x >> v & 1)
        c = w[v] + _min_weight_hitting_set(rest, w, memo, tick)
        best = c if best is None else min(best, c)
    memo[edges] = best or 0
    return best or 0


def _min_weight_cover(adj: dict[int, int], w: dict[int, int], alive: int, memo: dict[int, int],
                      tick: Callable[[], None]) -> int:
    """Exact minimum weight vertex cover of the graph ``adj`` (vertex -> neighbour mask) induced on
    ``alive``; ``tick`` at every branch.

    Reductions before branching: an isolated vertex is dropped; a leaf whose neighbour weighs
    no more than it is covered by the neighbour (some minimum cover does so). Then branch on
    a vertex of maximum degree: it, or all its neighbours.
    """
    if alive in memo:
        return memo[alive]
    tick()
    key = alive
    cost = 0
    while True:
        best_v, best_deg = -1, 0
        reduced = False
        for v in _bits(alive):
            if not alive >> v & 1:
                continue
            nb = adj[v] & alive
            if not nb:
                alive &= ~(1 << v)
                continue
            if not nb & (nb - 1):
                u = nb.bit_length() - 1
                if w[u] <= w[v]:
                    cost += w[u]
                    alive &= ~((1 << u) | (1 << v))
                    reduced = True
                    continue
            deg = nb.bit_count()
            if deg > best_deg:
                best_v, best_deg = v, deg
        if not reduced:
            break
    if best_deg == 0:
        memo[key] = cost
        return cost
    rest = alive & ~(1 << best_v)
    nbrs = adj[best_v] & alive
    take_v = w[best_v] + _min_weight_cover(adj, w, rest, memo, tick)
    take_nbrs = sum(w[u] for u in _bits(nbrs)) + _min_weight_cover(adj, w, rest & ~nbrs, memo, tick)
    memo[key] = out = cost + min(take_v, take_nbrs)
    return out


@dataclass
class SearchResult:
    """The outcome of one A* run (costs and plan as action indices)."""

    status: str  # solved, unsolvable, node_limit, time_limit
    plan: list[int] | None
    cost: int | None
    expanded: int
    generated: int
    h0: int


def astar(enc: Encoding, heuristic: str, max_nodes: int, deadline: float | None = None,
          prune: bool = True) -> SearchResult:
    """A* from ``enc.initial``; ``deadline`` is a ``time.perf_counter()`` value (None: ``enc.clock``'s).

    With ``prune`` (module docstring, "Search"): every state is settled (:meth:`Encoding.settle`),
    the initial state is tested for a dead end, and the successors of a settled state are
    those of a strong stubborn set (:meth:`Encoding.stubborn_successors`; the initial state's
    and, outside commutative domains, every state's: :meth:`Encoding.unforced_successors`,
    dead ends dropped). Without it: plain A* over every applicable action but self-loops.
    Past the deadline (read at every expansion and inside the heuristic, :class:`_Clock`) the
    status is ``time_limit``.
    """
    if deadline is not None:
        enc.clock = _Clock(deadline)
    if not prune:
        return _astar_unpruned(enc, heuristic, max_nodes)
    tick = enc.clock.tick
    expanded = generated = 0
    h0 = -1
    try:
        h = enc.heuristic(heuristic)
        actions = enc.actions
        root = enc.initial
        h0 = h(root)
        if enc.dead_end(root):
            return SearchResult("unsolvable", None, None, 0, 0, h0)
        # A commutative domain keeps every successor of a solvable state solvable (module
        # docstring): only the initial state needs the dead-end test.
        check_dead = not enc.commutative
        start, prefix, g0, m0 = enc.settle(root)
        tie = itertools.count()
        h_start = h(start, m0)
        # entries: (f, -g, tie, g, state); best: state -> (g, h, M); parent: state -> (prev, actions)
        frontier = [(g0 + h_start, -g0, next(tie), g0, start)]
        best: dict[int, tuple[int, int, int]] = {start: (g0, h_start, m0)}
        parent: dict[int, tuple[int, list[int]]] = {}
        settled: dict[int, tuple[int, list[int], int, int]] = {}
        closed: set[int] = set()
        dead: set[int] = set()
        goal, ik_all = enc.goal, enc.ik_all
        pop, push = heapq.heappop, heapq.heappush
        while frontier:
            _, _, _, g, s = pop(frontier)
            if s in closed:
                continue
            if s & goal == goal:
                plan: list[int] = []
                while s != start:
                    s, steps = parent[s]
                    plan[:0] = steps
                return SearchResult("solved", prefix + plan, g, expanded, generated, h0)
            closed.add(s)
            expanded += 1
            if expanded > max_nodes:
                return SearchResult("node_limit", None, None, expanded - 1, generated, h0)
            tick()
            succ = None
            if enc.commutative and not s & ik_all:
                succ = enc.stubborn_successors(s, best[s][2])
            if succ is None:
                succ = enc.unforced_successors(s)
            for i, t in succ:
                if t in dead:
                    continue
                generated += 1
                chain = settled.get(t)
                if chain is None:
                    chain = settled[t] = enc.settle(t)
                e, steps, c, m = chain
                ng = g + actions[i].cost + c
                known = best.get(e)
                if known is None:
                    if check_dead and enc.dead_end(e):
                        dead.add(t)
                        continue
                    he = h(e, m)
                elif ng < known[0]:  # cheaper: (re)open it
                    he = known[1]
                    closed.discard(e)
                else:
                    continue
                best[e] = (ng, he, m)
                parent[e] = (s, [i, *steps])
                push(frontier, (ng + he, -ng, next(tie), ng, e))
        return SearchResult("unsolvable", None, None, expanded, generated, h0)
    except _OutOfTime:
        return SearchResult("time_limit", None, None, expanded, generated, h0)


def _astar_unpruned(enc: Encoding, heuristic: str, max_nodes: int) -> SearchResult:
    """Plain A* over every applicable action but self-loops (``prune=False``), clock ``enc.clock``."""
    tick = enc.clock.tick
    expanded = generated = 0
    h0 = -1
    try:
        h = enc.heuristic(heuristic)
        actions = enc.actions
        start = enc.initial
        h0 = h(start)
        tie = itertools.count()
        frontier = [(h0, 0, next(tie), 0, start)]
        best: dict[int, tuple[int, int]] = {start: (0, h0)}
        parent: dict[int, tuple[int, int]] = {}
        closed: set[int] = set()
        goal = enc.goal
        pop, push = heapq.heappop, heapq.heappush
        while frontier:
            _, _, _, g, s = pop(frontier)
            if s in closed:
                continue
            if s & goal == goal:
                plan = []
                while s != start:
                    s, i = parent[s]
                    plan.append(i)
                plan.reverse()
                return SearchResult("solved", plan, g, expanded, generated, h0)
            closed.add(s)
            expanded += 1
            if expanded > max_nodes:
                return SearchResult("node_limit", None, None, expanded - 1, generated, h0)
            tick()
            for i, t in enc.successors(s, False):
                generated += 1
                ng = g + actions[i].cost
                known = best.get(t)
                if known is None:
                    ht = h(t)
                elif ng < known[0]:  # cheaper: (re)open it
                    ht = known[1]
                    closed.discard(t)
                else:
                    continue
                best[t] = (ng, ht)
                parent[t] = (s, i)
                push(frontier, (ng + ht, -ng, next(tie), ng, t))
        return SearchResult("unsolvable", None, None, expanded, generated, h0)
    except _OutOfTime:
        return SearchResult("time_limit", None, None, expanded, generated, h0)


class NativePlanner:
    """A :class:`tcf.interfaces.planner.SymbolicPlanner` searching in-process (optimal)."""

    def __init__(self, cfg: NativeConfig) -> None:
        self.cfg = cfg

    def plan(self, state: SymbolicState, workdir: Path | None = None) -> PlanResult:
        """Plan from ``state``; ``workdir`` receives the equivalent ``domain.pddl``/``problem.pddl`` and a log."""
        t0 = time.perf_counter()
        clock = _Clock(t0 + self.cfg.time_limit)  # the limit covers grounding and masks too
        try:
            enc: Encoding | None = Encoding(state, clock)  # validates the state (StateError)
        except _OutOfTime:
            enc = None
        t_encode = time.perf_counter() - t0
        if enc is None:
            res = SearchResult("time_limit", None, None, 0, 0, -1)
        else:
            res = astar(enc, self.cfg.heuristic, self.cfg.max_nodes, prune=self.cfg.prune)
        t_search = time.perf_counter() - t0 - t_encode
        plan = None if res.plan is None or enc is None else [enc.actions[i].text for i in res.plan]
        summary = (
            f"native A* ({self.cfg.heuristic}): {res.status}, cost {res.cost}, h(init) {res.h0}, "
            f"{res.expanded} expanded, {res.generated} generated, {t_search:.4f} s search"
        )
        status, note = res.status, ""
        if res.status == "node_limit":
            status, note = "timeout", f"stopped after planner.max_nodes={self.cfg.max_nodes} expansions"
        elif res.status == "time_limit":
            status, note = "timeout", f"stopped at the {self.cfg.time_limit:g} s time limit (planner.time_limit)"
        elif res.status == "unsolvable":
            note = "no plan: the reachable state space was exhausted"
        output = "" if status == "solved" else f"{note}\n{summary}"
        t_planned = time.perf_counter()  # the time limit bounds the call up to here; the record's files follow
        if workdir is not None:  # the same problem as PDDL, for the run's record and other planners
            task = to_pddl(state)
            task.write(workdir)
            lines = [summary, *(plan or [])]
            (Path(workdir) / "planner.log").write_text("\n".join(lines) + "\n")
        total = time.perf_counter() - t0
        timings = {
            "encode": t_encode,
            "search": t_search,
            "write": total - (t_planned - t0),  # domain.pddl, problem.pddl, planner.log (after the limit)
            "total": total,
            "expanded": float(res.expanded),
            "generated": float(res.generated),
            "h_init": float(res.h0),  # counts, not seconds: the search's trace
        }
        cost = None if res.cost is None else float(res.cost)
        return PlanResult(plan, cost, status, PLANNER_NAME, total, output, timings)


def create(cfg: NativeConfig, ctx: BuildContext | None = None) -> NativePlanner:
    """Factory of ``planner/native`` (called by the registry)."""
    return NativePlanner(cfg)
