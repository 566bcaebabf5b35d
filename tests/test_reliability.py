"""Reliability, round two (issue 21): time limits that hold, every stop leaves its record,
plugins that cannot hijack, no silent wrong answer from input, raw errors made tcf errors.

Each test runs a command as a user meets the problem and checks the exit code and the one
stderr line (``one_error_line`` of tests/test_bad_input.py) or the warning. README "When
input is wrong" and "Time limits" list the cases. The issue's acceptance point (``tcf-plan``
on a 200-object dense state with ``planner.time_limit=1`` answers ``timeout`` within 2 s) is
checked by the planner's own clock and the process's CPU seconds, not by a wall-clock bound.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from test_bad_input import assert_words, one_error_line, run_scene


def library_line(call, error: type) -> str:
    """The one line of the typed ``error`` that ``call()`` raises (the same text the CLI prints).

    The first case of each list below runs through the command; the others run the same reader
    in-process, which keeps the file's time down (a command starts in 1.5-3 s here).
    """
    with pytest.raises(error) as info:
        call()
    line = info.value.one_line()
    assert "\n" not in line and "(fix: " in line, line
    return line

# --- time limits that hold -------------------------------------------------------------------------


def test_native_planner_time_limit_holds_on_a_dense_200_object_state(tmp_path, tcf_cli):
    """Issue 21's acceptance: ``tcf-plan`` on ``random_state(200, 0, clutter=3.0)`` with
    ``planner.time_limit=1`` answers ``timeout`` within 2 s of wall time (docs/results.md
    "Start-up": measured there, on an idle machine and under load).

    Asserted here only what a loaded CI machine does not change: the planner's own clock
    against its limit (grounding, masks and search: the clock is read every few milliseconds,
    tcf_native_planner.planner._Clock; freeing what was built within the limit adds up to
    ~0.1 s at 200 objects) with a tolerance, and the CPU seconds of the whole process
    (start-up, reading, planning, writing): on an idle machine its wall time is about its CPU
    time, and on a loaded one a wall-clock-bounded planner gets less CPU, not more. The wall
    bound is generous: it catches what the issue saw (31.6 s at 60 objects, >180 s at 200).
    """
    import resource
    import time

    from tcf.planning.random_states import random_state
    from tcf.planning.state import save_state

    path = save_state(random_state(200, 0, clutter=3.0), tmp_path / "dense200.json")
    before, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    out = tcf_cli("tcf-plan", f"state={path}", "planner.time_limit=1", f"hydra.run.dir={tmp_path / 'run'}")
    wall, after = time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    assert out.returncode == 0, out.stderr
    result = out.result
    assert result["status"] == "timeout" and result["plan"] is None
    assert result["objects"] == 200
    assert "stopped at the 1 s time limit (planner.time_limit)" in out.stderr
    planning = result["timings"]["encode"] + result["timings"]["search"]
    assert 1.0 <= planning <= 1.35, result["timings"]
    assert cpu < 2.0, f"the process used {cpu:.2f} s of CPU ({wall:.2f} s wall): {result}"
    assert wall < 30.0, result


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
def test_scene_file_yaml_aliases_and_depth_are_bounded(text, words, tmp_path, tcf_cli, request):
    from tcf.errors import SceneError
    from tcf.scenes import load_scene_file

    path = tmp_path / "bomb.yaml"
    path.write_text(text)
    if request.node.callspec.id == "alias-bomb":
        line = one_error_line(run_scene(tcf_cli, path, tmp_path), "tcf")
    else:
        line = library_line(lambda: load_scene_file(path, seed=0), SceneError)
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
def test_inconsistent_state_file_is_rejected(text, words, tmp_path, tcf_cli, request):
    from tcf.planning.errors import StateFileError
    from tcf.planning.state import load_state

    path = tmp_path / "state.json"
    path.write_text(text)
    if request.node.callspec.id in ("on-2-cycle", "duplicate-key"):
        line = one_error_line(tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'run'}"), "tcf-plan")
    else:
        line = library_line(lambda: load_state(path), StateFileError)
    assert_words(line, f"state file '{path}'", *words)


def test_state_file_that_is_not_utf8(tmp_path, tcf_cli):
    path = tmp_path / "latin1.json"
    path.write_bytes('{"objects": ["o\u00e9"]}'.encode("latin-1"))
    out = tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'run'}")
    assert_words(one_error_line(out, "tcf-plan"), "is not UTF-8 text: byte 0xe9 at offset 15 (line 1)",
                 "save the state file as UTF-8 text")


# --- every stop leaves its record ----------------------------------------------------------------

EPISODE_FAST = ("loop.images=false", "output.images=false", "output.cloud=false")


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGHUP"])
def test_stop_signal_mid_episode_leaves_trace_and_summary(signame, tmp_path):
    """A real signal from outside (what `timeout`, scancel, docker stop send) mid-episode."""
    import os
    import signal
    import subprocess
    import sys
    import time

    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    run = tmp_path / "run"
    proc = subprocess.Popen([str(Path(sys.executable).parent / "tcf"), *EPISODE_FAST, f"hydra.run.dir={run}"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    trace_path = run / "trace.json"
    end = time.monotonic() + 240
    while time.monotonic() < end and proc.poll() is None:  # wait for the first iteration on disk
        if trace_path.is_file() and json.loads(trace_path.read_text() or "{}").get("iterations"):
            break
        time.sleep(0.2)
    assert proc.poll() is None, "the episode ended before the test could signal it"
    sig = getattr(signal, signame)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + sig, err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith(f"tcf: terminated by {signame}: trace.json and summary.json")
    trace = json.loads(trace_path.read_text())
    summary = json.loads((run / "summary.json").read_text())
    assert summary["stop_reason"] == "terminated" and summary["stop_detail"] == signame
    assert summary["iterations"] == len(trace["iterations"]) >= 2
    assert trace["iterations"][-1]["status"] == "terminated"  # the running iteration, with what it got to
    assert trace["meta"]["summary"]["stop_reason"] == "terminated"
    assert json.loads(out.strip().splitlines()[-1])["stop_reason"] == "terminated"  # the result line too
    for name in ("summary.json", "trace.json"):  # as every other output: 0644, not mkstemp's 0600
        assert (run / name).stat().st_mode & 0o777 == 0o644


def test_second_run_into_a_used_run_folder_is_refused(tmp_path, tcf_cli):
    """The first run writes summary.json and trace.json; the second is refused before Hydra writes."""
    run = tmp_path / "run"
    scene = tmp_path / "one_box.yaml"
    scene.write_text("name: one\ngenerator: fixed\nobjects:\n"
                     "  - {name: a, shape: box, size: [0.05, 0.05, 0.05], position: [0.5, 0.0, 0.025]}\n")
    first = tcf_cli("tcf", f"scene.file={scene}", "loop.max_iterations=1", *EPISODE_FAST, f"hydra.run.dir={run}")
    assert first.returncode == 0, first.stderr
    assert first.result["scene"] == str(scene)  # the file, not "default"
    config_before = (run / ".hydra" / "config.yaml").read_text()
    second = tcf_cli("tcf", "loop.max_iterations=1", "seed=7", *EPISODE_FAST, f"hydra.run.dir={run}")
    line = one_error_line(second, "tcf")
    assert_words(line, f"the run folder {run} holds another run (summary.json, trace.json, .tcf_run.json)",
                 "give a fresh folder with hydra.run.dir=DIR")
    assert second.returncode == 2
    assert (run / ".hydra" / "config.yaml").read_text() == config_before  # nothing of the second run in it


@pytest.mark.parametrize("prog", ["tcf", "tcf-plan"])
def test_run_folder_that_cannot_be_created(prog, tmp_path, tcf_cli):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder\n")
    args = ["loop.max_iterations=1"] if prog == "tcf" else [f"state={Path(__file__).parent / 'data' / 'thesis_fig_4_32_state.json'}"]
    out = tcf_cli(prog, *args, f"hydra.run.dir={blocker / 'run'}")
    assert_words(one_error_line(out, prog), f"cannot create the run folder {blocker / 'run'}: Not a directory",
                 "give a writable folder with hydra.run.dir=DIR")


# --- plugins that cannot hijack --------------------------------------------------------------------

# One plugin module, written as a string: a dataclass config and the hook registering "native".
IMPOSTOR = ("from dataclasses import dataclass\nfrom tcf.hookspecs import hookimpl\n\n"
            "@dataclass\nclass NativeConfig:\n    name: str = 'native'\n\n"
            "@hookimpl\ndef tcf_register_backends(registry):\n"
            "    registry.add('planner', 'native', factory='tcf_aimpostor_plugin:create', config=NativeConfig)\n")


@pytest.fixture
def hostile_site(tmp_path) -> dict[str, str]:
    """Three plugins: one registers the built-in planner's name (its entry point loads first, by
    name), one calls sys.exit() on import, one raises KeyboardInterrupt on import."""
    from test_bad_input import fake_distribution

    fake_distribution(tmp_path, "aimpostor", {"tcf_aimpostor_plugin": IMPOSTOR})
    fake_distribution(tmp_path, "exiting", {"tcf_exiting_plugin": "import sys\nsys.exit(3)\n"})
    fake_distribution(tmp_path, "ctrlc", {"tcf_ctrlc_plugin": "raise KeyboardInterrupt\n"})
    return {"PYTHONPATH": str(tmp_path)}


def test_duplicate_backend_name_is_an_error_naming_both_distributions(hostile_site, tmp_path, tcf_cli):
    state = Path(__file__).parent / "data" / "thesis_fig_4_32_state.json"
    out = tcf_cli("tcf-plan", f"state={state}", f"hydra.run.dir={tmp_path / 'run'}", env=hostile_site)
    line = one_error_line(out, "tcf-plan")
    assert_words(line, "planner backend 'native' is registered by 2 plugins:", "tcf-aimpostor-plugin (entry point aimpostor)",
                 "tcf-native-planner (entry point native)", "uninstall the distribution")
    listed = tcf_cli("tcf-plugins", "--no-import", env=hostile_site)
    rows = [r for r in listed.result["plugins"] if (r["kind"], r["name"]) == ("planner", "native")]
    assert sorted(r["distribution"] for r in rows) == ["tcf-aimpostor-plugin", "tcf-native-planner"]
    assert all(not r["available"] and "registered by 2 plugins" in r["error"] for r in rows)


def test_plugin_raising_systemexit_or_keyboardinterrupt_on_import_is_contained(hostile_site, tmp_path, tcf_cli):
    listed = tcf_cli("tcf-plugins", "--no-import", env=hostile_site)
    assert listed.returncode == 0 and "Traceback" not in listed.stderr, listed.stderr
    rows = {r["name"]: r for r in listed.result["plugins"] if r["kind"] == "?"}
    assert rows["exiting"]["error"] == "SystemExit: 3" and rows["exiting"]["distribution"] == "tcf-exiting-plugin"
    assert rows["ctrlc"]["error"].startswith("KeyboardInterrupt")
    # the other plugins work: a run that needs none of them goes on
    state = Path(__file__).parent / "data" / "thesis_fig_4_32_state.json"
    env = {"PYTHONPATH": hostile_site["PYTHONPATH"], "TCF_DISABLE_PLUGIN_AUTOLOAD": "0"}
    (Path(hostile_site["PYTHONPATH"]) / "tcf_aimpostor_plugin-0.3.dist-info").rename(
        Path(hostile_site["PYTHONPATH"]) / "disabled")  # leave the broken two only
    out = tcf_cli("tcf-plan", f"state={state}", f"hydra.run.dir={tmp_path / 'run'}", env=env)
    assert out.returncode == 0 and out.result["status"] == "solved", out.stderr


# --- no silent wrong answer from input -----------------------------------------------------------


@pytest.fixture(scope="module")
def table_ply(tmp_path_factory) -> Path:
    """A 0.6 m table at z = 0 with one 6 cm box on it (world, m)."""
    import numpy as np
    from test_bad_input import box_points, table_grid, write_ply

    return write_ply(tmp_path_factory.mktemp("cloud") / "table.ply", np.vstack([table_grid(), box_points(400)]))


@pytest.mark.parametrize(("args", "words"), [
    (["input.extrinsics=[1,0,0,0,0,1,0,0,0,0,1,0.5,0,0,0,1]"],
     ["input.extrinsics is given but input.frame is 'world': the cloud would not be moved", "add input.frame=camera"]),
    (["input.frame=camera", "input.extrinsics=[1.1,0,0,0,0,1.1,0,0,0,0,1.1,0.5,0,0,0,1]"],
     ["input.extrinsics is not a rigid transform: its rotation block scales by about 1.1", "no scale, shear"]),
    (["input.frame=camera", "input.extrinsics=[1,0.3,0,0,0,1,0,0,0,0,1,0.5,0,0,0,1]"], ["shears"]),
    (["input.frame=camera", "input.extrinsics=[-1,0,0,0,0,1,0,0,0,0,1,0.5,0,0,0,1]"], ["mirrors (det < 0)"]),
    (["input.frame=camera", "input.extrinsics=[0,0,0.5,0,0,0,0]"], ["quaternion [0.0, 0.0, 0.0, 0.0] is not a rotation"]),
], ids=["extrinsics-without-camera-frame", "scaled", "sheared", "mirrored", "zero-quaternion"])
def test_extrinsics_are_used_or_rejected(args, words, table_ply, tmp_path, tcf_cli, request):
    from tcf.cli.perceive import parse_extrinsics
    from tcf.errors import TcfError

    if request.node.callspec.id in ("extrinsics-without-camera-frame", "scaled"):
        out = tcf_cli("tcf-perceive", f"input={table_ply}", *args, f"output_dir={tmp_path / 'out'}")
        line = one_error_line(out, "tcf-perceive")
    else:  # the reader of input.extrinsics
        values = [float(v) for v in args[-1].split("=", 1)[1].strip("[]").split(",")]
        line = library_line(lambda: parse_extrinsics(values), TcfError)
    assert_words(line, *words)


@pytest.mark.parametrize(("content", "words"), [
    ("a b c\n", ["cannot read extrinsics", "could not convert string 'a'", "write a 4x4 matrix"]),
    (None, ["cannot read extrinsics", "write a 4x4 matrix"]),
], ids=["text-garbage", "npz-not-npy"])
def test_bad_extrinsics_file_is_one_line(content, words, table_ply, tmp_path, tcf_cli):
    import numpy as np

    path = tmp_path / ("ext.txt" if content is not None else "ext.npy")
    if content is not None:
        path.write_text(content)
    else:
        with open(path, "wb") as fh:  # an .npz archive under a .npy name
            np.savez(fh, m=np.eye(4))
    if content is not None:
        out = tcf_cli("tcf-perceive", f"input={table_ply}", "input.frame=camera", f"input.extrinsics={path}",
                      f"output_dir={tmp_path / 'out'}")
        line = one_error_line(out, "tcf-perceive")
    else:
        from tcf.cli.perceive import parse_extrinsics
        from tcf.errors import InputFileError

        line = library_line(lambda: parse_extrinsics(str(path)), InputFileError)
    assert_words(line, *words)


def ascii_pcd(path: Path, xyz, points: int, width: int | None = None) -> Path:
    """An ASCII PCD of ``xyz`` (m) whose header says ``points`` (and WIDTH ``width``, default ``points``)."""
    head = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            f"WIDTH {points if width is None else width}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA ascii\n")
    path.write_text(head + "".join(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in xyz))
    return path


@pytest.mark.parametrize(("case", "words"), [
    ("header-half", ["says POINTS 50 but the file holds 100 data lines", "read only part of the cloud", "rewrite the file"]),
    ("header-twice", ["says POINTS 200 but the file holds 100 data lines", "invent points at the origin"]),
    ("width-mismatch", ["WIDTH 90 x HEIGHT 1 = 90, POINTS 100"]),
    ("text-garbage", ["2 of 102 lines are not 3 numbers, first line 51 ('nan? no: garbage')", "would drop them silently"]),
    ("rgb-0-255-floats", ["float 'rgb' values span", "outside [0, 1] (looks like 0-255: divide by 255"]),
    ("rgb-wrong-count", ["'rgb' has 30 values for 100 points (need 300)"]),
], ids=lambda v: v if isinstance(v, str) else None)
def test_cloud_file_that_lies_is_rejected(case, words, tmp_path, tcf_cli):
    import numpy as np

    xyz = np.random.default_rng(0).uniform(0.0, 1.0, (100, 3))
    if case == "header-half":
        path = ascii_pcd(tmp_path / "c.pcd", xyz, 50)
    elif case == "header-twice":
        path = ascii_pcd(tmp_path / "c.pcd", xyz, 200)
    elif case == "width-mismatch":
        path = ascii_pcd(tmp_path / "c.pcd", xyz, 100, width=90)
    elif case == "text-garbage":
        lines = [f"{x} {y} {z}" for x, y, z in xyz]
        lines[50:50] = ["nan? no: garbage", "1.0 2.0"]
        path = tmp_path / "c.xyz"
        path.write_text("\n".join(lines) + "\n")
    else:
        path = tmp_path / "c.npz"
        rgb = np.full((100, 3), 200.0) if case == "rgb-0-255-floats" else np.full((10, 3), 0.5)
        np.savez(path, xyz=xyz, rgb=rgb)
    if case in ("header-half", "text-garbage"):
        line = one_error_line(tcf_cli("tcf-perceive", f"input={path}", f"output_dir={tmp_path / 'out'}"), "tcf-perceive")
    else:
        from tcf.cloud_io import load_cloud
        from tcf.errors import InputFileError

        line = library_line(lambda: load_cloud(path), InputFileError)
    assert_words(line, *words)


@pytest.mark.parametrize(("item", "words"), [
    ("objects:\n  - {name: a, shape: box, size: [0.05, 0.05, 0.05], position: [0.5, 0.0, 0.025], friction: .nan}\n",
     ["'a': friction nan must be a finite number >= 0"]),
    ("table: {size: [.nan, 1.0]}\nobjects:\n  - {name: a, shape: box, size: [0.05, 0.05, 0.05], position: [0.5, 0.0, 0.025]}\n",
     ["table: size [nan, 1.0] must be finite numbers (m)"]),
    ("objects:\n  - {name: a, shape: box, size: [0.05, 0.05, 0.05], position: [1.0e30, 0.0, 0.025]}\n",
     ["'a' is not inside the table top", "move it onto the table"]),
], ids=["nan-friction", "nan-table-size", "1e30-position"])
def test_scene_numbers_that_are_not_numbers(item, words, tmp_path, tcf_cli, request):
    from tcf.errors import SceneError
    from tcf.scenes import load_scene_file

    path = tmp_path / "s.yaml"
    path.write_text("name: n\ngenerator: fixed\n" + item)
    if request.node.callspec.id == "nan-friction":
        line = one_error_line(run_scene(tcf_cli, path, tmp_path), "tcf")
    else:
        line = library_line(lambda: load_scene_file(path, seed=0), SceneError)
    assert_words(line, f"scene 'n' (scene file {path}) is invalid", *words)


def test_cloud_with_a_1e30_coordinate_is_one_line(tmp_path, tcf_cli):
    import numpy as np
    from test_bad_input import box_points, table_grid

    xyz = np.vstack([table_grid(), box_points(400)])
    xyz[5] = (1e30, 0.0, 0.0)
    np.savez(tmp_path / "c.npz", xyz=xyz)
    out = tcf_cli("tcf-perceive", f"input={tmp_path / 'c.npz'}", f"output_dir={tmp_path / 'out'}")
    assert_words(one_error_line(out, "tcf-perceive"), "1 of 22900 points have a coordinate beyond 10000 m (largest 1e+30)",
                 "remove those points")


def test_unseen_object_left_on_the_table_is_not_table_clear(tmp_path, tcf_cli):
    """A 3 mm chip is inside the table band: perception sees nothing, the ground truth sees it."""
    scene = tmp_path / "flat.yaml"
    scene.write_text("name: flat\ngenerator: fixed\nobjects:\n"
                     "  - {name: chip, shape: box, size: [0.02, 0.02, 0.003], position: [0.55, 0.1, 0.0015]}\n")
    out = tcf_cli("tcf", f"scene.file={scene}", *EPISODE_FAST, f"hydra.run.dir={tmp_path / 'run'}")
    assert out.returncode == 0, out.stderr
    result = out.result
    assert result["stop_reason"] == "objects_unseen" and not result["cleared"]
    assert "perception saw no object, but the ground truth has 1 on the table (chip)" in result["stop_detail"]


def test_ik_time_budget_running_out_is_reachability_timeout_not_unreachable(tmp_path, tcf_cli):
    out = tcf_cli("tcf", "reachability.time_limit=0.0001", *EPISODE_FAST, f"hydra.run.dir={tmp_path / 'run'}")
    assert out.returncode == 0, out.stderr
    result = out.result
    assert result["stop_reason"] == "reachability_timeout"
    assert "(reachability.time_limit) reached while solving the IK" in result["stop_detail"]
    assert result["objects_lost"] == [] and result["out_of_reach"] == 0 and result["backtracks"] == 0
    trace = json.loads((tmp_path / "run" / "trace.json").read_text())
    last = trace["iterations"][-1]
    assert last["status"] == "reachability_timeout" and last["decision"]["dropped"] == []


# --- reproducibility across machines ---------------------------------------------------------------


def test_same_seeded_episode_same_decisions_with_1_or_2_threads_other_kernels_under_load(tmp_path, tcf_cli):
    """OMP/OpenBLAS with 1 thread on an idle machine vs 2 threads, OpenBLAS's Sandybridge
    kernels (what an older CPU gets) and two busy processes loading both cores: the decisions
    (objects, facts, plans, backtracks, actions, outcomes) are equal.

    No budget is raised for it: with the defaults every decision ends on an iteration or node
    budget (reachability.max_iterations / restarts, planner.max_nodes), the wall-clock limits are
    safety nets (10 s each), so a slow machine decides as a fast one. The IK solves grid-rounded
    waypoints in a fixed order (tcf_reachability), so another BLAS kernel gives the same joints:
    before, OPENBLAS_CORETYPE=Sandybridge changed the default scene's seed 4 from
    no_feasible_action to table_clear.
    """
    import subprocess
    import sys

    from test_determinism import EPISODE, SCENE, differences, without_wall_clock

    def episode(name: str, threads: int, **extra: str) -> dict:
        run = tmp_path / name
        env = {"OMP_NUM_THREADS": str(threads), "OPENBLAS_NUM_THREADS": str(threads), "PYTHONHASHSEED": str(threads),
               **extra}
        out = tcf_cli("tcf", *SCENE, "seed=3", *EPISODE, f"hydra.run.dir={run}", env=env, timeout=900)
        assert out.returncode == 0, out.stderr[-2000:]
        return without_wall_clock(json.loads((run / "trace.json").read_text()))

    one = episode("one_thread", 1)
    burn = "import time\nend = time.monotonic() + 600\nwhile time.monotonic() < end: pass\n"
    burners = [subprocess.Popen([sys.executable, "-c", burn]) for _ in range(2)]
    try:
        two = episode("two_threads_loaded", 2, OPENBLAS_CORETYPE="Sandybridge")
    finally:
        for proc in burners:
            proc.kill()
            proc.wait()
    assert len(one["iterations"]) == len(two["iterations"]) >= 1
    for k, (a, b) in enumerate(zip(one["iterations"], two["iterations"])):
        for key in ("objects", "facts", "push_costs", "plan", "decision", "action", "outcome", "status"):
            diff = differences(a.get(key), b.get(key), f"iterations[{k}]/{key}")
            assert not diff, "1 thread idle vs 2 threads, Sandybridge kernels, loaded:\n" + "\n".join(diff)


def test_wilson_interval_of_rates():
    """Known values (Wilson 1927; e.g. 29/30 -> 0.833-0.994) and the edges 0/n, n/n, 0/0."""
    from tcf.evaluation.rates import rate_text, wilson_interval

    lo, hi = wilson_interval(29, 30)
    assert round(lo, 3) == 0.833 and round(hi, 3) == 0.994
    lo, hi = wilson_interval(30, 30)
    assert round(lo, 3) == 0.886 and hi == 1.0
    assert wilson_interval(0, 10)[0] == 0.0 and round(wilson_interval(0, 10)[1], 3) == 0.278
    assert wilson_interval(0, 0) == (0.0, 1.0)
    assert rate_text(29, 30) == "29/30 (96.7 %, 95 % CI 83.3-99.4 %)"
    with pytest.raises(ValueError, match="within 0..n"):
        wilson_interval(31, 30)


def test_perceive_output_dir_that_cannot_be_created(table_ply, tmp_path, tcf_cli):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder\n")
    out = tcf_cli("tcf-perceive", f"input={table_ply}", f"output_dir={blocker / 'out'}")
    assert_words(one_error_line(out, "tcf-perceive"), f"cannot create the run folder {blocker / 'out'}: Not a directory",
                 "give a writable folder with output_dir=DIR")
