"""Reliability, round two (issue 21): time limits that hold, every stop leaves its record,
plugins that cannot hijack, no silent wrong answer from input, raw errors made tcf errors.

Each test runs a command as a user meets the problem and checks the exit code and the one
stderr line (``one_error_line`` of tests/test_bad_input.py) or the warning. README "When
input is wrong" and "Time limits" list the cases. The one wall-clock assertion is the
issue's acceptance point: ``tcf-plan`` on a 200-object dense state with
``planner.time_limit=1`` answers ``timeout`` within 2 s.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from test_bad_input import assert_words, one_error_line, run_scene

# --- time limits that hold -------------------------------------------------------------------------


def test_native_planner_time_limit_holds_on_a_dense_200_object_state(tmp_path, tcf_cli):
    """Grounding, masks and the heuristic of a 200-object state take tens of seconds; the limit
    covers them all and the clock is read at every step (tcf_native_planner.planner._Clock).

    ``seconds`` is the command's own time from its task's start to the result line: the
    interpreter's start-up and Hydra's composition (1.5-3 s on this machine) are not the
    planner's and come before it.
    """
    from tcf.planning.random_states import random_state
    from tcf.planning.state import save_state

    path = save_state(random_state(200, 0, clutter=3.0), tmp_path / "dense200.json")
    out = tcf_cli("tcf-plan", f"state={path}", "planner.time_limit=1", f"hydra.run.dir={tmp_path / 'run'}")
    assert out.returncode == 0, out.stderr
    result = out.result
    assert result["status"] == "timeout" and result["plan"] is None
    assert result["objects"] == 200
    assert result["seconds"] < 2.0, result
    assert "stopped at the 1 s time limit (planner.time_limit)" in out.stderr


def test_state_file_read_is_size_capped(tmp_path, tcf_cli):
    """/dev/zero is read to the cap (64 MiB), not to the end of memory."""
    out = tcf_cli("tcf-plan", "state=/dev/zero", f"hydra.run.dir={tmp_path / 'run'}")
    assert_words(one_error_line(out, "tcf-plan"), "state file '/dev/zero' is larger than the 64 MiB",
                 "is it a device, a log or a binary file?")


def test_scene_file_read_is_size_capped(tmp_path, tcf_cli):
    line = one_error_line(run_scene(tcf_cli, Path("/dev/zero"), tmp_path), "tcf")
    assert_words(line, "scene file '/dev/zero' is larger than the 16 MiB")


def alias_bomb(levels: int = 9) -> str:
    """A YAML "billion laughs": ``levels`` anchors, each a list of nine aliases of the one before."""
    text = 'l0: &l0 ["x", "x", "x", "x", "x", "x", "x", "x", "x"]\n'
    for i in range(1, levels + 1):
        text += f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]\n"
    return text


@pytest.mark.parametrize(("text", "words"), [
    (alias_bomb(), ["its aliases expand to more than 200000 nodes", "without anchors/aliases"]),
    ("objects: &a [*a]\n", ["a recursive alias"]),
    ("objects: " + "[" * 3000 + "]" * 3000 + "\n", ["nested too deeply"]),
], ids=["alias-bomb", "recursive-alias", "deep"])
def test_scene_file_yaml_aliases_and_depth_are_bounded(text, words, tmp_path, tcf_cli):
    path = tmp_path / "bomb.yaml"
    path.write_text(text)
    line = one_error_line(run_scene(tcf_cli, path, tmp_path), "tcf")
    assert_words(line, f"scene file {path} is refused", *words)


@pytest.mark.parametrize(("text", "words"), [
    ('{"objects": ["o0", "o1"], "facts": ["(on o0 o1)", "(on o1 o0)"]}',
     ["the facts (on o0 o1), (on o1 o0) form a cycle", "each stack has a bottom object"]),
    ('{"objects": ["o0", "o1", "o2"], "facts": ["(on o0 o1)", "(on o1 o2)", "(on o2 o0)"]}',
     ["(on o0 o1), (on o1 o2), (on o2 o0) form a cycle"]),
    ('{"objects": ["o0"], "objects": ["o0", "o1"]}', ["key 'objects' is given twice in one JSON object"]),
    ('{"objects": ["o0"], "push_costs": {"o0 dir1": 3, "o0 dir1": 50}}', ["key 'o0 dir1' is given twice"]),
    ('{"objects": ["o0"], "push_costs": {"o0 dir1": 3, "o0  dir1": 50}}',
     ["two keys of push_costs (spaced differently) give the cost of the same action (push o0 dir1)"]),
    ('{"objects": ["o0"], "push_costs": {"o0 dir1": 3}, "costs": {"push o0 dir1": 50}}',
     ["costs 'push o0 dir1' and push_costs 'o0 dir1' give the cost of the same action"]),
    ('{"objects": ["o0"], "costs": {"push o0 dir2": 50}}', ["the push's cost belongs in push_costs"]),
    ('{"objects": ' + "[" * 5000 + "]" * 5000 + "}", ["nested too deeply for a state"]),
], ids=["on-2-cycle", "on-3-cycle", "duplicate-key", "duplicate-cost-key", "cost-keys-spacing",
        "push-cost-in-both-tables", "push-cost-in-costs", "deeply-nested"])
def test_inconsistent_state_file_is_rejected(text, words, tmp_path, tcf_cli):
    path = tmp_path / "state.json"
    path.write_text(text)
    out = tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'run'}")
    assert_words(one_error_line(out, "tcf-plan"), f"state file '{path}'", *words)


def test_state_file_that_is_not_utf8(tmp_path, tcf_cli):
    path = tmp_path / "latin1.json"
    path.write_bytes('{"objects": ["o\u00e9"]}'.encode("latin-1"))
    out = tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'run'}")
    assert_words(one_error_line(out, "tcf-plan"), "is not UTF-8 text: byte 0xe9 at offset 15 (line 1)",
                 "save the state file as UTF-8 text")
