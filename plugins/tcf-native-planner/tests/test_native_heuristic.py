"""The native heuristics are admissible and consistent; the pruning and the encoding are exact."""

from __future__ import annotations

import random

import pytest

from tcf.planning import semantics
from tcf.planning.random_states import random_state
from tcf.symbolic import SymbolicState
from tcf_native_planner.planner import Encoding

pytestmark = pytest.mark.native


def sampled(n_states: int = 40, walk: int = 4) -> list[tuple[Encoding, int]]:
    """States reached by seeded random walks (every applicable action) from random states."""
    rng = random.Random(7)
    out = []
    for i in range(n_states):
        state = random_state(3 + i % 5, 70_000 + i, clutter=1.0 + (i % 3) * 0.5, p_on=0.2, p_ik=0.15,
                             goal_fraction=(1.0, 0.6)[i % 2])  # fmt: skip
        enc = Encoding(state)
        s = enc.initial
        out.append((enc, s))
        for _ in range(walk):
            succ = enc.successors(s, prune=False)
            if not succ:
                break
            s = rng.choice(succ)[1]
            out.append((enc, s))
    return out


def as_state(enc: Encoding, s: int) -> SymbolicState:
    st = enc.state
    return SymbolicState(list(st.objects), set(enc.facts(s)), dict(st.push_costs), st.goal)


SAMPLES = sampled()


def test_encoding_round_trip_and_transitions_match_the_reference() -> None:
    for enc, s in SAMPLES:
        facts = enc.facts(s)
        assert enc.encode(facts) == s
        for i, a in enumerate(enc.actions):
            ok = semantics.applicable(enc.state, facts, a.text)
            assert ok == (not s & a.pre), a.text
            if ok:
                assert enc.facts((s & a.keep) | a.add) == semantics.apply(enc.state, facts, a.text)
                assert a.cost == semantics.cost(enc.state, a.text)


@pytest.mark.parametrize("name", ["blocking", "grasps"])
def test_admissible(name: str) -> None:
    checked = 0
    for enc, s in SAMPLES:
        best = semantics.optimal_cost(as_state(enc, s))
        value = enc.heuristic(name)(s)
        if best is not None:
            assert value <= best, (enc.facts(s), value, best)
            checked += 1
    assert checked >= 40


@pytest.mark.parametrize("name", ["blocking", "grasps"])
def test_consistent(name: str) -> None:
    transitions = 0
    for enc, s in SAMPLES:
        h = enc.heuristic(name)
        hs = h(s)
        for i, t in enc.successors(s, prune=False):
            assert hs <= enc.actions[i].cost + h(t), (enc.facts(s), enc.actions[i].text)
            transitions += 1
    assert transitions >= 500


def test_blocking_is_informative() -> None:
    # Fig. 4.32 without the ik fact: o0 and o1 block each other's grasp, o2 blocks both:
    # all three must be grasped (3), and the mutual block of o0 and o1 needs a push of one of them.
    from tcf.testing.planner_contract import thesis_fig_4_32_state

    enc = Encoding(thesis_fig_4_32_state())
    assert enc.h_grasps(enc.initial) == 3
    assert enc.h_blocking(enc.initial) == 4  # 3 grasps + a push of o0 (cost 1) or o1 (cost 2)


def test_dead_end_test_is_exact_without_ik() -> None:
    for enc, s in SAMPLES:
        best = semantics.optimal_cost(as_state(enc, s))
        if best is None:
            continue
        assert not enc.dead_end(s)
    for enc, s in SAMPLES:
        if not s & enc.ik_all:
            assert enc.dead_end(s) == (semantics.optimal_cost(as_state(enc, s)) is None)


@pytest.mark.parametrize("removed", [False, True])
def test_first_action_may_be_irrelevant_to_clear_ik_facts(removed: bool) -> None:
    from tcf_native_planner.config import NativeConfig
    from tcf_native_planner.planner import create

    # o1 (the goal) is out of reach in every way; any action on o0 makes the IK answers stale.
    facts = {("ik_unfeasible_grasp", "o1")} | {("ik_unfeasible_dir", "o1", d) for d in ("dir1", "dir2", "dir3", "dir4")}
    if removed:  # even an object already removed may be acted on (Listing 3.1 has no such precondition)
        facts.add(("removed", "o0"))
    state = SymbolicState(["o0", "o1"], facts, {("o0", "dir1"): 5, ("o0", "dir2"): 5, ("o0", "dir3"): 5,
                                                ("o0", "dir4"): 5}, goal=["o1"])  # fmt: skip
    result = create(NativeConfig()).plan(state)
    assert result.plan == ["(grasp o0)", "(grasp o1)"] and result.cost == semantics.optimal_cost(state) == 2
