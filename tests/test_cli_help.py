"""``--help`` and ``--version`` of the tcf commands, as a user runs them (issue 18 item 3).

Each command's help is its own ``hydra.help`` template (tcf/cli/help.py): at most 60 lines, the
groups a user chooses with the backends the registry holds (a plugin's backend shows up, a
backend whose imports are missing is marked, internal schemas are hidden), and examples. Every
example of every help text is run here, in order and in a folder of its own, with overrides that
make it tiny (one loop iteration, one repetition, small scenes): an example that stops working
fails this file.
"""

from __future__ import annotations

import importlib.metadata as metadata
import json
import re
import shlex
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from conftest import BIN, run_command

COMMANDS = ("tcf", "tcf-perceive", "tcf-plan", "tcf-bench")
MAX_LINES = 60


def help_text(prog: str, env: dict | None = None) -> str:
    out = run_command(prog, "--help", env=env)
    assert out.returncode == 0, out.stderr
    assert out.stderr.strip() == "", out.stderr
    return out.stdout


def examples(text: str) -> list[list[str]]:
    """The example command lines of a help text: the indented lines after ``Examples:``, comments dropped."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip() == "Examples:") + 1
    found = []
    for line in lines[start:]:
        if not line.strip():
            break
        found.append(shlex.split(line, comments=True))
    return found


def calibrate_installed() -> bool:
    return shutil.which("tcf-calibrate", path=str(BIN)) is not None


def test_help_is_short_and_lists_the_installed_backends():
    from tcf.registry import get_registry

    registry = get_registry()
    texts = {prog: help_text(prog) for prog in (*COMMANDS, *(["tcf-calibrate"] if calibrate_installed() else []))}
    for prog, text in texts.items():
        lines = text.splitlines()
        assert len(lines) <= MAX_LINES, f"{prog} --help has {len(lines)} lines"
        assert "powered by Hydra" not in text and "== Config ==" not in text
        assert lines[0].startswith(f"{prog}: "), lines[0]  # one paragraph saying what it does
        assert 3 <= len(examples(text)) <= 5, prog
        assert "--cfg job" in text and ("docs/" in text or "README.md" in text)
        assert not re.search(r"^  schema ", text, re.M), prog  # internal groups are hidden
        assert not re.search(r"[:,] base\b", text), prog  # and so are the schemas under presets
    tcf_help = texts["tcf"]
    for kind in ("robot", "sensor", "segmenter", "collision", "planner", "reachability", "strategy", "predictor"):
        line = next(line for line in tcf_help.splitlines() if line.startswith(f"  {kind} "))
        for name in registry.names(kind):
            assert name in tcf_help, (kind, name)
        assert "*" in line, f"the default {kind} is marked"
    plan_help = texts["tcf-plan"]
    assert "  planner " in plan_help and "fast_downward_lama" in plan_help  # backends and conf presets
    assert "  robot " not in plan_help and "  sensor " not in plan_help  # tcf-plan uses neither
    bench_help = texts["tcf-bench"]
    for name in ("state", "planning", "clearing", "density", "strategies"):
        assert name in bench_help


def test_a_plugins_backends_appear_in_the_help(tmp_path):
    """A backend registered by a plugin (here through TCF_PLUGINS) is listed; one that cannot import is marked."""
    (tmp_path / "help_toy_plugin.py").write_text(textwrap.dedent('''
        from dataclasses import dataclass
        from tcf.hookspecs import hookimpl

        @dataclass
        class ToyArmConfig:
            name: str = "toy_arm"

        @dataclass
        class ToyMissingConfig:
            name: str = "toy_missing"

        @hookimpl
        def tcf_register_backends(registry):
            registry.add("robot", "toy_arm", factory="help_toy_plugin:create", config=ToyArmConfig)
            registry.add("robot", "toy_missing", factory="help_toy_plugin:create", config=ToyMissingConfig,
                         requires=["no_such_module_for_tcf_help"])
    '''))
    (tmp_path / "help_broken_plugin.py").write_text("raise ImportError('its native library is missing')\n")
    env = {"TCF_PLUGINS": "help_toy_plugin,help_broken_plugin", "PYTHONPATH": str(tmp_path)}
    text = help_text("tcf", env)
    robot = next(line for line in text.splitlines() if line.startswith("  robot "))
    assert "toy_arm," in robot or robot.endswith("toy_arm"), robot
    assert "toy_missing (unavailable)" in robot, robot
    assert "pybullet*" in robot
    assert text.splitlines()[-1] == "Plugins that failed to load: help_broken_plugin (`tcf-plugins` shows why)."
    assert len(text.splitlines()) <= MAX_LINES


def test_version_names_tcf_and_every_plugin_distribution(tmp_path):
    # What the installed metadata says, read where a user runs the commands: outside the checkout, whose
    # cwd would add a stale tcf.egg-info to sys.path (python -m pytest puts the cwd first).
    probe = subprocess.run(
        [sys.executable, "-c", textwrap.dedent("""
            import importlib.metadata as m, json
            core = m.packages_distributions()["tcf"][0]
            plugins = {ep.dist.name: ep.dist.version for ep in m.entry_points(group="tcf")
                       if ep.dist is not None and not ep.value.startswith("tcf.")}
            print(json.dumps({"core": core, "version": m.version(core), "plugins": plugins}))
        """)], capture_output=True, text=True, cwd=tmp_path, check=True)
    installed = json.loads(probe.stdout)
    core, core_version, plugins = installed["core"], installed["version"], installed["plugins"]
    progs = [*COMMANDS, "tcf-plugins", *(["tcf-calibrate"] if calibrate_installed() else [])]
    for prog in progs:
        out = run_command(prog, "--version")
        assert out.returncode == 0, out.stderr
        text = out.stdout
        assert not text.startswith("Hydra"), text
        assert text.splitlines()[0].startswith(f"{prog} "), text
        assert f"tcf {core_version} (distribution {core})" in text or \
            f"{prog} {core_version} (distribution {core})" in text, text
        for name, version in plugins.items():
            assert any(line.split()[:2] == [name, version] for line in text.splitlines()), (prog, name)
    if calibrate_installed():
        first = run_command("tcf-calibrate", "--version").stdout.splitlines()[0]
        assert first == f"tcf-calibrate {metadata.version('tcf-stereo')} (distribution tcf-stereo)"


def test_hydra_composes_the_same_help_template():
    """The template is Hydra's ``hydra.help.template``: composed by Hydra it reads as tcf prints it."""
    from hydra import compose, initialize_config_dir

    from tcf.cli.help import register_help_resolvers, render_help
    from tcf.config import CONF_DIR, register_configs
    from tcf.registry import get_registry

    register_configs(get_registry())
    register_help_resolvers()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
        for name in ("config", "perceive", "plan"):
            cfg = compose(config_name=name, return_hydra_config=True)
            # tcf's text may end with a note about plugins that failed to load
            assert render_help(name).startswith(cfg.hydra.help.template), name
            assert cfg.hydra.job.name == {"config": "tcf"}.get(name, f"tcf-{name}")


def test_defaults_and_internal_options():
    from tcf.cli.help import default_choices, group_options

    choices = default_choices("perceive")  # through conf/perceive.yaml's `config` entry
    assert choices["robot"] == "pybullet" and choices["schema"] == "perceive" and choices["scene"] == "default"
    assert "base" not in group_options("scene") and "base" not in group_options("faults")
    assert {"default", "clutter", "packed"} <= set(group_options("scene"))


# --- every example of every help text runs --------------------------------------------------------

#: Overrides appended to an example to make it tiny, by the example's program (and benchmark).
TINY = {
    "tcf": ["loop.max_iterations=1", "loop.images=false"],
    "tcf-calibrate": ["sensor.chessboard.views=10"],
}
TINY_BENCH = {
    "state": ["bench.seeds=[0]", "bench.repetitions=1", "bench.query_repetitions=20"],
    "planning": ["bench.sizes=[4]", "bench.subgoal_sizes=[]", "bench.states=1", "bench.repeats=1", "bench.time_limit=20"],
    "perception": ["bench.num_objects=3", "bench.repetitions=1", "bench.seeds=[0]"],
    "clearing": ["loop.max_iterations=1", "bench.num_objects=3", "seed=0", "bench.plots=false"],
}


def tiny(argv: list[str], run: int, cwd: Path) -> list[str]:
    """``argv`` (an example) with the overrides that keep it short and inside ``cwd``."""
    prog, args = argv[0], list(argv[1:])
    extra = list(TINY.get(prog, []))
    if prog == "tcf-bench":
        bench = next((a.split("=", 1)[1] for a in args if a.startswith("bench=")), None)
        extra += TINY_BENCH["clearing" if any(a.startswith("experiment=") for a in args) else bench or "state"]
    if not any(a.startswith("hydra.run.dir=") for a in args):
        extra.append(f"hydra.run.dir={cwd / 'runs' / str(run)}")  # two runs in one second: two folders
    if "-m" in args and not any(a.startswith("hydra.sweep.dir=") for a in args):
        extra.append(f"hydra.sweep.dir={cwd / 'sweeps' / str(run)}")
    return [prog, *args, *extra]


_SIM = (pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.segmenters, pytest.mark.coal, pytest.mark.native)
#: The backends each command's examples use (markers, as the other CLI tests have them).
EXAMPLE_MARKS = {
    "tcf": (*_SIM, pytest.mark.ik, pytest.mark.fcl, pytest.mark.fast_downward),
    "tcf-perceive": (*_SIM, pytest.mark.euclidean),
    "tcf-plan": (*_SIM, pytest.mark.fast_downward),
    "tcf-bench": (*_SIM, pytest.mark.ik, pytest.mark.fcl, pytest.mark.fast_downward),
    "tcf-calibrate": (*_SIM, pytest.mark.ik, pytest.mark.stereo),
}


@pytest.mark.slow
@pytest.mark.parametrize("prog", [pytest.param(p, marks=EXAMPLE_MARKS[p]) for p in (*COMMANDS, "tcf-calibrate")])
def test_every_example_in_the_help_runs(prog, tmp_path):
    if prog == "tcf-calibrate" and not calibrate_installed():
        pytest.skip("tcf-calibrate is tcf-stereo's command: pip install -e plugins/tcf-stereo")
    cases = examples(help_text(prog))
    assert cases
    for run, argv in enumerate(cases):
        full = tiny(argv, run, tmp_path)
        out = run_command(*full, cwd=tmp_path, timeout=900)
        assert out.returncode == 0, f"{shlex.join(full)}\n{out.stderr[-3000:]}"
        if "--cfg" in argv:
            assert "seed:" in out.stdout, shlex.join(full)
        else:
            result = out.result
            assert result is not None and result.get("command") == argv[0], (shlex.join(full), out.stdout[-2000:])
            if "-m" not in argv:
                assert "failed" not in result, shlex.join(full)
                run_dir = Path(next(a for a in full if a.startswith("hydra.run.dir=")).split("=", 1)[1])
                assert (run_dir / f"{argv[0]}.log").is_file(), f"{argv[0]} logs as {argv[0]}"
