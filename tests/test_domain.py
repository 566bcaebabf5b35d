"""The one domain description: its rules, and a kind it did not know planned by every planner."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tcf.actions.grasp import GRASP_SCHEMA
from tcf.actions.push import PUSH_SCHEMA
from tcf.domain import ActionSchema, Domain, DomainError, Predicate, thesis_domain
from tcf.planning.errors import StateError
from tcf.planning.pddl import to_pddl
from tcf.planning.semantics import optimal_cost, validate_plan
from tcf.planning.state import load_state, state_from_dict
from tcf.registry import BuildContext, get_registry
from tcf.symbolic import SymbolicState

DIRS = ("dir1", "dir2", "dir3", "dir4")

# A kind the planners were never written for: two touching objects pushed as one body.
# Two object parameters, a static required fact, its own blocking predicate and ik fact.
PAIR_SCHEMA = ActionSchema.make(
    "pair_push", "?o - obj ?p - obj ?d - direction",
    forbidden=["(block_pair ?x ?o ?d)", "(on ?x ?o)", "(on ?x ?p)"],
    required=["(touching ?o ?p)"],
    deletes=["(block_grasp ?o ?x)", "(block_grasp ?x ?o)", "(block_grasp ?p ?x)", "(block_grasp ?x ?p)",
             "(block_push ?x ?o ?e)", "(block_push ?x ?p ?e)"],
    unreachable="ik_unfeasible_pair",
    cost=3,
    predicates=(Predicate("block_pair", ("obj", "obj", "direction")), Predicate("touching", ("obj", "obj")),
                Predicate("ik_unfeasible_pair", ("obj", "obj", "direction"))),
)
PAIR_DOMAIN = Domain((GRASP_SCHEMA, PUSH_SCHEMA, PAIR_SCHEMA))


def deadlocked_pair(domain: Domain | None) -> SymbolicState:
    """o0 and o1 touch: each blocks the other's grasp and every push; o2 is free."""
    facts = {("block_grasp", "o1", "o0"), ("block_grasp", "o0", "o1")}
    facts |= {("block_push", a, b, d) for a, b in (("o0", "o1"), ("o1", "o0")) for d in DIRS}
    if domain is not None:
        facts |= {("touching", "o0", "o1"), ("touching", "o1", "o0"), ("block_pair", "o2", "o0", "dir3")}
    return SymbolicState(["o0", "o1", "o2"], facts, domain=domain)


def test_thesis_domain_is_listing_3_1() -> None:
    d = thesis_domain()
    assert [a.name for a in d.actions] == ["grasp", "push"]
    assert set(d.predicates) == {"removed", "on", "block_grasp", "block_push", "ik_unfeasible_grasp",
                                 "ik_unfeasible_dir"}
    assert d.unreachable_predicates == ("ik_unfeasible_grasp", "ik_unfeasible_dir")
    ground = d.ground(["o0", "o1"])
    assert [g.text for g in ground][:5] == ["(grasp o0)", "(push o0 dir1)", "(push o0 dir2)", "(push o0 dir3)",
                                           "(push o0 dir4)"]
    push = ground[1]
    assert push.forbidden == {("block_push", "o1", "o0", "dir1"), ("on", "o1", "o0"), ("on", "o0", "o1"),
                              ("ik_unfeasible_dir", "o0", "dir1")}


@pytest.mark.parametrize("planner_name", ["native", "fast_downward", "unified_planning"])
def test_a_new_kind_is_planned_without_editing_the_planner(planner_name: str, tmp_path: Path) -> None:
    registry = get_registry()
    if planner_name not in registry.names("planner"):
        pytest.skip(f"planner {planner_name} is not installed (make setup installs every in-tree plugin)")
    planner = registry.create("planner", {"name": planner_name}, BuildContext())
    assert planner.plan(deadlocked_pair(None)).status == "unsolvable"  # the thesis's kinds deadlock
    state = deadlocked_pair(PAIR_DOMAIN)
    best = optimal_cost(state)
    assert best == 3 + 3  # one pair push, three grasps
    result = planner.plan(state, workdir=tmp_path)
    assert result.status == "solved", result.output
    assert result.cost == best and validate_plan(state, result.plan) == best
    assert any(step.startswith("(pair_push o") and "dir3" not in step for step in result.plan)
    assert "pair_push" in (tmp_path / "domain.pddl").read_text()


@pytest.mark.parametrize("encoding", [{}, {"grounded": True}, {"strips": True}])
def test_new_kind_in_every_pddl_form(encoding: dict) -> None:
    task = to_pddl(deadlocked_pair(PAIR_DOMAIN), **encoding)
    assert "(touching" in task.domain and "ik_unfeasible_pair" in task.domain
    if encoding:
        assert "pair_push-o0-o1-dir1" in task.domain and "pair_push-o0-o0-dir1" not in task.domain
        assert task.parse_plan("(pair_push-o0-o1-dir1)\n") == ["(pair_push o0 o1 dir1)"]


def test_domain_rules_are_enforced() -> None:
    with pytest.raises(DomainError, match="not be monotone"):
        Domain((GRASP_SCHEMA, ActionSchema.make("bad", "?o - obj", adds=["(on ?o ?o)"], unreachable="",
                                                cost=1)))
    with pytest.raises(DomainError, match="required facts must be static"):
        Domain((GRASP_SCHEMA, ActionSchema.make("bad", "?o - obj ?p - obj", required=["(block_grasp ?o ?p)"])))
    with pytest.raises(DomainError, match="declare predicate ik_nope"):
        Domain((GRASP_SCHEMA, ActionSchema.make("bad", "?o - obj", unreachable="ik_nope")))
    with pytest.raises(DomainError, match="first parameter"):
        Domain((ActionSchema.make("bad", "?d - direction"),))
    with pytest.raises(DomainError, match="unknown predicate"):
        Domain((ActionSchema.make("bad", "?o - obj", forbidden=["(nothing ?o)"]),))
    with pytest.raises(DomainError, match="declared twice"):
        Domain((GRASP_SCHEMA, ActionSchema.make("bad", "?o - obj",
                                                predicates=(Predicate("block_grasp", ("obj",)),))))


def test_grasp_alone_is_a_domain() -> None:
    """A run without pushes: grasp's deletes of block_push facts are dropped, not an error."""
    state = SymbolicState(["o0", "o1"], {("block_grasp", "o1", "o0")}, domain=Domain((GRASP_SCHEMA,)))
    assert optimal_cost(state) == 2
    assert "block_push" not in to_pddl(state).domain


def test_state_file_names_its_kinds_and_their_costs(tmp_path: Path) -> None:
    data = {"objects": ["o0", "o1"], "facts": ["(block_grasp o1 o0)"], "actions": ["grasp", "push"],
            "costs": {}}
    state = state_from_dict(data)
    assert [a.name for a in state.planning_domain.actions] == ["grasp", "push"]
    with pytest.raises(StateError, match="key .actions.: unknown action .teleport."):
        state_from_dict({**data, "actions": ["grasp", "teleport"]})
    with pytest.raises(StateError, match="names no ground action"):
        state_from_dict({**data, "costs": {"grasp o0": 3}})  # grasp's cost is its schema's constant
    path = tmp_path / "s.json"
    path.write_text(json.dumps({**data, "facts": ["(block_pair o1 o0 dir1)"]}))
    with pytest.raises(StateError, match="unknown predicate 'block_pair'"):
        load_state(path)


def test_a_new_blocking_predicate_is_cleared_by_the_thesis_kinds() -> None:
    # The grasp and push schemas do not name block_pair, yet a grasped blocker blocks nothing
    # any more and a pushed object is clear of its neighbours: Domain.deletes implies it.
    grasp = {g.text: g for g in PAIR_DOMAIN.ground(["o0", "o1", "o2"])}
    assert ("block_pair", "o2", "o0", "dir3") in grasp["(grasp o2)"].deletes
    assert ("block_pair", "o0", "o2", "dir3") not in grasp["(grasp o2)"].deletes  # o2 as the blocked one stays
    push = grasp["(push o2 dir1)"]
    assert {("block_pair", "o2", "o0", "dir3"), ("block_pair", "o0", "o2", "dir3")} <= push.deletes
    # The static `touching` is no blocking relation: nothing deletes it.
    assert "touching" in PAIR_DOMAIN.static_predicates
    assert not any(f[0] == "touching" for g in grasp.values() for f in g.deletes)
    # The thesis domain's own deletes are the ones of Listing 3.1, no more.
    d = thesis_domain()
    assert [a.text() for a in d.deletes(d.schema("grasp"))] == ["(on ?o ?x)", "(block_grasp ?o ?x)",
                                                              "(block_push ?o ?x ?e)"]
