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

from test_bad_input import assert_words, one_error_line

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
