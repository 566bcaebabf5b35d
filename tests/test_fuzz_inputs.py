"""Fuzzing the readers of user files (issue 21, point 7): state files, scene files, point clouds.

Each test takes a valid file, applies random mutations (truncation, byte changes, lines
dropped or doubled, NaN / inf / huge / negative numbers, wrong types, header lies) and reads
the result with the library's reader. The only acceptable outcomes are a result or the
reader's typed one-line error (``StateFileError``, ``SceneError``, ``InputFileError``: a
:class:`tcf.errors.TcfError` whose ``one_line()`` has no line break and names a fix); any
other exception is a raw error a user would see as a traceback. Hypothesis runs derandomized
(the same examples on every machine and run) with a bounded example count and a per-example
deadline (a hang fails).
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tcf.errors import TcfError

FUZZ = settings(max_examples=150, deadline=5000, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

TOKENS = [b"nan", b"NaN", b"inf", b"-inf", b"1e308", b"1e30", b"-1", b"0", b"[]", b"{}", b"null", b'"x"', b"true",
          b"\xff\xfe", b"\x00", b"[[[[[[", b"&a", b"*a", b"'", b'"', b":", b"- ", b"\n", b"    "]


@st.composite
def mutated(draw, base: bytes) -> bytes:
    """``base`` with 1-4 mutations: truncate, replace a span by a token or random bytes, drop or double a line."""
    data = base
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["truncate", "token", "bytes", "drop_line", "double_line"]))
        n = len(data)
        if n == 0:
            break
        i = draw(st.integers(0, n - 1))
        if op == "truncate":
            data = data[:i]
        elif op in ("token", "bytes"):
            j = min(n, i + draw(st.integers(0, 8)))
            new = draw(st.sampled_from(TOKENS)) if op == "token" else draw(st.binary(min_size=1, max_size=6))
            data = data[:i] + new + data[j:]
        else:
            lines = data.split(b"\n")
            k = draw(st.integers(0, len(lines) - 1))
            lines[k:k + 1] = [] if op == "drop_line" else [lines[k], lines[k]]
            data = b"\n".join(lines)
    return data


def assert_one_line(exc: TcfError) -> None:
    line = exc.one_line()
    assert "\n" not in line and "(fix: " in line, line


def write(tmp: Path, name: str, data: bytes) -> Path:
    path = tmp / name
    path.write_bytes(data)
    return path


def read_or_one_line(read, error: type[TcfError], name: str, data: bytes):  # type: ignore[no-untyped-def]
    """``read(path)`` of ``data`` written as ``name``: its result, or None after checking that the
    reader raised ``error`` with one line naming a fix (any other exception fails the test)."""
    with tempfile.TemporaryDirectory() as tmp:
        try:
            return read(write(Path(tmp), name, data))
        except error as exc:
            assert_one_line(exc)
            return None


# --- state files ------------------------------------------------------------------------------------

STATE = json.dumps({
    "objects": ["o0", "o1", "o2"],
    "facts": ["(on o0 o1)", "(block_grasp o1 o0)", "(block_push o2 o0 dir2)", "(ik_unfeasible_grasp o2)"],
    "push_costs": {"o0 dir1": 75, "o2 dir3": 4},
    "goal": ["o0", "o2"],
}, indent=1).encode()


@FUZZ
@given(data=mutated(STATE))
def test_state_file_reader_answers_or_says_one_line(data):
    from tcf.planning.errors import StateFileError
    from tcf.planning.state import load_state

    state = read_or_one_line(load_state, StateFileError, "s.json", data)
    assert state is None or state.objects


WEIRD = st.one_of(
    st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e308, -1, 0, 1.5, "", "o0", "(on o0 o0)", None, True,
                     [], {}, ["o0", "o0"], {"o0 dir1": float("nan")}, "(block_push o0 o1 dir9)", "O0", "o-1"]),
    st.integers(-10**20, 10**20), st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
    st.lists(st.text(max_size=6), max_size=4),
)


@st.composite
def mutated_tree(draw, base):  # type: ignore[no-untyped-def]
    """A copy of the JSON-like ``base`` with 1-3 values (or keys) replaced by :data:`WEIRD` ones:
    valid syntax, wrong types and values, so the validation behind the parser is reached."""
    import copy

    tree = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        node, path = tree, []
        while isinstance(node, (dict, list)) and node and draw(st.booleans()):
            key = draw(st.sampled_from(sorted(node) if isinstance(node, dict) else list(range(len(node)))))
            path.append((node, key))
            node = node[key]
        if not path:
            if isinstance(tree, dict):
                tree[draw(st.sampled_from(["objects", "facts", "push_costs", "goal", "costs", "actions", "x"]))] = draw(WEIRD)
            continue
        parent, key = path[-1]
        if isinstance(parent, dict) and draw(st.booleans()):
            parent[draw(st.text(max_size=6))] = parent.pop(key)  # a renamed key
        else:
            parent[key] = draw(WEIRD)
    return tree


@FUZZ
@given(tree=mutated_tree(json.loads(STATE)))
def test_state_file_validation_answers_or_says_one_line(tree):
    from tcf.planning.errors import StateFileError
    from tcf.planning.state import load_state

    read_or_one_line(load_state, StateFileError, "s.json", json.dumps(tree).encode())  # NaN as Python writes it


# --- scene files ------------------------------------------------------------------------------------

SCENE = b"""name: fuzz
generator: fixed
table: {size: [0.8, 1.0], center: [0.65, 0.0], height: 0.0}
objects:
  - {name: a, shape: box, size: [0.05, 0.05, 0.05], position: [0.5, 0.0, 0.025], mass: 0.2, friction: 0.8}
  - {name: b, shape: cylinder, size: [0.04, 0.04, 0.08], position: [0.6, 0.15, 0.04], color: [1, 0, 0, 1]}
  - name: c
    shape: box
    size: [0.03, 0.06, 0.04]
    position: [0.7, -0.1, 0.02]
    rpy: [0, 0, 0.5]
"""


@FUZZ
@given(data=mutated(SCENE))
def test_scene_file_validator_answers_or_says_one_line(data):
    from tcf.errors import SceneError
    from tcf.scenes import load_scene_file

    scene = read_or_one_line(lambda path: load_scene_file(path, seed=0), SceneError, "s.yaml", data)
    assert scene is None or scene.objects is not None


# --- point clouds -----------------------------------------------------------------------------------


def _cloud_bases() -> dict[str, bytes]:
    """Small valid clouds of each format (a 10 x 10 grid on z = 0 plus a few points above, m)."""
    import open3d as o3d

    g = np.linspace(0.3, 0.7, 10)
    x, y = np.meshgrid(g, g - 0.5)
    xyz = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    xyz = np.vstack([xyz, [[0.5, 0.0, 0.03], [0.52, 0.01, 0.04]]])
    out: dict[str, bytes] = {}
    with tempfile.TemporaryDirectory() as tmp:
        pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz))
        pc.colors = o3d.utility.Vector3dVector(np.full_like(xyz, 0.5))
        for name, ascii_ in (("a.pcd", True), ("b.pcd", False), ("a.ply", True), ("c.xyz", True)):
            path = Path(tmp) / name
            assert o3d.io.write_point_cloud(str(path), pc, write_ascii=ascii_)
            out[("ascii_" if ascii_ and name.endswith(".pcd") else "") + name] = path.read_bytes()
        np.savez(Path(tmp) / "c.npz", xyz=xyz, rgb=np.full_like(xyz, 0.5))
        out["c.npz"] = (Path(tmp) / "c.npz").read_bytes()
    return out


CLOUDS = _cloud_bases()


@FUZZ
@given(tree=st.deferred(lambda: mutated_tree(_scene_tree())))
def test_scene_validation_answers_or_says_one_line(tree):
    import yaml

    from tcf.errors import SceneError
    from tcf.scenes import load_scene_file

    read_or_one_line(lambda path: load_scene_file(path, seed=0), SceneError, "s.yaml", yaml.safe_dump(tree).encode())


def _scene_tree():  # type: ignore[no-untyped-def]
    import yaml

    return yaml.safe_load(SCENE)


HEADER_WORDS = [b"POINTS", b"WIDTH", b"HEIGHT", b"SIZE", b"COUNT", b"TYPE", b"FIELDS", b"DATA"]


@FUZZ
@given(name=st.sampled_from(["ascii_a.pcd", "b.pcd"]), word=st.sampled_from(HEADER_WORDS),
       value=st.sampled_from([b"0", b"1", b"-5", b"51", b"204", b"1000000000", b"x", b"", b"4 4", b"F F", b"binary",
                              b"binary_compressed", b"ascii", b"x y", b"8 8 8"]))
def test_pcd_header_lies_answer_or_say_one_line(name, word, value):
    """A header that lies (one keyword's values replaced) gives the right cloud or one line."""
    from tcf.cloud_io import load_cloud

    lines = CLOUDS[name].split(b"\n")
    lines = [(word + b" " + value) if line.split(b" ")[0] == word else line for line in lines]
    cloud = read_or_one_line(load_cloud, TcfError, "c.pcd", b"\n".join(lines))
    assert cloud is None or len(cloud.xyz) == 102  # what the file holds, never a part or invented points


@pytest.mark.parametrize("name", sorted(CLOUDS))
def test_cloud_readers_answer_or_say_one_line(name):
    from tcf.cloud_io import load_cloud

    suffix = Path(name).suffix

    @FUZZ
    @given(data=mutated(CLOUDS[name]))
    def run(data):
        cloud = read_or_one_line(load_cloud, TcfError, "c" + suffix, data)
        assert cloud is None or (cloud.xyz.ndim == 2 and cloud.xyz.shape[1] == 3)

    run()
