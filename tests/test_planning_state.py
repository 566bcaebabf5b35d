"""The tcf-plan state file and state validation: round trip, defaults, typed errors naming key and fix."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tcf.errors import InputFileError, TcfError
from tcf.planning.errors import StateError, StateFileError
from tcf.planning.state import load_state, parse_fact, push_cost, save_state, state_from_dict, validate_state
from tcf.symbolic import SymbolicState

DATA = Path(__file__).parent / "data"


def test_thesis_state_file_loads() -> None:
    from tcf.testing.planner_contract import thesis_fig_4_32_state

    state = load_state(DATA / "thesis_fig_4_32_state.json")
    inline = thesis_fig_4_32_state()  # what the planner contract uses
    assert (state.objects, state.facts, state.push_costs, state.goal) == (
        inline.objects,
        inline.facts,
        inline.push_costs,
        inline.goal,
    )
    assert state.objects == ["o0", "o1", "o2"]
    assert ("block_push", "o2", "o0", "dir1") in state.facts and ("ik_unfeasible_grasp", "o2") in state.facts
    assert len([f for f in state.facts if f[0] == "block_push"]) == 12
    assert push_cost(state, "o2", "dir1") == 2 and state.goal_objects == ["o0", "o1", "o2"]


def test_defaults_and_round_trip(tmp_path: Path) -> None:
    state = state_from_dict({"objects": ["o0", "o1"], "facts": ["(on o0 o1)"], "push_costs": {"o0 dir1": 75}})
    assert state.goal is None and state.goal_objects == ["o0", "o1"]
    assert push_cost(state, "o0", "dir1") == 75 and push_cost(state, "o1", "dir3") == 1  # omitted: 1
    path = save_state(state, tmp_path / "s.json", description="two objects")
    data = json.loads(path.read_text())
    assert (
        data["facts"] == ["(on o0 o1)"]
        and data["push_costs"] == {"o0 dir1": 75}
        and data["description"] == "two objects"
    )
    again = load_state(path)
    assert (again.objects, again.facts, again.push_costs, again.goal_objects) == (
        state.objects,
        state.facts,
        state.push_costs,
        state.goal_objects,
    )


def test_goal_subset_and_integral_float_costs() -> None:
    state = state_from_dict({"objects": ["o0", "o1"], "goal": ["o1"], "push_costs": {"o1 dir4": 3.0}})
    assert state.goal_objects == ["o1"] and state.push_costs == {("o1", "dir4"): 3}


def test_parse_fact_tolerates_spaces() -> None:
    assert parse_fact("  ( block_push  o1 o0 dir2 ) ") == ("block_push", "o1", "o0", "dir2")


@pytest.mark.parametrize(
    ("data", "words", "fix"),
    [
        ({"objects": ["o0"], "facts": ["(on o0 o9)"]}, "fact (on o0 o9): unknown object 'o9'", "add 'o9' to objects"),
        ({"objects": ["o0", "o1"], "facts": ["(touching o0 o1)"]}, "unknown predicate 'touching'", "block_push"),
        ({"objects": ["o0", "o1"], "facts": ["(on o0)"]}, "on takes 2 argument(s), got 1", "(on ?o ?o)"),
        ({"objects": ["o0", "o1"], "facts": ["(block_push o0 o1 dir5)"]}, "'dir5' is not a direction", "dir1"),
        ({"objects": ["o0", "o1"], "facts": ["on o0 o1"]}, "malformed fact 'on o0 o1'", "parenthesised"),
        ({"objects": ["o0", "o1"], "facts": ["(on (o0) o1)"]}, "malformed fact", "parenthesised"),
        ({"objects": ["o0", "o1"], "facts": ["()"]}, "malformed fact '()'", "atom"),
        ({"objects": ["o0", "o1"], "facts": [3]}, "fact 3 is not a string", "strings"),
        ({"objects": ["o0"], "facts": ["(block_grasp o0 o0)"]}, "relates o0 to itself", "drop it"),
        ({"objects": ["o0"], "push_costs": {"o0 dir1": 0}}, "push cost 'o0 dir1': 0 is not positive", ">= 1"),
        ({"objects": ["o0"], "push_costs": {"o0 dir1": -4}}, "is not positive", ">= 1"),
        ({"objects": ["o0"], "push_costs": {"o0 dir1": 2.5}}, "2.5 is not an integer", "positive integers"),
        ({"objects": ["o0"], "push_costs": {"o0 dir1": "7"}}, "'7' is not an integer", "positive integers"),
        ({"objects": ["o0"], "push_costs": {"o0 dir1": True}}, "True is not an integer", "positive integers"),
        ({"objects": ["o0"], "push_costs": {"o0": 2}}, "key 'o0' is not 'OBJECT DIRECTION'", "o0 dir1"),
        ({"objects": ["o0"], "push_costs": {"o7 dir1": 2}}, "unknown object 'o7'", "o0"),
        ({"objects": ["o0"], "push_costs": {"o0 up": 2}}, "unknown direction 'up'", "dir1"),
        ({"objects": ["o0"], "goal": ["o3"]}, "goal object 'o3' is not one of the objects", "subset of o0"),
        ({"objects": ["o0"], "goal": "o0"}, "key 'goal' is not a list", "omit it"),
        ({"objects": ["o0", "o0"]}, "object 'o0' is listed twice", "once"),
        ({"objects": ["O1"]}, "'O1' is not a lowercase PDDL name", "o0, o1"),
        ({"objects": ["o-1"]}, "'o-1' is not a lowercase PDDL name", "o0, o1"),
        ({"objects": ["dir1"]}, "'dir1' is reserved", "rename"),
        ({"objects": []}, "no objects", "objects"),
        ({"facts": []}, "key 'objects' is missing", "objects"),
        ({"objects": ["o0"], "fact": []}, "unknown key(s) 'fact'", "valid keys are objects, facts"),
        (["o0"], "a JSON list, not an object", "objects"),
    ],
)
def test_bad_states_raise_typed_errors(data: object, words: str, fix: str, tmp_path: Path) -> None:
    with pytest.raises(StateError) as info:
        state_from_dict(data)  # type: ignore[arg-type]
    assert words in info.value.message and fix in (info.value.fix or "")
    path = tmp_path / "state.json"
    path.write_text(json.dumps(data))
    with pytest.raises(StateFileError) as info:
        load_state(path)
    err = info.value
    assert isinstance(err, InputFileError) and isinstance(err, TcfError)
    assert str(path) in err.message and words in err.message  # names the file and the fact/key
    assert "(fix: " in err.one_line()


def test_missing_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(StateFileError, match="not found"):
        load_state(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": ["o0"],')
    with pytest.raises(StateFileError, match=r"not valid JSON: .* line 1"):
        load_state(bad)
    with pytest.raises(StateFileError, match="cannot read"):
        load_state(tmp_path)  # a directory


def test_validate_state_in_memory() -> None:
    with pytest.raises(StateError, match="unknown object 'o5'"):
        validate_state(SymbolicState(["o0"], {("ik_unfeasible_grasp", "o5")}))
    with pytest.raises(StateError, match="is not positive"):
        validate_state(SymbolicState(["o0"], push_costs={("o0", "dir2"): 0}))
