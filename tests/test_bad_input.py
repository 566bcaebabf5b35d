"""Bad input, everywhere a user can give it (issue 7, point 1): one CLI test per case.

Each test runs a command the way a user meets the problem (``tcf ...``, ``tcf-perceive
input=...``, ``tcf-plan state=...``, ``tcf-plugins``) and checks the exit code and the one
stderr line ``<prog>: error: <problem> (fix: <what to do>)``: it names the problem and the
fix, and there is no traceback. The two inputs that are repaired instead of rejected (NaN/inf
points, huge clouds) exit 0 with a logged notice. README "When input is wrong" lists the cases.

Library-level checks of the same errors stay with their modules (tests/test_scenes.py,
tests/test_perception.py, tests/test_planning_state.py, tests/test_registry.py); bad stereo
calibration *contents* are tested by plugins/tcf-stereo (test_stereo_unit.py and
test_stereo_cli.py::test_bad_calibration_file_is_one_error_line). Every command here stops
before an episode: ``--cfg job``, a scene that fails validation, ``tcf-perceive`` on a small
file, ``tcf-plan``; each call takes about 1-4 s.
"""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"
STATE = DATA / "thesis_fig_4_32_state.json"

def one_error_line(out, prog: str) -> str:
    """The one error line: non-zero exit, no traceback, last stderr line, names a fix.

    Log lines of the stages that ran may precede it (they go to stderr too), but only one
    line is an error.
    """
    lines = [line for line in out.stderr.strip().splitlines() if line.strip()]
    assert out.returncode != 0, out.stdout + out.stderr
    assert "Traceback" not in out.stderr and "Traceback" not in out.stdout, out.stderr
    assert lines and lines[-1].startswith(f"{prog}: error: "), out.stderr
    assert sum("error:" in line for line in lines) == 1, out.stderr
    assert "(fix: " in lines[-1], lines[-1]
    return lines[-1]


def assert_words(line: str, *words: str) -> None:
    for word in words:
        assert word in line, f"{word!r} not in: {line}"


def write_ply(path: Path, xyz: np.ndarray) -> Path:
    import open3d as o3d

    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(xyz, float)))
    assert o3d.io.write_point_cloud(str(path), pc)
    return path


def table_grid(step: float = 0.004, half: float = 0.3, seed: int = 0) -> np.ndarray:
    """A 0.6 m square table top at z = 0 in world (m), 1 mm noise."""
    g = np.arange(-half, half, step)
    x, y = np.meshgrid(g + 0.6, g)
    z = np.random.default_rng(seed).normal(0.0, 0.001, x.shape)
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def box_points(n: int, seed: int = 1) -> np.ndarray:
    """n points filling a 6 cm box on the table at (0.58, 0), from 12 mm up (above the table band) (m)."""
    return np.random.default_rng(seed).uniform([0.55, -0.03, 0.012], [0.61, 0.03, 0.06], (n, 3))


def perceive(tcf_cli, path: Path, tmp_path: Path, *args: str):
    return tcf_cli("tcf-perceive", f"input={path}", f"output_dir={tmp_path / 'out'}", *args)


# --- unknown plugin names and config keys, wrong types (composition only: --cfg job) ------------


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["tcf", "robot=does_not_exist"], ["unknown robot 'does_not_exist'", "available: pybullet", "robot=NAME"]),
        (["tcf", "scene=nope"], ["unknown scene option 'nope'", "thesis_fig_4_32", "scene=NAME"]),
        (["tcf-perceive", "segmenter=nope"], ["unknown segmenter 'nope'", "lccp", "segmenter=NAME"]),
        (["tcf-plan", "planner=nope"], ["unknown planner 'nope'", "fast_downward", "planner=NAME"]),
    ],
    ids=["robot", "scene-preset", "segmenter", "planner"],
)
def test_unknown_plugin_name_lists_the_choices(argv, words, tcf_cli):
    line = one_error_line(tcf_cli(argv[0], *argv[1:], "--cfg", "job"), argv[0])
    assert_words(line, *words)


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["tcf", "sensor.fov_degs=60"], ["fov_degs", "plugin sensor/kinect", "valid keys are", "fov_deg,"]),
        (["tcf", "loop.max_iteration=1"], ["max_iteration", "did you mean loop.max_iterations?", "valid keys of loop"]),
        (["tcf", "perception.max_point=1"], ["did you mean perception.max_points?", "valid keys of perception"]),
        (["tcf", "bogus=1"], ["'bogus'", "valid keys of the top level are seed, sensor"]),
        (["tcf-perceive", "input.fil=x.ply"], ["did you mean input.file?", "file, frame, extrinsics"]),
        (["tcf-plan", "planner=fast_downward", "planner.bogus=1"],
         ["bogus", "plugin planner/fast_downward", "valid keys are name, search, grounded"]),
    ],
    ids=["plugin-key", "loop-key", "perception-key", "top-level-key", "perceive-input-key", "planner-key"],
)
def test_unknown_config_key_lists_the_valid_keys(argv, words, tcf_cli):
    line = one_error_line(tcf_cli(argv[0], *argv[1:], "--cfg", "job"), argv[0])
    assert_words(line, "bad override", *words)


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["tcf", "sensor.fov_deg=abc"], ["'abc'", "key sensor.fov_deg of plugin sensor/kinect", "e.g. sensor.fov_deg=58.5"]),
        (["tcf", "perception.max_points=many"], ["'many'", "Integer", "e.g. perception.max_points=100000"]),
        (["tcf", "seed=abc"], ["'abc'", "key seed", "e.g. seed=0"]),
        (["tcf", "scene.objects=3"], ["not a ListConfig", "key scene.objects", "give a value of the key's type"]),
    ],
    ids=["plugin-float", "perception-int", "seed", "scene-list"],
)
def test_wrong_type_in_an_override_names_the_key_and_an_example(argv, words, tcf_cli):
    line = one_error_line(tcf_cli(argv[0], *argv[1:], "--cfg", "job"), argv[0])
    assert_words(line, "bad override", *words)


def test_wrong_value_for_a_plugin_is_one_line(tcf_cli, tmp_path):
    """A value of the right type the backend rejects (checked when it is built)."""
    line = one_error_line(tcf_cli("tcf-plan", f"state={STATE}", "planner.time_limit=0", cwd=tmp_path), "tcf-plan")
    assert_words(line, "time_limit must be positive")


def test_malformed_override_is_one_line(tcf_cli):
    line = one_error_line(tcf_cli("tcf", "planner.search=astar(blind())", "--cfg", "job"), "tcf")
    assert_words(line, "cannot parse override", "quote values")


# --- scene files: missing, unreadable, malformed, and physically impossible ------------------------

SCENE_HEAD = "name: {name}\ngenerator: fixed\nobjects:\n"
BOX = "  - {{name: {name}, shape: box, size: [0.05, 0.05, 0.05], position: [{x}, {y}, {z}]}}\n"


def run_scene(tcf_cli, path: Path, tmp_path: Path):
    # The scene is resolved and validated before the robot backend loads anything.
    return tcf_cli("tcf", f"scene.file={path}", "loop.max_iterations=1", f"hydra.run.dir={tmp_path / 'run'}")


@pytest.mark.parametrize(
    ("case", "words"),
    [
        ("missing", ["scene file not found", "nope.yaml", "check scene.file"]),
        ("directory", ["cannot read scene file", "it is a folder, not a file", "the path of the scene file itself"]),
        ("binary", ["scene file", "is not UTF-8 text: byte 0xff at offset 0 (line 1)", "save the scene file as UTF-8"]),
        ("bad-yaml", ["is not valid YAML at line 2", "fix the YAML syntax"]),
        ("misspelt-key", ["unknown key 'objects[0] (a).sise' (line 4)", "did you mean 'size'?"]),
        ("empty", ["is empty", "objects:"]),
    ],
)
def test_scene_file_missing_unreadable_or_malformed(case, words, tmp_path, tcf_cli):
    path = tmp_path / "nope.yaml"
    if case == "directory":
        path.mkdir()
    elif case == "binary":
        path.write_bytes(b"\xff\xfe\x00objects")
    elif case == "bad-yaml":
        path.write_text("objects: [unclosed\n")
    elif case == "misspelt-key":
        path.write_text("generator: fixed\nobjects:\n  - name: a\n    sise: [0.05, 0.05, 0.05]\n")
    elif case == "empty":
        path.write_text("# nothing\n")
    line = one_error_line(run_scene(tcf_cli, path, tmp_path), "tcf")
    assert_words(line, *words)
    if case != "missing":
        assert str(path) in line


@pytest.mark.parametrize(
    ("boxes", "words"),
    [
        ([("a", 0.5, 0.0, 0.025), ("b", 0.52, 0.0, 0.025)],
         ["'a' and 'b' interpenetrate by 30.0 mm", "move them apart, or stack one on the other"]),
        ([("a", 0.5, 0.0, 0.125)], ["'a' floats", "100.0 mm above", "set its position z to 0.0250"]),
        ([("a", 3.0, 0.0, 0.025)], ["'a' is not inside the table top", "move it onto the table"]),
        ([("a", 0.5, 0.0, 0.0)], ["'a' sinks 25.0 mm into the table top", "set its position z to 0.0250"]),
    ],
    ids=["overlapping", "floating", "outside-the-table", "sunk-into-the-table"],
)
def test_impossible_scene_is_rejected_naming_the_object(boxes, words, tmp_path, tcf_cli):
    path = tmp_path / "bad_scene.yaml"
    path.write_text(SCENE_HEAD.format(name="bad") + "".join(BOX.format(name=n, x=x, y=y, z=z) for n, x, y, z in boxes))
    line = one_error_line(run_scene(tcf_cli, path, tmp_path), "tcf")
    assert_words(line, "scene 'bad'", str(path), "is invalid", *words, "edit the listed items")


# --- point cloud files ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("case", "words"),
    [
        ("missing", ["point cloud file not found", "missing.pcd", "check the path given as input=FILE"]),
        ("corrupt", ["cannot parse point cloud", "broken.ply", "valid, uncorrupted point cloud"]),
        ("suffix", ["unsupported point cloud format .las", "convert it to one of .pcd"]),
        ("npz-no-xyz", ["has no 'xyz' array (it has: points)", "numpy.savez(path, xyz=points)"]),
        ("directory", ["point cloud path is not a file", "give a .pcd, .ply, .xyz or .npz file"]),
    ],
)
def test_cloud_file_missing_or_unreadable(case, words, tmp_path, tcf_cli):
    path = {"missing": tmp_path / "missing.pcd", "corrupt": tmp_path / "broken.ply", "suffix": tmp_path / "scan.las",
            "npz-no-xyz": tmp_path / "cloud.npz", "directory": tmp_path / "folder.ply"}[case]
    if case == "corrupt":
        path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nend_header\n\x00\x01")
    elif case == "suffix":
        path.write_bytes(b"LASF")
    elif case == "npz-no-xyz":
        np.savez(path, points=np.zeros((10, 3)))
    elif case == "directory":
        path.mkdir()
    line = one_error_line(perceive(tcf_cli, path, tmp_path), "tcf-perceive")
    assert_words(line, *words)


def test_missing_extrinsics_file(tmp_path, tcf_cli):
    path = write_ply(tmp_path / "cam.ply", table_grid())
    line = one_error_line(
        perceive(tcf_cli, path, tmp_path, "input.frame=camera", f"input.extrinsics={tmp_path / 'T.npy'}"),
        "tcf-perceive",
    )
    assert_words(line, "extrinsics file not found", "T.npy", "4x4 .npy or .txt matrix")


# --- point cloud contents -------------------------------------------------------------------------

@pytest.mark.parametrize("fmt", ["npz", "ply"])
@pytest.mark.segmenters
@pytest.mark.coal
def test_empty_cloud(fmt, tmp_path, tcf_cli):
    path = tmp_path / f"empty.{fmt}"
    if fmt == "npz":
        np.savez(path, xyz=np.zeros((0, 3)))
    else:
        path.write_text("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n")
    line = one_error_line(perceive(tcf_cli, path, tmp_path), "tcf-perceive")
    assert_words(line, "the point cloud is empty (0 points)", "check the sensor capture or the cloud file")


@pytest.mark.parametrize("bad", [np.nan, -np.inf], ids=["nan", "-inf"])
@pytest.mark.segmenters
@pytest.mark.coal
def test_cloud_of_only_nan_or_inf(bad, tmp_path, tcf_cli):
    path = tmp_path / "invalid.npz"
    np.savez(path, xyz=np.full((120, 3), bad))
    line = one_error_line(perceive(tcf_cli, path, tmp_path), "tcf-perceive")
    assert_words(line, "all 120 points of the cloud are NaN or infinite", "within its working range")


@pytest.mark.segmenters
@pytest.mark.coal
def test_nan_and_inf_points_are_dropped_with_a_notice(tmp_path, tcf_cli):
    xyz = np.vstack([table_grid(), box_points(3000)])
    xyz[::10] = np.nan
    xyz[5::10, 2] = np.inf
    np.savez(tmp_path / "holes.npz", xyz=xyz)
    out = perceive(tcf_cli, tmp_path / "holes.npz", tmp_path)
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and "error:" not in out.stderr
    n_bad = len(xyz[::10]) + len(xyz[5::10])
    assert f"{n_bad} of {len(xyz)} points are NaN or infinite: ignored (label -1 in labels.npy)" in out.stderr
    labels = np.load(tmp_path / "out" / "labels.npy")
    assert labels.shape == (len(xyz),) and (labels[::10] == -1).all() and (labels[5::10] == -1).all()
    assert out.result["objects"] == 1


@pytest.mark.parametrize(
    ("case", "words"),
    [
        ("no-plane", ["no table plane", "the table is not the dominant surface in view", "min_plane_fraction"]),
        ("table-not-dominant", ["no table plane", "% of 62500 valid points", "perception.min_plane_fraction=0.1): the table is "
                                "not the dominant surface", "check that the table is in the sensor's view"]),
        ("wall-not-table", ["the largest plane", "is tilted 90 deg from world +z",
                            "perception.max_table_tilt_deg=30", "not the dominant surface",
                            "crop the cloud to the table", "input.extrinsics"]),
    ],
)
@pytest.mark.segmenters
@pytest.mark.coal
def test_cloud_without_a_dominant_table(case, words, tmp_path, tcf_cli):
    rng = np.random.default_rng(0)
    if case == "no-plane":  # a blob of points, no plane at all
        xyz = rng.normal(0.0, 0.2, (5000, 3)) + [0.6, 0.0, 0.3]
    elif case == "table-not-dominant":  # a small table in a big cloud of clutter
        xyz = np.vstack([table_grid(half=0.1), rng.uniform([0.0, -1.0, 0.05], [1.2, 1.0, 1.5], (60_000, 3))])
    else:  # a wall (x = 1 m) with 40 times the table's points
        g = np.arange(-0.5, 0.5, 0.004)
        y, z = np.meshgrid(g, g + 0.5)
        wall = np.column_stack([1.0 + rng.normal(0.0, 0.001, y.size), y.ravel(), z.ravel()])
        xyz = np.vstack([wall, table_grid(half=0.05)])
    path = tmp_path / "cloud.npz"
    np.savez(path, xyz=xyz)
    line = one_error_line(perceive(tcf_cli, path, tmp_path), "tcf-perceive")
    assert_words(line, *words)


@pytest.mark.segmenters
@pytest.mark.coal
def test_millimetre_cloud_is_detected(tmp_path, tcf_cli):
    path = write_ply(tmp_path / "mm.ply", np.vstack([table_grid(), box_points(3000)]) * 1000.0)
    line = one_error_line(perceive(tcf_cli, path, tmp_path), "tcf-perceive")
    assert_words(line, "looks like millimetres", "scale the cloud by 0.001 to metres")


@pytest.mark.segmenters
@pytest.mark.coal
def test_huge_cloud_is_downsampled_with_a_notice(tmp_path, tcf_cli):
    """Over perception.max_points tabletop points (default 100000) perception works on voxels."""
    xyz = np.vstack([table_grid(), box_points(120_000)])
    np.savez(tmp_path / "huge.npz", xyz=xyz)
    out = perceive(tcf_cli, tmp_path / "huge.npz", tmp_path)
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and "error:" not in out.stderr
    notice = next(line for line in out.stderr.splitlines() if "voxel-downsampled" in line)
    assert_words(notice, "tabletop points > perception.max_points 100000", "0.0030 m")
    labels = np.load(tmp_path / "out" / "labels.npy")
    # Every input point still has a label: a voxel's points take its representative's (the
    # statistical outlier filter drops ~14 % of a filled box's points, as without downsampling).
    assert labels.shape == (len(xyz),) and (labels[-120_000:] == 1).mean() > 0.8
    assert out.result["objects"] == 1


@pytest.mark.segmenters
@pytest.mark.coal
def test_cloud_over_the_input_budget_is_downsampled_with_a_notice(tmp_path, tcf_cli):
    """Over perception.max_input_points finite points (default 2M) the whole cloud goes on as voxels.

    A 2M-point file is slow to write in a test, so the budget is lowered to 20000 here.
    """
    xyz = np.vstack([table_grid(step=0.002), box_points(5000)])  # 90000 table + 5000 box points
    xyz[:100] = np.nan
    np.savez(tmp_path / "scan.npz", xyz=xyz)
    out = perceive(tcf_cli, tmp_path / "scan.npz", tmp_path, "perception.max_input_points=20000")
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and "error:" not in out.stderr
    notice = next(line for line in out.stderr.splitlines() if "max_input_points" in line)
    assert_words(notice, f"{len(xyz) - 100} points > perception.max_input_points 20000", "voxel-downsampled at 0.0030 m")
    labels = np.load(tmp_path / "out" / "labels.npy")
    assert labels.shape == (len(xyz),) and (labels[:100] == -1).all()
    assert (labels[100:-5000] == 0).mean() > 0.95 and (labels[-5000:] == 1).mean() > 0.8
    assert out.result["objects"] == 1 and out.result["table_inliers"] == int((labels == 0).sum())


# --- stereo calibration files (their contents: plugins/tcf-stereo tests) -------------------------


@pytest.mark.stereo
@pytest.mark.pybullet
@pytest.mark.parametrize("case", ["no-folder", "no-intrinsics"])
def test_missing_calibration_files(case, tmp_path, tcf_cli):
    pytest.importorskip("tcf_stereo")
    folder = tmp_path / "rig"
    if case == "no-intrinsics":
        folder.mkdir()
    out = tcf_cli("tcf-perceive", "sensor=stereo", f"sensor.calibration={folder}", f"output_dir={tmp_path / 'out'}")
    line = one_error_line(out, "tcf-perceive")
    what = f"stereo calibration folder {folder} does not exist" if case == "no-folder" else \
        f"stereo calibration file {folder / 'intrinsics.yaml'} does not exist"
    assert_words(line, what, f"tcf-calibrate sensor=stereo output_dir={folder}", "sensor.calibration=null")


# --- tcf-plan state files -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (None, ["not found", "give an existing JSON file with state=PATH"]),
        ('{"objects": ["o0"], "facts": ["(on o0 o1)"', ["is not valid JSON", "line 1", "fix the JSON syntax"]),
        ('{"object": ["o0"]}', ["unknown key(s) 'object'", "valid keys are objects, facts"]),
        ('{"objects": ["o0"], "facts": ["(on o0 o9)"]}',
         ["fact (on o0 o9): unknown object 'o9'", "add 'o9' to objects or use one of o0"]),
        ('{"objects": ["o0"], "goal": ["o4"]}', ["goal object 'o4' is not one of the objects", "a subset of o0"]),
        ('{"objects": ["o0"], "push_costs": {"o5 dir1": 3}}', ["push cost 'o5 dir1': unknown object 'o5'", "use one of o0"]),
        ('{"objects": ["o0"], "push_costs": {"o0 dir1": 0}}', ["push cost 'o0 dir1': 0 is not positive", "integers >= 1"]),
        ('{"objects": ["o0", "o1"], "facts": ["on o0 o1"]}', ["malformed fact 'on o0 o1'", "one parenthesised atom"]),
        ('{"objects": ["o0", "o1"], "facts": ["(on o0)"]}', ["fact (on o0): on takes 2 argument(s), got 1", "(on ?o ?o)"]),
        ('{"objects": ["o0", "o1"], "facts": ["(sits o0 o1)"]}', ["unknown predicate 'sits'", "use one of removed, on"]),
        ('{"objects": ["o0", "o1"], "facts": ["(block_push o0 o1 dir7)"]}', ["'dir7' is not a direction", "dir1, dir2"]),
        ('{"objects": ["o0", "o1"], "facts": [["on", "o0", "o1"]]}', ["is not a string", 'strings like "(on o0 o1)"']),
        ('{"objects": ["o0", "o1"], "facts": "(on o0 o1)"}', ["key 'facts' is not a list", '"facts": ["(on o0 o1)"']),
        ('{"objects": ["o0", "o1"], "facts": ["(on o0 o0)"]}', ["relates o0 to itself", "drop it"]),
    ],
    ids=["missing", "not-json", "unknown-key", "fact-unknown-object",
         "goal-unknown-object", "cost-unknown-object", "cost-not-positive", "fact-no-parentheses", "fact-arity",
         "fact-unknown-predicate", "fact-bad-direction", "fact-not-a-string", "facts-not-a-list", "fact-self"],
)
def test_bad_state_file_names_the_file_the_fact_and_the_fix(text, words, tmp_path, tcf_cli):
    """Unknown objects and malformed facts (the other schema errors: tests/test_planning_state.py)."""
    path = tmp_path / "state.json"
    if text is not None:
        path.write_text(text)
    out = tcf_cli("tcf-plan", f"state={path}", f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    line = one_error_line(out, "tcf-plan")
    assert_words(line, f"state file '{path}'", *words)
    assert out.stdout.strip() == ""  # no JSON result line for a failed run


def test_no_state_file_given(tmp_path, tcf_cli):
    line = one_error_line(tcf_cli("tcf-plan", cwd=tmp_path), "tcf-plan")
    assert_words(line, "no state file given", "tcf-plan state=FILE.json")


# --- plugins whose import raises ------------------------------------------------------------------


def fake_distribution(folder: Path, entry: str, modules: dict[str, str]) -> Path:
    """A fake installed distribution ``tcf-<entry>-plugin`` with entry point ``entry`` and modules."""
    dist = folder / f"tcf_{entry}_plugin-0.3.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text(f"Metadata-Version: 2.1\nName: tcf-{entry}-plugin\nVersion: 0.3\n")
    (dist / "entry_points.txt").write_text(f"[tcf]\n{entry} = tcf_{entry}_plugin\n")
    for name, source in modules.items():
        (folder / f"{name}.py").write_text(textwrap.dedent(source))
    return folder


@pytest.fixture
def broken_site(tmp_path) -> dict[str, str]:
    """Two broken plugins: one whose entry module raises, one whose backend module raises."""
    fake_distribution(tmp_path, "broken", {"tcf_broken_plugin": "raise RuntimeError('libfancy.so: cannot open')\n"})
    fake_distribution(tmp_path, "lazy", {
        "tcf_lazy_plugin": """
            from dataclasses import dataclass
            from tcf.hookspecs import hookimpl

            @dataclass
            class LazyConfig:
                name: str = "lazy"

            @hookimpl
            def tcf_register_backends(registry):
                registry.add("planner", "lazy", factory="tcf_lazy_engine:create", config=LazyConfig)
        """,
        "tcf_lazy_engine": "raise OSError('liblazy.so.2: cannot open shared object file')\n",
    })
    return {"PYTHONPATH": str(tmp_path)}


def test_tcf_plugins_lists_broken_plugins_with_their_error(broken_site, tcf_cli):
    out = tcf_cli("tcf-plugins", env=broken_site)
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    rows = {(r["kind"], r["name"]): r for r in out.result["plugins"]}
    assert rows[("robot", "pybullet")]["available"] and rows[("sensor", "kinect")]["available"]  # the others work
    assert rows[("robot", "pybullet")]["distribution"] == "tcf-pybullet"
    broken, lazy = rows[("?", "broken")], rows[("planner", "lazy")]
    assert not broken["available"] and broken["error"] == "RuntimeError: libfancy.so: cannot open"
    assert broken["distribution"] == "tcf-broken-plugin"
    assert not lazy["available"] and "OSError: liblazy.so.2" in lazy["error"]
    assert "unavailable: RuntimeError: libfancy.so: cannot open" in out.stdout


def test_selecting_a_plugin_whose_import_raises(broken_site, tcf_cli):
    line = one_error_line(tcf_cli("tcf", "robot=broken", "--cfg", "job", env=broken_site), "tcf")
    assert_words(line, "robot plugin 'broken' (distribution tcf-broken-plugin) failed to load",
                 "RuntimeError: libfancy.so: cannot open", "fix tcf-broken-plugin", "`tcf-plugins`",
                 "choose an available robot: pybullet")


def test_selecting_a_backend_whose_module_raises(broken_site, tmp_path, tcf_cli):
    out = tcf_cli("tcf-plan", f"state={STATE}", "planner=lazy", f"hydra.run.dir={tmp_path / 'run'}", env=broken_site)
    line = one_error_line(out, "tcf-plan")
    assert_words(line, "planner backend 'lazy': importing tcf_lazy_engine raised OSError: liblazy.so.2",
                 "fix or reinstall tcf-lazy-plugin", "choose another planner with planner=NAME")



# --- the library's typed errors behind the lines above -------------------------------------------


def test_library_raises_typed_errors(tmp_path, monkeypatch):
    from tcf.errors import ConfigError, InputFileError, PluginUnavailableError, TcfError
    from tcf.perception import NoPlaneError, TableNotDominantError, extract_tabletop
    from tcf.registry import discover

    g = np.arange(-0.5, 0.5, 0.01)
    y, z = np.meshgrid(g, g)
    wall = np.column_stack([np.ones(y.size), y.ravel(), z.ravel()])
    with pytest.raises(TableNotDominantError, match="tilted 90 deg from world") as info:
        extract_tabletop(wall)
    assert isinstance(info.value, NoPlaneError) and isinstance(info.value, TcfError)
    assert "max_table_tilt_deg" in info.value.fix
    extract_tabletop(wall, frame="camera")  # no known up: a camera-frame cloud is not checked
    with pytest.raises(TableNotDominantError, match=r"from up \[1.0, 0.0, 0.0\]"):
        extract_tabletop(np.column_stack([z.ravel(), y.ravel(), np.ones(y.size)]), frame="camera", up=[1, 0, 0])

    with pytest.raises(InputFileError, match="not found"):
        from tcf.cloud_io import load_cloud

        load_cloud(tmp_path / "none.ply")

    fake_distribution(tmp_path, "lazy", {
        "tcf_lazy_plugin": "from dataclasses import dataclass\nfrom tcf.hookspecs import hookimpl\n\n"
                           "@dataclass\nclass LazyConfig:\n    name: str = 'lazy'\n\n"
                           "@hookimpl\ndef tcf_register_backends(registry):\n"
                           "    registry.add('planner', 'lazy', factory='tcf_lazy_engine:create', config=LazyConfig)\n",
        "tcf_lazy_engine": "raise RuntimeError('engine exploded')\n",
    })
    monkeypatch.syspath_prepend(str(tmp_path))
    registry = discover(autoload=True, extra=[])
    with pytest.raises(PluginUnavailableError, match="importing tcf_lazy_engine raised RuntimeError: engine exploded"):
        registry.create("planner", {"name": "lazy"})
    with pytest.raises(ConfigError, match="Key 'bogus' not in 'NativeConfig'") as bad_key:
        registry.create("planner", {"name": "native", "bogus": 1})
    assert "name, time_limit" in bad_key.value.fix


def test_input_budget_keeps_every_array_over_the_input_rows():
    """The loop indexes the capture with tabletop.table_mask: after the input downsample it still can."""
    from tcf.cloud import PointCloud
    from tcf.perception import PerceptionConfig, perceive

    from test_perception import DbscanSegmenter  # tests/ is on sys.path under pytest

    xyz = np.vstack([table_grid(step=0.003), box_points(4000)])
    xyz[::50] = np.nan
    full = perceive(PointCloud(xyz), DbscanSegmenter(), PerceptionConfig(), seed=0)
    small = perceive(PointCloud(xyz), DbscanSegmenter(), PerceptionConfig(max_input_points=10_000), seed=0)
    assert "input_downsample" in small.timings and "input_downsample" not in full.timings
    n = len(xyz)
    top = small.tabletop
    assert small.labels.shape == top.table_mask.shape == top.object_mask.shape == top.finite_mask.shape == (n,)
    assert (small.labels[::50] == -1).all() and not top.finite_mask[::50].any()
    assert ((small.labels == 0) == top.table_mask).all()
    assert small.segment_indices.max() < n and np.isfinite(xyz[small.segment_indices]).all()
    assert len(small.objects) == len(full.objects) == 1
    assert (small.labels == full.labels).mean() > 0.95
