"""The search's pruning keeps an optimal plan: settled chains, strong stubborn sets, and no
dead end below a solvable initial state (tcf_native_planner.planner, "Pruning")."""

from __future__ import annotations

import pytest

from tcf.planning import semantics
from tcf.planning.random_states import random_state
from tcf_native_planner.config import NativeConfig
from tcf_native_planner.planner import Encoding, create

from test_native_heuristic import SAMPLES, as_state

pytestmark = pytest.mark.native


def optimal(enc: Encoding, s: int) -> int | None:
    return semantics.optimal_cost(as_state(enc, s))


def test_the_thesis_domain_is_commutative() -> None:
    enc = Encoding(random_state(5, 1))
    assert enc.commutative  # no action deletes a removed fact: stubborn sets and no dead-end tests below the root


def test_every_successor_of_a_solvable_state_is_solvable() -> None:
    checked = 0
    for enc, s in SAMPLES:
        if enc.dead_end(s):  # with ik facts: the relaxed test; successors have none left
            continue
        for _, t in enc.successors(s, prune=False):
            assert not enc.dead_end(t), enc.facts(t)
            assert optimal(enc, t) is not None
            checked += 1
    assert checked >= 300


def test_settle_applies_forced_actions_at_no_loss() -> None:
    chains = 0
    for enc, s in SAMPLES:
        best = optimal(enc, s)
        e, steps, cost, m = enc.settle(s)
        assert enc.forced_grasp(e) is None and m == enc.mandatory(e)
        assert cost == sum(enc.actions[i].cost for i in steps)
        t = s
        for i in steps:  # the chain is applicable step by step
            a = enc.actions[i]
            assert not t & a.pre
            t = (t & a.keep) | a.add
        assert t == e
        if best is not None:
            assert cost + optimal(enc, e) == best
        chains += bool(steps)
    assert chains >= 20


def test_stubborn_successors_keep_an_optimal_plan() -> None:
    pruned = checked = 0
    for enc, s in SAMPLES:
        e, _, _, m = enc.settle(s)
        if e & enc.ik_all or enc.is_goal(e):
            continue
        best = optimal(enc, e)
        if best is None:
            continue
        succ = enc.stubborn_successors(e, m)
        assert succ, enc.facts(e)
        every = {t for _, t in enc.unforced_successors(e)}
        assert {t for _, t in succ} <= every
        assert min(enc.actions[i].cost + optimal(enc, t) for i, t in succ) == best
        pruned += len(succ) < len(every)
        checked += 1
    assert checked >= 20 and pruned >= 5


@pytest.mark.parametrize("objects, seed, goal_fraction, nodes", [(28, 38_010, 1.0, 200), (40, 50_009, 1.0, 200), (24, 34_000, 0.5, 200)])
def test_large_states_solved_in_few_expansions(objects: int, seed: int, goal_fraction: float, nodes: int) -> None:
    # Node counts, not seconds: the same on every machine (the 28-object state took over 60 000 before issue 20).
    state = random_state(objects, seed, goal_fraction=goal_fraction)
    result = create(NativeConfig(max_nodes=nodes)).plan(state)
    assert result.status == "solved", result.output
    assert semantics.validate_plan(state, result.plan) == result.cost >= result.timings["h_init"]


def test_optimal_with_two_achievers_per_removal() -> None:
    # grasp and grasp_turned both remove an object: no sole achiever, the stubborn sets start
    # from the achievers of a goal object left (a disjunctive landmark).
    import random

    from tcf.actions.kinds import build_kinds

    domain = build_kinds(["grasp", "push", "grasp_turned"]).domain
    rng = random.Random(3)
    planner = create(NativeConfig())
    solved = multi = 0
    for i in range(60):
        base = random_state(3 + i % 5, 60_000 + i, clutter=(1.0, 1.5, 2.0)[i % 3], p_on=0.2, p_ik=(0.0, 0.15)[i % 2],
                            goal_fraction=(1.0, 0.6)[(i // 2) % 2])  # fmt: skip
        facts = set(base.facts)
        facts |= {("block_grasp_turned", f[1], f[2]) for f in base.facts if f[0] == "block_grasp" and rng.random() < 0.6}
        for o in base.objects:
            if rng.random() < 0.5:
                facts.add(("turnable", o))
            if rng.random() < 0.3:
                facts.add(("ik_unfeasible_grasp_turned", o))
        state = base.copy(facts=facts, domain=domain)
        best = semantics.optimal_cost(state, max_states=500_000)
        result = planner.plan(state)
        assert result.cost == best, i
        if result.plan is not None:
            assert semantics.validate_plan(state, result.plan) == best
        solved += best is not None
        multi += any(a < 0 for a in Encoding(state).sole_achiever)
    assert solved >= 20 and multi >= 30
