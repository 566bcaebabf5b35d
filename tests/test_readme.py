"""The README is a manual a newcomer follows: short, its links resolve, and its tour runs.

The tour's commands are taken from the README's own code blocks (not copied here), run in a
fresh folder the way a user types them, with only a shorter episode appended where the
README's command would run a whole one: if the README's commands change or stop working, this
fails.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"
BIN = Path(sys.executable).parent


def readme_lines() -> list[str]:
    return README.read_text().splitlines()


def code_lines(prefix: str) -> list[str]:
    """Lines of the README's fenced code blocks that start with ``prefix``, comments removed."""
    out, inside = [], False
    for line in readme_lines():
        if line.startswith("```"):
            inside = not inside
            continue
        if inside and line.startswith(prefix):
            out.append(line.split("  #")[0].strip())
    return out


def python_block() -> str:
    text = README.read_text()
    match = re.search(r"```python\nimport tcf\n(.*?)```", text, re.S)
    assert match, "README: no ```python block starting with 'import tcf'"
    return "import tcf\n" + match.group(1)


def test_readme_is_a_manual_of_at_most_250_lines():
    assert len(readme_lines()) <= 250


def test_readme_links_resolve():
    for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README.read_text()):
        if target.startswith("http"):
            continue
        assert (REPO / target).exists(), f"README links to {target}, which does not exist"


def test_docs_links_resolve():
    for doc in (REPO / "docs").glob("*.md"):
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", doc.read_text()):
            assert (doc.parent / target).exists(), f"{doc.name} links to {target}, which does not exist"


def run(line: str, cwd: Path, *extra: str) -> dict:
    """Run one README command line in ``cwd`` with the venv's commands; the result line's JSON."""
    argv = shlex.split(line) + list(extra)
    argv[0] = str(BIN / argv[0])
    env = {**os.environ, "HYDRA_FULL_ERROR": "1"}
    proc = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"{line}: exit {proc.returncode}\n{proc.stderr[-3000:]}"
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.slow
@pytest.mark.pybullet
def test_the_tour_runs_as_written(tmp_path):
    """One episode into runs/first, tcf-perceive on its capture, tcf-plan on the state, the Python block."""
    (episode,) = [line for line in code_lines("tcf ") if "runs/first" in line]
    result = run(episode, tmp_path, "loop.max_iterations=1")
    assert (tmp_path / "runs/first/cloud.ply").is_file() and (tmp_path / "runs/first/summary.json").is_file()
    assert result["run_dir"].endswith("runs/first")

    (perceive,) = [line for line in code_lines("tcf-perceive ") if "runs/first" in line]
    seen = run(perceive, tmp_path)
    assert seen["objects"] >= 1 and (tmp_path / "out/state.json").is_file()

    (plan,) = [line for line in code_lines("tcf-plan ") if "out/state.json" in line]
    planned = run(plan, tmp_path)
    assert planned["status"] == "solved", planned

    proc = subprocess.run([sys.executable, "-c", python_block()], cwd=tmp_path, capture_output=True, text=True,
                          timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
