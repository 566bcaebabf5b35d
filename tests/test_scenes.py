"""Scenes: resolution, file loading, validation, the seeded clutter generator, the thesis presets."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf

from tcf.errors import SceneError
from tcf.evaluation.resting import resting_on
from tcf.scenes import (
    BinSpec,
    ClutterSpec,
    ObjectSpec,
    SceneConfig,
    SceneSpec,
    TableSpec,
    generate_clutter,
    load_scene_file,
    resolve_scene,
    scene_to_dict,
    validate_scene,
    write_scene,
)
from tcf.scenes.clutter import PALETTE, plan_counts
from tcf.scenes.resolve import object_gaps, object_prism

CONF_SCENE = Path(__file__).resolve().parents[1] / "conf" / "scene"
THESIS_SCENES = ("thesis_fig_4_31", "thesis_fig_4_32", "thesis_fig_3_3")


def preset(name: str, **overrides) -> SceneSpec:
    """A conf/scene preset merged onto the SceneConfig schema (its Hydra defaults dropped), resolved."""
    data = yaml.safe_load((CONF_SCENE / f"{name}.yaml").read_text())
    assert data.pop("defaults") == ["base", "_self_"]
    cfg = OmegaConf.merge(OmegaConf.structured(SceneConfig), data, overrides)
    return resolve_scene(cfg)


def box(name: str, x: float, y: float, size=(0.1, 0.05, 0.06), z: float | None = None, yaw: float = 0.0, **kw):
    z = size[2] / 2 if z is None else z
    return ObjectSpec(name=name, size=list(size), position=[x, y, z], rpy=[0.0, 0.0, yaw], **kw)


def scene(*objects: ObjectSpec) -> SceneSpec:
    return SceneSpec("test", TableSpec(), BinSpec(), list(objects))


def clutter(n: int, seed: int, **params) -> SceneSpec:
    return scene(*generate_clutter(n, seed, ClutterSpec(**params), TableSpec()))


# --- the generator ------------------------------------------------------------------------------


def test_same_seed_same_scene_and_different_seeds_differ():
    a, b = generate_clutter(8, 7, ClutterSpec(), TableSpec()), generate_clutter(8, 7, ClutterSpec(), TableSpec())
    assert a == b
    others = [generate_clutter(8, s, ClutterSpec(), TableSpec()) for s in (8, 9, 10)]
    assert all(o != a for o in others)
    assert len({tuple(tuple(o.position) for o in objs) for objs in others}) == 3


@pytest.mark.parametrize("n", [1, 3, 5, 8, 10, 12])
def test_clutter_is_valid_within_ranges_and_inside_region(n):
    params = ClutterSpec()
    lo, hi = np.array(params.region_min), np.array(params.region_max)
    for seed in range(30):
        spec = clutter(n, seed)
        validate_scene(spec)  # raises on overlap, floating, outside the table
        assert [o.name for o in spec.objects] == [f"obj{i}" for i in range(n)]
        assert len({tuple(o.color) for o in spec.objects}) == n  # distinct palette colours
        for obj in spec.objects:
            width, length, height = min(obj.size[:2]), max(obj.size[:2]), obj.size[2]
            assert params.width_range[0] - 1e-9 <= width <= params.width_range[1] + 1e-9, obj
            assert height >= params.height_range[0] - 1e-9 and height <= params.height_range[1] + 1e-9, obj
            if obj.shape == "cylinder":
                assert obj.size[0] == obj.size[1]
            else:
                assert obj.shape == "box" and obj.size[0] >= obj.size[1]  # size[0] is the length (dir1)
                assert length <= params.length_range[1] + 1e-9
            fmin, fmax = object_prism(obj).bounds()
            assert np.all(fmin >= lo - 1e-9) and np.all(fmax <= hi + 1e-9), obj
            volume = np.prod(obj.size) if obj.shape == "box" else math.pi * (obj.size[0] / 2) ** 2 * obj.size[2]
            assert 395 <= obj.mass / volume <= 705


def test_stacks_present_and_box_on_larger_box():
    for n in (2, 3, 5, 8, 12):
        for seed in range(10):
            spec = clutter(n, seed, min_stacks=1)
            on = resting_on(spec)
            tops = [name for name, below in on.items() if below]
            assert len(tops) == plan_counts(n, ClutterSpec(min_stacks=1))[0] >= 1
            by_name = {o.name: o for o in spec.objects}
            for top in tops:
                (base,) = on[top]
                t, b = by_name[top], by_name[base]
                assert t.shape == "box" and b.shape == "box"  # never a cylinder underneath
                assert t.size[1] <= b.size[1] + 0.006 and t.size[0] <= b.size[0] + 1e-9
                # centred-ish: the top's centre is well inside the base's footprint
                assert object_prism(b).contains(np.array(t.position[:2])[None], margin=0.005)[0]


def test_touching_pairs_block_grasps():
    params = ClutterSpec()
    for n in (2, 5, 8, 12):
        for seed in range(10):
            spec = clutter(n, seed)
            gaps = object_gaps(spec)
            close = [pair for pair, g in gaps.items() if g <= params.touching_gap_range[1] + 1e-4]
            assert close, f"no touching pair for n={n} seed={seed}"
            assert min(gaps.values()) >= -1e-4  # touching, never interpenetrating
    # The default scene: 5 objects, one stack and two blocked pairs.
    assert plan_counts(5, ClutterSpec(min_stacks=1, cluster_count=2)) == (1, [2, 2])


def test_no_clusters_no_stacks_when_disabled():
    spec = clutter(6, 3, cluster_count=0, stack_fraction=0.0, min_stacks=0)
    validate_scene(spec)
    assert not any(resting_on(spec).values())


def test_generator_reports_an_impossible_request():
    with pytest.raises(SceneError, match="could not place 40 objects") as info:
        generate_clutter(40, 0, ClutterSpec(max_tries=5), TableSpec())
    assert "num_objects" in info.value.fix
    with pytest.raises(SceneError, match="region"):
        generate_clutter(3, 0, ClutterSpec(region_min=[0.1, -0.2], region_max=[0.5, 0.2]), TableSpec())
    with pytest.raises(SceneError, match="touching_gap_range"):
        generate_clutter(3, 0, ClutterSpec(touching_gap_range=[-0.01, 0.01]), TableSpec())


# --- the validator ------------------------------------------------------------------------------


def test_valid_fixed_scene_with_a_stack():
    base = box("base", 0.5, 0.0, size=(0.14, 0.06, 0.05))
    top = box("top", 0.51, 0.0, size=(0.06, 0.04, 0.08), z=0.05 + 0.04)
    neighbour = box("next", 0.5, 0.0555, size=(0.12, 0.05, 0.07))  # 0.5 mm from the base: touching
    validate_scene(scene(base, top, neighbour))
    assert resting_on(scene(base, top, neighbour)) == {"base": [], "top": ["base"], "next": []}


@pytest.mark.parametrize(
    "objects, words",
    [
        ([box("a", 0.5, 0.0), box("b", 0.55, 0.01)], ["'a' and 'b' interpenetrate", "mm"]),
        ([box("a", 0.5, 0.0, z=0.05)], ["'a' floats", "set its position z to 0.0300"]),
        ([box("a", 0.5, 0.0), box("b", 0.5, 0.0, z=0.06 + 0.03 + 0.01)], ["'b' floats", "10.0 mm above"]),
        ([box("a", 0.5, 0.0, z=0.02)], ["'a' sinks 10.0 mm into the table"]),
        ([box("a", 1.04, 0.0)], ["'a' is not inside the table top", "move it onto the table"]),
        ([box("a", 0.5, 0.49, yaw=0.3)], ["'a' is not inside the table top"]),
        ([box("a", 0.5, 0.0, shape="sphere")], ["unknown shape 'sphere'", "box, cylinder, mesh"]),
        ([box("a", 0.5, 0.0, material="glossy")], ["unknown material 'glossy'"]),
        ([box("a", 0.5, 0.0), box("a", 0.7, 0.0)], ["both named 'a'"]),
        ([box("a", 0.5, 0.0, size=(0.1, 0.0, 0.06))], ["size", "must be positive"]),
        ([box("a", 0.5, 0.0, mass=0.0)], ["mass 0.0 must be positive"]),
        ([box("a", 0.5, 0.0, shape="mesh", mesh="nowhere/cube.obj")], ["mesh file not found", "nowhere/cube.obj"]),
        ([box("a", 0.5, 0.0, shape="mesh")], ["shape 'mesh' needs 'mesh:"]),
        (
            [box("a", 0.5, 0.0, size=(0.14, 0.06, 0.05)), box("b", 0.59, 0.0, size=(0.06, 0.04, 0.04), z=0.07)],
            ["'b' would tip over", "'a'"],
        ),
    ],
    ids=[
        "overlap", "floating", "floating-above-object", "sinking", "outside-table", "outside-table-rotated",
        "bad-shape", "bad-material", "duplicate-name", "zero-size", "zero-mass", "missing-mesh", "mesh-without-file",
        "tipping",
    ],
)
def test_validator_catches(objects, words):
    with pytest.raises(SceneError) as info:
        validate_scene(scene(*objects), source="test.yaml")
    message = str(info.value)
    for word in words:
        assert word in message, message
    assert "test.yaml" in message


def test_stacked_cylinder_on_box_and_interpenetrating_cylinders():
    base = box("base", 0.5, 0.0, size=(0.12, 0.07, 0.05))
    cup = ObjectSpec(name="cup", shape="cylinder", size=[0.06, 0.06, 0.08], position=[0.5, 0.0, 0.09])
    validate_scene(scene(base, cup))
    other = ObjectSpec(name="cup2", shape="cylinder", size=[0.06, 0.06, 0.08], position=[0.55, 0.0, 0.04])
    mate = ObjectSpec(name="cup3", shape="cylinder", size=[0.06, 0.06, 0.08], position=[0.59, 0.0, 0.04])
    with pytest.raises(SceneError, match="'cup2' and 'cup3' interpenetrate by 20.0 mm"):
        validate_scene(scene(other, mate))


def test_bin_overlapping_the_table_is_an_error():
    spec = SceneSpec("t", TableSpec(), BinSpec(size=[0.30, 0.30, 0.15]), [])
    with pytest.raises(SceneError, match="bin .* overlaps the table"):
        validate_scene(spec)
    validate_scene(SceneSpec("t", TableSpec(), BinSpec(), []))  # the default bin stands beside the table


def write_cube(path: Path) -> Path:
    """A unit cube mesh (.obj) centred on its origin."""
    corners = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
    path.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners) + "f 1 2 3\n")
    return path


def test_mesh_object_uses_the_mesh_bounds_and_resolves_relative_to_the_file(tmp_path):
    write_cube(tmp_path / "cube.obj")
    data = {
        "name": "meshy",
        "objects": [
            {"name": "m", "shape": "mesh", "mesh": "cube.obj", "size": [0.05, 0.04, 0.06], "position": [0.5, 0.0, 0.03]}
        ],
    }
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump(data))
    spec = load_scene_file(tmp_path / "scene.yaml")
    assert spec.objects[0].mesh == str((tmp_path / "cube.obj").resolve())  # absolute for the robot backend
    fmin, fmax = object_prism(spec.objects[0]).bounds()
    assert np.allclose(fmax - fmin, [0.05, 0.04])
    data["objects"][0]["position"][2] = 0.05  # the scaled cube is 6 cm tall: its bottom is now 2 cm up
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(SceneError, match="'m' floats"):
        load_scene_file(tmp_path / "scene.yaml")


# --- files, resolution, round trip --------------------------------------------------------------


def test_misspelt_key_in_a_file_names_the_key_and_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\nobjcts:\n  - name: a\n")
    with pytest.raises(SceneError) as info:
        load_scene_file(path)
    message = str(info.value)
    assert "'objcts'" in message and str(path) in message and "line 2" in message
    assert "did you mean 'objects'" in message

    path.write_text("name: bad\nobjects:\n  - name: a\n    postion: [0.5, 0.0, 0.03]\n")
    with pytest.raises(SceneError) as info:
        load_scene_file(path)
    message = str(info.value)
    assert "objects[0] (a).postion" in message and "did you mean 'position'" in message and "line 4" in message

    path.write_text("table:\n  heigth: 0.7\n")
    with pytest.raises(SceneError, match=r"unknown key 'table.heigth'.*valid keys of TableSpec"):
        load_scene_file(path)

    path.write_text("objects:\n  - name: a\n    size: [abc, 0.1, 0.1]\n")
    with pytest.raises(SceneError, match=r"bad value for 'objects\[0\] \(a\).size\[0\]'"):
        load_scene_file(path)


def test_missing_unreadable_and_malformed_files_name_the_path(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(SceneError) as info:
        load_scene_file(missing)
    assert str(missing) in str(info.value) and "not found" in str(info.value)

    with pytest.raises(SceneError) as info:
        resolve_scene(OmegaConf.structured(SceneConfig(file="nope.yaml")), base_dir=tmp_path)
    assert str(missing) in str(info.value) and "scene.file" in info.value.fix

    with pytest.raises(SceneError, match="cannot read scene file"):
        load_scene_file(tmp_path)  # a folder

    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - name: a\n   size: [1, 2\n")
    with pytest.raises(SceneError, match=r"bad.yaml is not valid YAML at line \d+"):
        load_scene_file(bad)
    bad.write_text("- just\n- a list\n")
    with pytest.raises(SceneError, match="must hold a mapping"):
        load_scene_file(bad)
    bad.write_text("")
    with pytest.raises(SceneError, match="is empty"):
        load_scene_file(bad)


def test_unknown_generator_lists_the_valid_ones():
    with pytest.raises(SceneError) as info:
        resolve_scene(SceneConfig(generator="clutt"))
    assert "unknown scene generator 'clutt'" in str(info.value) and "fixed, clutter" in str(info.value)
    assert "did you mean 'clutter'" in str(info.value)


def test_clutter_seed_comes_from_the_scene_or_the_top_level_config():
    root = OmegaConf.create({"seed": 4, "scene": OmegaConf.structured(SceneConfig(generator="clutter"))})
    from_root = resolve_scene(root.scene)
    assert from_root.objects == generate_clutter(5, 4, ClutterSpec(), TableSpec())
    assert resolve_scene(SceneConfig(generator="clutter", seed=4)).objects == from_root.objects
    with pytest.raises(SceneError, match="needs a seed") as info:
        resolve_scene(SceneConfig(generator="clutter"))  # '${seed}' with no top-level seed
    assert "scene.seed" in info.value.fix
    with pytest.raises(SceneError, match="generator is 'clutter'"):
        resolve_scene(SceneConfig(generator="clutter", seed=1, objects=[box("a", 0.5, 0.0)]))


def test_plain_mapping_is_validated_against_the_schema():
    spec = resolve_scene({"name": "m", "objects": [{"name": "a", "position": [0.5, 0.0, 0.025]}]})
    assert spec.objects[0].size == [0.05, 0.05, 0.05]
    with pytest.raises(SceneError, match="unknown key 'nmae'"):
        resolve_scene({"nmae": "m"})


def test_round_trip_write_and_load(tmp_path):
    spec = clutter(8, 11, min_stacks=2)
    spec.name = "roundtrip"
    path = write_scene(spec, tmp_path / "out" / "scene.yaml")
    loaded = load_scene_file(path)
    assert loaded == spec
    # scene.file= through resolve_scene, relative to the working directory given as base_dir
    assert resolve_scene(OmegaConf.structured(SceneConfig(file="out/scene.yaml")), base_dir=tmp_path) == spec
    assert scene_to_dict(loaded)["generator"] == "fixed"
    assert "size: [" in path.read_text()  # number lists on one line


def test_round_trip_keeps_mesh_paths_relative_to_the_scene_folder(tmp_path):
    mesh = write_cube(tmp_path / "cube.obj")
    cube = ObjectSpec(name="m", shape="mesh", mesh=str(mesh), size=[0.05, 0.05, 0.05], position=[0.5, 0.0, 0.025])
    spec = scene(cube)
    path = write_scene(spec, tmp_path / "scene.yaml")
    assert yaml.safe_load(path.read_text())["objects"][0]["mesh"] == "cube.obj"
    assert load_scene_file(path).objects[0].mesh == str(mesh.resolve())


# --- the presets and the thesis scenes ----------------------------------------------------------


@pytest.mark.parametrize("name", THESIS_SCENES)
def test_thesis_scene_resolves_and_validates(name):
    spec = preset(name)
    assert spec.name == name
    validate_scene(spec)
    text = (CONF_SCENE / f"{name}.yaml").read_text()
    assert text.startswith("# Thesis Fig.")
    assert load_scene_file(CONF_SCENE / f"{name}.yaml") == spec  # a preset loads as a file too


def _by_name(spec: SceneSpec) -> dict[str, ObjectSpec]:
    return {o.name: o for o in spec.objects}


def test_thesis_fig_4_31_is_o0_on_top_of_o1():
    spec = preset("thesis_fig_4_31")
    assert resting_on(spec) == {"thesis_o1": [], "thesis_o0": ["thesis_o1"]}
    o0, o1 = (object_prism(_by_name(spec)[n]) for n in ("thesis_o0", "thesis_o1"))
    # P_0 lies inside C_{P_1} (o0 occludes part of o1) but P_1 is not inside C_{P_0}.
    assert o1.contains(o0.vertices, margin=0.002).all()
    assert not o0.contains(o1.vertices).any()


def test_thesis_fig_4_32_layout_matches_the_block_push_facts():
    objs = _by_name(preset("thesis_fig_4_32"))
    o0, o1, o2 = (objs[f"thesis_o{i}"] for i in range(3))
    p0, p1, p2 = (object_prism(o) for o in (o0, o1, o2))
    gaps = object_gaps(preset("thesis_fig_4_32"))
    # o0 and o1 side by side, parallel and touching: each blocks the other's grasp and cross pushes.
    assert o0.rpy == o1.rpy and 0.0 < gaps[("thesis_o0", "thesis_o1")] <= 0.012
    # Along o0's dir1 (world +x): o1 spans from 1.5 cm behind o0's centre to 14.5 cm ahead of it,
    # so with a 2 cm palm half-depth and 2 cm clearance o0 needs 2 steps of 3 cm back (0.06 m)
    # or 7 steps forwards (0.21 m) to be graspable.
    x0 = o0.position[0]
    behind, ahead = x0 - p1.bounds()[0][0], p1.bounds()[1][0] - x0
    assert 0.03 < 0.04 + behind <= 0.06 and 0.18 < ahead + 0.04 <= 0.21
    # o2 across both front ends (long axis along y): close to o1's end, within a pushing pose
    # (5 cm + the closed fingers) of o0's end, covering both in y.
    assert abs(abs(o2.rpy[2]) - math.pi / 2) < 1e-9
    assert 0.0 < gaps[("thesis_o1", "thesis_o2")] < 0.03
    assert 0.03 < gaps[("thesis_o0", "thesis_o2")] < 0.06
    assert p2.bounds()[0][1] < min(p0.bounds()[0][1], p1.bounds()[0][1])
    assert p2.bounds()[1][1] > max(p0.bounds()[1][1], p1.bounds()[1][1])
    # after (push o0 dir1) 0.21 m, o0's rear end is > 4 cm (palm + clearance) past o1's centre
    assert x0 + 0.21 - o0.size[0] / 2 - o1.position[0] > 0.04


def test_thesis_fig_3_3_cup_is_out_of_reach_but_on_the_table():
    objs = _by_name(preset("thesis_fig_3_3"))
    reach = {n: math.hypot(*o.position[:2]) for n, o in objs.items()}
    assert reach["white_cup"] > 0.855  # beyond the Panda's arm reach (and its ~0.8 m top-down reach)
    assert reach["black_box"] <= 0.72 and reach["red_box"] <= 0.72
    gaps = object_gaps(preset("thesis_fig_3_3"))
    assert 0.0 < gaps[("black_box", "red_box")] <= 0.012  # the boxes block each other's grasps
    # The cup is 4 cm beyond the boxes' far ends: it blocks their pushes (the swept box away from
    # the robot, the pushing pose 5 cm beyond a box's far end) but its own open-gripper fingers
    # (1 cm outside its rim) stay 2 cm clear of the boxes.
    for name in ("black_box", "red_box"):
        assert 0.03 <= gaps[(name, "white_cup")] < 0.05


@pytest.mark.parametrize("seed", range(10))
def test_default_and_clutter_presets(seed):
    spec = preset("default", seed=seed)
    assert spec.name == "default" and len(spec.objects) == 5
    assert sum(1 for below in resting_on(spec).values() if below) >= 1
    assert min(object_gaps(spec).values()) <= 0.012  # a touching pair: a blocked grasp
    other = preset("clutter", seed=seed)
    assert other.name == "clutter" and len(other.objects) == 6


def test_presets_compose_with_hydra_on_the_base_schema():
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore

    ConfigStore.instance().store(group="scene", name="base", node=SceneConfig)
    with initialize_config_dir(config_dir=str(CONF_SCENE.parent), version_base=None):
        for name in (*THESIS_SCENES, "default", "clutter"):
            cfg = compose(overrides=[f"+scene={name}", "+seed=3"])
            spec = resolve_scene(cfg.scene)
            assert spec.name == name
        with pytest.raises(Exception, match="scene.objcts"):
            compose(overrides=["+scene=thesis_fig_4_32", "scene.objcts=[]", "+seed=0"])


def test_validate_does_not_mutate_and_spec_copies_compare_equal():
    spec = clutter(5, 2, min_stacks=1)
    before = copy.deepcopy(spec)
    validate_scene(spec)
    assert spec == before
    assert len(PALETTE) >= 12
