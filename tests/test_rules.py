"""The `rules` config group: `rules=thesis` is the thesis's literal rules, `rules=tcf` tcf's (the default).

The presets are conf/rules/thesis.yaml and conf/rules/tcf.yaml; docs/rules.md's table lists
the keys where they differ (docs/rules.md says why). World frame, metres.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from tcf.config import CONF_DIR, LoopConfig, register_configs
from tcf.errors import ConfigError
from tcf.perception.config import PerceptionConfig
from tcf.registry import discover, get_registry, to_dataclass
from tcf.scenes.resolve import load_scene_file
from tcf.state import StateConfig, generate_state
from tcf.state.from_scene import object_models_from_specs, table_plane

REPO = Path(__file__).resolve().parents[1]
PRESETS = ("thesis", "tcf")
SCHEMAS = {"loop": LoopConfig, "state": StateConfig, "perception": PerceptionConfig}


def preset(name: str) -> dict[str, object]:
    """conf/rules/NAME.yaml as ``{"state.on_margin": 0, ...}``."""
    return flatten(yaml.safe_load((CONF_DIR / "rules" / f"{name}.yaml").read_text()))


def flatten(node: dict, prefix: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    for key, value in node.items():
        if isinstance(value, dict):
            out.update(flatten(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def select(cfg, key: str):
    return OmegaConf.select(cfg, key, throw_on_missing=True)


def composed(config: str = "config", overrides: tuple[str, ...] = ()):
    register_configs(get_registry())
    if config == "bench":
        from tcf.cli.bench import register_bench_configs

        register_bench_configs()
    with initialize_config_dir(str(CONF_DIR), version_base=None):
        return compose(config, overrides=list(overrides))


# --- the presets ------------------------------------------------------------------------------------


def test_both_presets_set_the_same_keys():
    assert set(preset("thesis")) == set(preset("tcf"))


def test_the_tcf_preset_is_the_dataclass_defaults():
    """`rules=tcf` (the default) changes nothing: every value it sets is the dataclass default."""
    defaults = {group: schema() for group, schema in SCHEMAS.items()}
    for key, value in preset("tcf").items():
        group, *path = key.split(".")
        default = defaults[group]
        for part in path:
            default = getattr(default, part)
        assert default == value, key


@pytest.mark.parametrize("config", ["config", "perceive", "bench"])
@pytest.mark.parametrize("name", PRESETS)
def test_the_preset_wins_over_the_schema(config, name):
    """The rules group comes after the schema in the defaults list: its values are the composed ones."""
    cfg = composed(config, (f"rules={name}",))
    for key, value in preset(name).items():
        assert select(cfg, key) == value, key
    if name == "tcf":
        assert cfg == composed(config)  # the default


def test_the_command_line_wins_over_the_preset():
    cfg = composed(overrides=("rules=thesis", "state.push_contact_tolerance=0.005", "loop.relational_subgoals=true"))
    assert cfg.state.push_contact_tolerance == 0.005 and cfg.loop.relational_subgoals is True
    assert cfg.state.push_approach_step == 0.0  # the rest stays the thesis's


def test_the_thesis_preset_turns_every_change_off():
    """Off is 0 or false (true for end_at_centroid, the thesis's own path end), an empty list for the
    last resorts; no null anywhere."""
    thesis = preset("thesis")
    assert None not in thesis.values()
    kept = {"state.max_push_length", "state.gripper.opening_width"}  # the same in both presets
    assert thesis["state.palm_clearance"] == 0.02  # not an "off": the thesis's one clearance (Sec. 4.4.2)
    kept.add("state.palm_clearance")
    for key, value in thesis.items():
        if key in kept:
            continue
        if isinstance(value, list):
            assert value == [], key
            continue
        assert value == (key == "state.end_at_centroid"), key
    assert thesis["loop.last_resorts"] == []  # no shove or tipping fallback
    assert thesis["state.gripper.opening_width"] == 0.07  # the thesis's gripper opens 7 cm (Sec. 1.5)


def test_the_thesis_loop_values_turn_every_physical_pre_check_off(checker):
    """A box wider than the open gripper and a tall thin one: the tcf checks reject their grasp and
    tipping pushes, the thesis's values none (so the loop has no tipping fallback either)."""
    from tcf.decision.checks import PhysicalChecks
    from tcf.gripper import GripperParams
    from tcf.scenes.spec import ObjectSpec

    specs = [ObjectSpec(name="wide", shape="box", size=[0.10, 0.075, 0.05], position=[0.5, 0.0, 0.025]),
             ObjectSpec(name="tall", shape="box", size=[0.10, 0.04, 0.10], position=[0.5, 0.25, 0.05])]
    objs = object_models_from_specs(specs)
    table = table_plane(0.0)
    res = generate_state(objs, table, checker, StateConfig())

    class Feasible:
        def check(self, action, q_start):  # noqa: ANN001, ANN201
            from tcf.interfaces.reachability import ReachabilityResult

            return ReachabilityResult(True)

    def rejected(name: str) -> set[str]:
        lcfg = LoopConfig(**{k.split(".", 1)[1]: v for k, v in preset(name).items() if k.startswith("loop.")})
        pc = PhysicalChecks.from_config(Feasible(), GripperParams(), lcfg)
        pc.update(objs, table, res.state.facts)
        actions = [res.grasps["o0"], *(res.pushes[("o1", d)] for d in ("dir1", "dir2", "dir3", "dir4"))]
        return {a.pddl for a in actions if not pc.check(a, None).feasible}

    assert "(grasp o0)" in rejected("tcf") and any(a.startswith("(push o1") for a in rejected("tcf"))
    assert rejected("thesis") == set()


@pytest.mark.parametrize("key", ["raised_grasp_min_hold", "on_height_margin", "tip_clearance"])
def test_null_is_not_off(key):
    with pytest.raises(ConfigError, match=f"state.{key} is null; give 0"):
        StateConfig(**{key: None})


# --- docs/rules.md's table -----------------------------------------------------------------------------

ROW = re.compile(r"^\| `([a-z_.]+)` \| `([^`]*)` \| `([^`]*)` \| (.+) \|$")


def readme_table() -> dict[str, tuple[object, object]]:
    """docs/rules.md's table of the keys where the presets differ: key -> (thesis value, tcf value)."""
    lines = (REPO / "docs" / "rules.md").read_text().splitlines()
    start = lines.index("| key | `rules=thesis` | `rules=tcf` | why tcf differs |")
    rows: dict[str, tuple[object, object]] = {}
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        match = ROW.match(line)
        assert match, f"docs/rules.md rules table: unreadable row {line!r}"
        key, thesis, tcf, why = match.groups()
        assert key not in rows, f"docs/rules.md rules table: {key} twice"
        assert why.strip(), key
        rows[key] = (yaml.safe_load(thesis), yaml.safe_load(tcf))
    return rows


def test_the_docs_table_lists_exactly_the_keys_where_the_presets_differ():
    thesis, tcf = preset("thesis"), preset("tcf")
    differ = {key for key in thesis if thesis[key] != tcf[key]}
    table = readme_table()
    assert set(table) == differ, "docs/rules.md rules table vs conf/rules/: add or remove rows"
    for key, (thesis_value, tcf_value) in table.items():
        assert (thesis_value, tcf_value) == (thesis[key], tcf[key]), f"docs/rules.md rules table: {key}'s values"


def test_docs_rules_names_every_preset_key():
    text = (REPO / "docs" / "rules.md").read_text()
    for key in preset("thesis"):
        assert f"`{key}`" in text, key


# --- the thesis's Fig. 4.32 under rules=thesis (Sec. 4.4.4) --------------------------------------------

FIG_4_32_BLOCK_PUSH = {
    # o0: "(block_push o2 o0 dir1)", "(block_push o2 o0 dir2)", "(block_push o1 o0 dir3) and (block_push o1 o0 dir4)"
    ("block_push", "o2", "o0", "dir1"), ("block_push", "o2", "o0", "dir2"),
    ("block_push", "o1", "o0", "dir3"), ("block_push", "o1", "o0", "dir4"),
    # o1: "(block_push o0 o1 dir3), (block_push o0 o1 dir4), (block_push o2 o1 dir1) and (block_push o2 o1 dir2)"
    ("block_push", "o0", "o1", "dir3"), ("block_push", "o0", "o1", "dir4"),
    ("block_push", "o2", "o1", "dir1"), ("block_push", "o2", "o1", "dir2"),
    # o2: "(block_push o0 o2 dir3), (block_push o0 o2 dir4), (block_push o1 o2 dir3) and (block_push o1 o2 dir4)"
    ("block_push", "o0", "o2", "dir3"), ("block_push", "o0", "o2", "dir4"),
    ("block_push", "o1", "o2", "dir3"), ("block_push", "o1", "o2", "dir4"),
}


@pytest.fixture(params=["coal", "fcl"], scope="module")
def checker(request):
    pytest.importorskip(f"tcf_{request.param}", exc_type=ModuleNotFoundError)
    return discover().create("collision", {"name": request.param})


@pytest.mark.parametrize("density", [40_000.0, 250_000.0])
def test_fig_4_32_under_the_thesis_rules_gives_the_twelve_block_push_facts(checker, density):
    cfg = composed(overrides=("rules=thesis", "scene=thesis_fig_4_32"))
    scfg = to_dataclass(cfg.state, StateConfig)
    assert scfg.push_contact_tolerance == 0.0 and scfg.push_approach_step == 0.0 and scfg.min_push_steps == 0
    spec = load_scene_file(CONF_DIR / "scene" / "thesis_fig_4_32.yaml")
    names = [o.name.removeprefix("thesis_") for o in spec.objects]  # thesis_o1 -> o1, as in the text
    objs = object_models_from_specs(spec.objects, spec.table.height, density, names=names)
    res = generate_state(objs, table_plane(spec.table.height), checker, scfg)
    assert {f for f in res.state.facts if f[0] == "block_push"} == FIG_4_32_BLOCK_PUSH
    # "o0 needs to be pushed 0.21 meters along dir1", "it has to be pushed 0.06 meters" along dir2
    assert res.push_lengths[("o0", "dir1")] == pytest.approx(0.21)
    assert res.push_lengths[("o0", "dir2")] == pytest.approx(0.06)
    assert not any(r.shoved for r in res.push_results.values())  # Alg. 4 tests the pushing pose only
    assert cfg.loop.last_resorts == []  # and the thesis shoves nothing along (no shove last resort)
    assert {f for f in res.state.facts if f[0] == "on"} == set()


# --- the command -------------------------------------------------------------------------------------


@pytest.mark.pybullet
@pytest.mark.kinect
def test_tcf_runs_under_the_thesis_rules(tmp_path, tcf_cli):
    out = tcf_cli("tcf", "rules=thesis", "scene=thesis_fig_4_32", "loop.max_iterations=1", "loop.images=false",
                  f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr
    assert out.result["iterations"] == 1 and out.result["run_dir"] == str(tmp_path.resolve())
    resolved = OmegaConf.load(tmp_path / "config.yaml")
    for key, value in preset("thesis").items():
        assert select(resolved, key) == value, key


@pytest.mark.parametrize("prog", ["tcf-perceive", "tcf-bench"])
def test_perceive_and_bench_take_the_rules_group(prog, tcf_cli):
    out = tcf_cli(prog, "rules=thesis", "--cfg", "job")
    assert out.returncode == 0, out.stderr
    cfg = OmegaConf.create(out.stdout)
    assert cfg.state.push_contact_tolerance == 0.0 and cfg.perception.split_color_delta == 0.0
    assert cfg.loop.relational_subgoals is False
