"""``predictor=physics`` in an episode, as a user runs it: the first push is looked ahead at."""

from __future__ import annotations

import pytest

pytestmark = [pytest.mark.pybullet]


@pytest.mark.slow
@pytest.mark.kinect
@pytest.mark.ik
def test_an_episode_looks_ahead_at_its_push(tcf_cli, tmp_path) -> None:
    # A blocked pair (two long boxes side by side): the first action is a push, which the
    # physics predictor simulates before it is executed; its prediction is in the trace.
    import json

    scene = tmp_path / "pair.yaml"
    scene.write_text("name: pair\nobjects:\n"
                     "  - {name: a, size: [0.10, 0.045, 0.05], position: [0.5, 0.0, 0.025], color: [0.85, 0.12, 0.12, 1.0]}\n"
                     "  - {name: b, size: [0.10, 0.045, 0.05], position: [0.5, 0.047, 0.025], color: [0.15, 0.3, 0.85, 1.0]}\n")
    run = tmp_path / "run"
    out = tcf_cli("tcf", f"scene.file={scene}", "predictor=physics", "loop.max_iterations=1", "loop.images=false",
                  "output.images=false", "output.cloud=false", f"hydra.run.dir={run}", timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    it = json.loads((run / "trace.json").read_text())["iterations"][0]
    assert it["action"].startswith("(push") and it["predictions"], it.get("decision")
    assert it["predictions"][-1]["action"] == it["action"] and not it["predictions"][-1]["outcome"] in (
        "off_table", "toppled", "not_moved")
