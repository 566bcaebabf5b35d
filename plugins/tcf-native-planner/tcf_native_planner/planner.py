"""The native planner: Listing 3.1 solved in-process by A* over bitset states.

Semantics
---------
Exactly those of :mod:`tcf.planning.semantics` (Listing 3.1 read literally; see
:mod:`tcf.planning.pddl`). Every precondition is negative and every effect, conditional
ones included, is "add removed(o)" or "delete facts" (``(when p (not p))`` equals
``(not p)``), so a ground action is three bit masks over the facts:

    applicable(s)  <=>  s & pre == 0
    apply(s)        =   (s & keep) | add

- ``grasp o`` (cost 1): pre = every ``on(x,o)``, ``block_grasp(x,o)``, ``ik_unfeasible_grasp(o)``;
  add ``removed(o)``; delete every ``on(o,x)``, ``block_grasp(o,x)``, ``block_push(o,x,e)``.
- ``push o d`` (cost push-cost(o,d)): pre = every ``block_push(x,o,d)``, ``on(x,o)``, ``on(o,x)``,
  ``ik_unfeasible_dir(o,d)``; delete every ``block_push`` and ``block_grasp`` with o in either place.
- Both delete every ``ik_unfeasible_*`` fact of every object (the IK answers are stale).

Actions on removed objects are allowed (the listing has no ``(not (removed ?o))``) and
are only pruned where provably useless (below), so an initial state with ``removed``
facts is planned literally. Goal: ``removed(o)`` for every goal object (sub-goals: only those).

Encoding
--------
A state is ONE Python int over ``n + 6 n^2 + 5 n`` bits: ``removed`` (bit o), ``on(x,o)``
(block ``ON + o n``, bit x: the objects standing on o), ``block_grasp(x,o)`` (block
``BG + o n``: the blockers of o's grasp), ``block_push(x,o,d)`` (block ``BP + (4 o + d) n``:
the blockers of pushing o along d), then ``ik_unfeasible_grasp(o)`` and
``ik_unfeasible_dir(o,d)``. Ints hash and compare fast, so the closed set is a dict keyed
by the state itself. No fact is ever added except ``removed``, so the ik bits are only
set in the initial state.

Search
------
A* with duplicate detection (best g per state, a popped state is closed: with a
consistent heuristic its g is optimal). Ties of f are broken by larger g, then by
insertion order; successors are generated in the fixed order grasp o0, push o0 dir1..dir4,
grasp o1, ...: the same state gives the same plan. ``max_nodes`` bounds expansions and
``time_limit`` the wall clock (checked every 256 expansions); both end in status ``timeout``.

Pruning (``prune=True``, the default; each rule depends on the state only, so it defines a
subgraph, and each keeps an optimal path from every state, so A* on it stays optimal):

- Self-loops (``apply(s) == s``) are skipped: they only add cost.
- **Forced grasp.** If an object o that every plan must grasp (o in F, below) is graspable
  in s, ``grasp o`` is the only successor. Take an optimal plan and move its first
  ``grasp o`` to the front: every precondition is negative and every effect deletes a
  fixed set of facts (plus ``removed(o)``, in no precondition), so every later state holds
  a subset of the facts it held before (the ik facts die with the first action either
  way): the plan stays valid, with the same cost and final state.
- **One push per object.** ``push o d`` has the same effect for every d: only the cheapest
  applicable direction is generated (ties: the lower direction).
- **Spent objects.** Once no ik fact is left, no action on a removed object that supports
  or blocks nothing is generated: such actions delete only facts about o itself, which are
  preconditions of actions on o only; dropping all of them from a plan keeps it valid and
  cheaper. (In the initial state they may still be wanted: any action clears ik facts.)
- **Irrelevant actions.** Backward relevance from the initial state with its ik facts
  dropped: the grasps of the goal objects are relevant, and so is every action deleting an
  initial fact in the precondition of a relevant action. In a plan from any state without
  ik facts (whose facts are a subset of the initial ones), each precondition fact of a
  relevant action is deleted before it by a relevant action, so the relevant actions
  alone, in the same order, form a valid plan no dearer: irrelevant actions are not
  generated once the ik facts are gone (the first action may be any: it clears them).
  All these rules drop or reorder actions of a plan, so they combine: from every state
  some optimal plan starts with a generated action.
- **Dead ends** (:meth:`Encoding.dead_end`) get h = infinity: with no ik fact left the
  problem is monotone (no action adds a precondition fact, so applicable actions stay
  applicable) and applying everything applicable to a fixpoint decides solvability exactly.

Heuristic ``blocking`` (default) and its proof
----------------------------------------------
Let G' be the goal objects not removed in s, and F the objects that must be grasped from s:
G' plus every object with an ``on``-chain ``x on ... on g``, g in G' (``on(x,o)`` is deleted
only by ``grasp x``, and must be false when o is grasped). For a plan pi from s let t(o)
be the time of o's first grasp (o in F). Define the undirected "conflict" edges E(s):

1. ``block_grasp(x,o)``, o in F, x not in F. Before t(o) the fact must go; only
   ``grasp x``, ``push x .``, ``push o .`` delete it: pi acts on x, or pushes o.
2. ``block_grasp(x,o)`` and (``block_grasp(o,x)`` or ``on(o,x)``), x, o in F. Without a
   push of x or o, the first fact forces t(x) < t(o) and the second t(o) < t(x): pi pushes x or o.

So the objects V_pi that pi pushes, or acts on at all when outside F, cover E(s). The
actions "first grasp of each o in F" (cost 1 each) and "one extra action per v in V_pi"
(a push if v in F, cost >= minpush(v); any action if v not in F, cost >= 1) are pairwise
distinct, hence ``cost(pi) >= |F| + WVC(s)`` where WVC is the minimum weight vertex cover
of E(s) with w(v) = min_d push-cost(v,d) for v in F and 1 otherwise. h = |F| + WVC is
**admissible** (ik facts are ignored: a relaxation, the argument uses only deletions and
the on / block_grasp preconditions of grasp).

**Consistent**: for every applicable a with s' = a(s), h(s) <= c(a) + h(s').

- ``grasp x``, x in F (cost 1). Applicable, so nothing stands on x and nothing blocks its
  grasp: x is a top of its on-chains and F(s') = F(s) - {x} (|F| drops by exactly 1). x
  has no conflict edge in s (type 1 would need ``block_grasp(.,x)``; type 2 too, or
  ``on(.,x)``), every other edge of s is still there in s' with the same weights (F only
  lost x), so a cover of E(s') minus x covers E(s): WVC(s) <= WVC(s').
- any other action, on object y (a push, or the grasp of y not in F, cost >= w(y)):
  F is unchanged (push changes no ``on``/``removed``; y not in F lies on no chain to G'),
  and every fact it deletes mentions y, so each edge of E(s) missing from E(s') touches y:
  a cover C' of E(s') plus y covers E(s): WVC(s) <= WVC(s') + w(y) <= WVC(s') + c(a).

Heuristic ``grasps``: |G'| (each goal object needs its own grasp, and an action removes at
most one object, cost >= 1: admissible and consistent). ``zero``: uniform-cost search.
The vertex cover is solved exactly (branch on a maximum-degree vertex: it or all its
neighbours), memoised per call on the (edges, weights) pair; the graphs are small.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

from tcf.planning.pddl import GRASP_COST, to_pddl
from tcf.planning.state import DIRECTIONS, push_cost, validate_state
from tcf.registry import BuildContext
from tcf.symbolic import PlanResult, SymbolicState
from tcf_native_planner.config import NativeConfig

PLANNER_NAME = "native"
_ND = len(DIRECTIONS)
_TIME_CHECK_EVERY = 256  # expansions between two clock reads


def _bits(mask: int) -> Iterator[int]:
    """The indices of the set bits of ``mask``, lowest first."""
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


@dataclass(frozen=True)
class Action:
    """One ground action as masks over the state bits."""

    text: str
    pre: int  # bits that must all be false
    keep: int  # AND mask of the effect (deletes)
    add: int  # OR mask of the effect
    cost: int
    obj: int


class Encoding:
    """A problem in bitset form: the initial state, the ground actions, the goal and the heuristics."""

    def __init__(self, state: SymbolicState) -> None:
        validate_state(state)
        self.state = state
        self.objects = list(state.objects)
        n = self.n = len(self.objects)
        idx = {o: i for i, o in enumerate(self.objects)}
        self.index = idx
        self.full = (1 << n) - 1
        self.REM = 0
        self.ON = n
        self.BG = self.ON + n * n
        self.BP = self.BG + n * n
        self.IKG = self.BP + _ND * n * n
        self.IKD = self.IKG + n
        self.nbits = self.IKD + _ND * n
        ik_all = ((1 << (n + _ND * n)) - 1) << self.IKG
        everything = (1 << self.nbits) - 1

        s = 0
        for fact in state.facts:
            s |= 1 << self.fact_bit(fact)
        self.initial = s
        self.goal = sum(1 << idx[o] for o in state.goal_objects)

        blk = self.full  # one n-bit block
        actions: list[Action] = []
        for o in range(n):
            name = self.objects[o]
            on_above = blk << (self.ON + o * n)  # on(x, o) for all x
            on_below = sum(1 << (self.ON + x * n + o) for x in range(n))  # on(o, x) for all x
            bg_of = blk << (self.BG + o * n)  # block_grasp(x, o)
            bg_by = sum(1 << (self.BG + x * n + o) for x in range(n))  # block_grasp(o, x)
            bp_of = ((1 << (_ND * n)) - 1) << (self.BP + _ND * o * n)  # block_push(x, o, e)
            bp_by = sum(1 << (self.BP + (_ND * x + e) * n + o) for x in range(n) for e in range(_ND))
            pre = on_above | bg_of | (1 << (self.IKG + o))
            keep = everything & ~(on_below | bg_by | bp_by | ik_all)
            actions.append(Action(f"(grasp {name})", pre, keep, 1 << (self.REM + o), GRASP_COST, o))
            for d, dname in enumerate(DIRECTIONS):
                bp_dir = blk << (self.BP + (_ND * o + d) * n)
                pre = bp_dir | on_above | on_below | (1 << (self.IKD + _ND * o + d))
                keep = everything & ~(bp_of | bp_by | bg_of | bg_by | ik_all)
                cost = push_cost(state, name, dname)
                actions.append(Action(f"(push {name} {dname})", pre, keep, 0, cost, o))
        self.actions = actions
        self.ik_all = ik_all
        self.grasp_index = [5 * o for o in range(n)]  # actions are grasp o, push o dir1..dir4 per object
        self.push_indices = [list(range(5 * o + 1, 5 * o + 5)) for o in range(n)]
        # Facts with o as the first argument (o stands on / blocks another object).
        self.out_facts = [~actions[5 * o].keep & everything & ~ik_all for o in range(n)]
        # The cheapest push of each object: the weight of covering it while it must be grasped.
        self.min_push = [min(push_cost(state, self.objects[o], d) for d in DIRECTIONS) for o in range(n)]
        self._vc_memo: dict[tuple[int, int], int] = {}
        self.relevant = self._relevant_actions(self.initial & ~ik_all)
        self.relevant_actions = [a for a, r in zip(actions, self.relevant) if r]

    def _relevant_actions(self, s: int) -> list[bool]:
        """Backward relevance from ``s``: the grasps of the goal objects left, and every action
        that deletes a fact of ``s`` in the precondition of a relevant action (fixpoint)."""
        relevant = [bool(a.add & self.goal & ~s) for a in self.actions]
        facts = 0
        for a, r in zip(self.actions, relevant):
            if r:
                facts |= a.pre & s
        changed = True
        while changed:
            changed = False
            for i, a in enumerate(self.actions):
                if not relevant[i] and ~a.keep & facts:
                    relevant[i], changed = True, True
                    facts |= a.pre & s
        return relevant

    # facts <-> bits ------------------------------------------------------------------
    def fact_bit(self, fact: tuple[str, ...]) -> int:
        """The bit index of ``fact`` (validated facts only)."""
        n, idx, pred = self.n, self.index, fact[0]
        if pred == "removed":
            return self.REM + idx[fact[1]]
        if pred == "on":
            return self.ON + idx[fact[2]] * n + idx[fact[1]]
        if pred == "block_grasp":
            return self.BG + idx[fact[2]] * n + idx[fact[1]]
        if pred == "block_push":
            return self.BP + (_ND * idx[fact[2]] + DIRECTIONS.index(fact[3])) * n + idx[fact[1]]
        if pred == "ik_unfeasible_grasp":
            return self.IKG + idx[fact[1]]
        if pred == "ik_unfeasible_dir":
            return self.IKD + _ND * idx[fact[1]] + DIRECTIONS.index(fact[2])
        raise KeyError(pred)

    def facts(self, s: int) -> frozenset[tuple[str, ...]]:
        """The facts of bit state ``s`` (the inverse of the encoding; for tests and traces)."""
        n, objs, out = self.n, self.objects, set()
        for b in _bits(s):
            if b < self.ON:
                out.add(("removed", objs[b]))
            elif b < self.BG:
                o, x = divmod(b - self.ON, n)
                out.add(("on", objs[x], objs[o]))
            elif b < self.BP:
                o, x = divmod(b - self.BG, n)
                out.add(("block_grasp", objs[x], objs[o]))
            elif b < self.IKG:
                od, x = divmod(b - self.BP, n)
                o, d = divmod(od, _ND)
                out.add(("block_push", objs[x], objs[o], DIRECTIONS[d]))
            elif b < self.IKD:
                out.add(("ik_unfeasible_grasp", objs[b - self.IKG]))
            else:
                o, d = divmod(b - self.IKD, _ND)
                out.add(("ik_unfeasible_dir", objs[o], DIRECTIONS[d]))
        return frozenset(out)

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
        first applicable grasp of an object every plan must grasp, when there is one;
        else one push per object (its cheapest applicable direction: every direction has
        the same effect), and, once no ik fact is left, no irrelevant action and no action
        on a removed object that blocks nothing.
        """
        out: list[tuple[int, int]] = []
        actions = self.actions
        if not prune:
            for i, a in enumerate(actions):
                if not s & a.pre:
                    t = (s & a.keep) | a.add
                    if t != s:  # a self-loop only adds cost
                        out.append((i, t))
            return out
        forced = self.forced_grasp(s)
        if forced is not None:
            return [forced]
        return self.unforced_successors(s)

    def forced_grasp(self, s: int) -> tuple[int, int] | None:
        """(action index, next state) of the first applicable grasp of an object in F, if any."""
        f, _ = self.must_grasp(s)
        for o in _bits(f):
            i = self.grasp_index[o]
            a = self.actions[i]
            if not s & a.pre:
                t = (s & a.keep) | a.add
                if t != s:
                    return (i, t)
        return None

    def unforced_successors(self, s: int) -> list[tuple[int, int]]:
        """The pruned successors of a state without a forced grasp (see :meth:`successors`)."""
        out: list[tuple[int, int]] = []
        actions = self.actions
        post_root = not s & self.ik_all
        relevant = self.relevant
        for o in range(self.n):
            if post_root and (s >> o) & 1 and not s & self.out_facts[o]:
                continue  # removed and blocks nothing: acting on it only adds cost
            i = self.grasp_index[o]
            a = actions[i]
            if (relevant[i] or not post_root) and not s & a.pre:
                t = (s & a.keep) | a.add
                if t != s:
                    out.append((i, t))
            best_i = -1
            for j in self.push_indices[o]:
                a = actions[j]
                if (relevant[j] or not post_root) and not s & a.pre and (best_i < 0 or a.cost < actions[best_i].cost):
                    best_i = j
            if best_i >= 0:
                a = actions[best_i]
                t = (s & a.keep) | a.add
                if t != s:
                    out.append((best_i, t))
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
            waiting = [a for a in pending if s & a.pre]
            if len(waiting) == len(pending):
                return True
            for a in pending:
                if not s & a.pre:  # applied once for all: a second time deletes nothing new
                    s = (s & a.keep) | a.add
            pending = waiting
        return False

    # heuristics ----------------------------------------------------------------------
    def h_zero(self, s: int) -> int:
        """Uniform-cost search."""
        return 0

    def h_grasps(self, s: int) -> int:
        """One grasp per goal object still on the table."""
        return (self.goal & ~s).bit_count()

    def must_grasp(self, s: int) -> tuple[int, list[int]]:
        """F (the objects every plan from ``s`` grasps) as a mask, and the ``on`` blocks of ``s``."""
        n, full = self.n, self.full
        on_block = s >> self.ON
        on_above = [(on_block >> (o * n)) & full for o in range(n)]
        f = self.goal & ~s  # G': s's low n bits are the removed mask
        todo = f
        while todo:  # close under "stands on an object of F"
            low = todo & -todo
            todo ^= low
            new = on_above[low.bit_length() - 1] & ~f
            f |= new
            todo |= new
        return f, on_above

    def h_blocking(self, s: int) -> int:
        """|F| + the minimum weight vertex cover of the conflict edges (module docstring)."""
        n, full = self.n, self.full
        f, on_above = self.must_grasp(s)
        bg_block = s >> self.BG
        adj = [0] * n
        edges = 0
        for o in _bits(f):
            blockers = (bg_block >> (o * n)) & full
            if not blockers:
                continue
            ob = 1 << o
            for x in _bits(blockers):
                xb = 1 << x
                if xb & f:
                    # type 2: o also blocks x's grasp, or o stands on x
                    if not (((bg_block >> (x * n)) & ob) or (on_above[x] & ob)):
                        continue
                adj[o] |= xb
                adj[x] |= ob
                edges |= 1 << (min(o, x) * n + max(o, x))
        if not edges:
            return f.bit_count()
        verts = 0
        for v in range(n):
            if adj[v]:
                verts |= 1 << v
        key = (edges, f & verts)
        cover = self._vc_memo.get(key)
        if cover is None:
            w = [self.min_push[v] if (f >> v) & 1 else 1 for v in range(n)]
            cover = _min_weight_cover(adj, w, verts, {})
            if len(self._vc_memo) > 500_000:
                self._vc_memo.clear()
            self._vc_memo[key] = cover
        return f.bit_count() + cover

    def heuristic(self, name: str) -> Callable[[int], int]:
        """The heuristic function called ``name``."""
        return {"blocking": self.h_blocking, "grasps": self.h_grasps, "zero": self.h_zero}[name]


def _min_weight_cover(adj: list[int], w: list[int], alive: int, memo: dict[int, int]) -> int:
    """Exact minimum weight vertex cover of the graph ``adj`` induced on ``alive``."""
    if alive in memo:
        return memo[alive]
    best_v, best_deg = -1, 0
    for v in _bits(alive):
        deg = (adj[v] & alive).bit_count()
        if deg > best_deg:
            best_v, best_deg = v, deg
    if best_deg == 0:
        return 0
    rest = alive & ~(1 << best_v)
    nbrs = adj[best_v] & alive
    take_v = w[best_v] + _min_weight_cover(adj, w, rest, memo)
    take_nbrs = sum(w[u] for u in _bits(nbrs)) + _min_weight_cover(adj, w, rest & ~nbrs, memo)
    memo[alive] = out = min(take_v, take_nbrs)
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


def astar(enc: Encoding, heuristic: str, max_nodes: int, deadline: float, prune: bool = True) -> SearchResult:
    """A* from ``enc.initial``; ``deadline`` is a ``time.perf_counter()`` value.

    With ``prune``, successors are :meth:`Encoding.successors` ``(prune=True)`` and new
    states that are dead ends (:meth:`Encoding.dead_end`) are dropped (h = infinity).
    """
    h = enc.heuristic(heuristic)
    actions = enc.actions
    start = enc.initial
    h0 = h(start)
    if prune and enc.dead_end(start):
        return SearchResult("unsolvable", None, None, 0, 0, h0)
    tie = itertools.count()
    # entries: (f, -g, tie, g, state); best: state -> (g, h); parent: state -> (prev, action)
    frontier = [(h0, 0, next(tie), 0, start)]
    best: dict[int, tuple[int, int]] = {start: (0, h0)}
    parent: dict[int, tuple[int, int]] = {}
    closed: set[int] = set()
    dead: set[int] = set()
    expanded = generated = 0
    goal = enc.goal
    successors, dead_end = enc.successors, enc.dead_end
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
        if expanded % _TIME_CHECK_EVERY == 0 and time.perf_counter() > deadline:
            return SearchResult("time_limit", None, None, expanded, generated, h0)
        forced_grasp = enc.forced_grasp(s) if prune else None
        # A forced grasp keeps an optimal plan (module docstring): its child is no dead end.
        forced = forced_grasp is not None
        if forced_grasp is not None:
            succ = [forced_grasp]
        else:
            succ = enc.unforced_successors(s) if prune else successors(s, False)
        for i, t in succ:
            if t in closed or t in dead:
                continue
            generated += 1
            ng = g + actions[i].cost
            known = best.get(t)
            if known is None:
                if prune and not forced and dead_end(t):
                    dead.add(t)
                    continue
                ht = h(t)
            elif ng < known[0]:
                ht = known[1]
            else:
                continue
            best[t] = (ng, ht)
            parent[t] = (s, i)
            push(frontier, (ng + ht, -ng, next(tie), ng, t))
    return SearchResult("unsolvable", None, None, expanded, generated, h0)


class NativePlanner:
    """A :class:`tcf.interfaces.planner.SymbolicPlanner` searching in-process (optimal)."""

    def __init__(self, cfg: NativeConfig) -> None:
        self.cfg = cfg

    def plan(self, state: SymbolicState, workdir: Path | None = None) -> PlanResult:
        """Plan from ``state``; ``workdir`` receives the equivalent ``domain.pddl``/``problem.pddl`` and a log."""
        t0 = time.perf_counter()
        deadline = t0 + self.cfg.time_limit
        enc = Encoding(state)  # validates the state (StateError)
        t_encode = time.perf_counter() - t0
        res = astar(enc, self.cfg.heuristic, self.cfg.max_nodes, deadline, self.cfg.prune)
        t_search = time.perf_counter() - t0 - t_encode
        plan = None if res.plan is None else [enc.actions[i].text for i in res.plan]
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
        if workdir is not None:  # the same problem as PDDL, for the run's record and other planners
            task = to_pddl(state)
            task.write(workdir)
            lines = [summary, *(plan or [])]
            (Path(workdir) / "planner.log").write_text("\n".join(lines) + "\n")
        total = time.perf_counter() - t0
        timings = {
            "encode": t_encode,
            "search": t_search,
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
