"""The episode report (issue 18 item 4) as a user meets it: ``tcf`` writes ``report.html`` and
``episode.gif`` into the run folder, the page opens from disk in a real browser (Debian's headless
Chromium, installed by scripts/setup-system.sh), a failed episode still has its page, and a sweep's
``results.html`` links each job's report. The iteration picture's label placement is unit-tested.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from tcf.report import write_report
from tcf.report.sweep import markdown_html

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="no chromium: run scripts/setup-system.sh as root (apt-get install chromium)")


class _Page(HTMLParser):
    """The parts of a page the tests look at: sections by class, links, images."""

    def __init__(self) -> None:
        super().__init__()
        self.sections: list[dict[str, str]] = []
        self.links: list[str] = []
        self.images: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if tag == "section":
            self.sections.append(a)
        elif tag == "a":
            self.links.append(a.get("href", ""))
        elif tag == "img":
            self.images.append(a.get("src", ""))


def parse(text: str) -> _Page:
    page = _Page()
    page.feed(text)
    return page


def chromium(tmp: Path, page: Path, *flags: str) -> subprocess.CompletedProcess:
    """Headless Chromium on ``page`` (a file), its profile in ``tmp`` (parallel runs share nothing)."""
    return subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", f"--user-data-dir={tmp / 'profile'}",
         "--allow-file-access-from-files", *flags, page.as_uri()],
        capture_output=True, text=True, timeout=120, cwd=tmp)


@pytest.fixture(scope="module")
def default_episode(tmp_path_factory, tcf_cli_module) -> Path:
    """The default episode (``tcf`` with no override), run once for this module's tests."""
    run_dir = tmp_path_factory.mktemp("default") / "run"
    out = tcf_cli_module("tcf", f"hydra.run.dir={run_dir}", "output.cloud=false", timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    return run_dir


@needs_chromium
@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_default_episode_report_in_headless_chromium(default_episode: Path, tmp_path: Path) -> None:
    report = default_episode / "report.html"
    trace = json.loads((default_episode / "trace.json").read_text())
    assert report.is_file() and (default_episode / "episode.gif").is_file()
    # The browser's DOM (after parsing and layout): one section per iteration of the trace.
    dom = chromium(tmp_path, report, "--dump-dom")
    assert dom.returncode == 0, dom.stderr[-2000:]
    page = parse(dom.stdout)
    iterations = [s for s in page.sections if "iteration" in s.get("class", "").split()]
    assert [int(s["data-iteration"]) for s in iterations] == [r["iteration"] for r in trace["iterations"]]
    assert sum(src.startswith("data:image/png;base64,") for src in page.images) == len(trace["iterations"])
    assert any(src.startswith("data:image/gif;base64,") for src in page.images)  # the animation, embedded
    # The screenshot: the page is drawn, not blank.
    shot = tmp_path / "shot.png"
    res = chromium(tmp_path, report, f"--screenshot={shot}", "--window-size=1200,1800")
    assert res.returncode == 0 and shot.is_file(), res.stderr[-2000:]
    import cv2

    img = cv2.imread(str(shot))
    assert img is not None and img.shape[:2] == (1800, 1200)
    assert img.std() > 20  # text, tables and pictures (a blank page is uniform)
    assert (np.abs(img.astype(int) - img.mean(axis=(0, 1))).sum(axis=2) > 60).mean() > 0.05


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_default_episode_report_says_how_it_ended(default_episode: Path) -> None:
    text = (default_episode / "report.html").read_text()
    summary = json.loads((default_episode / "summary.json").read_text())
    assert summary["stop_reason"] in text and "Iteration 00" in text
    import imageio.v3 as iio

    frames = iio.imread(default_episode / "episode.gif", index=None)
    assert frames.ndim == 4 and len(frames) >= 3 and frames.shape[2] == 256  # output.animation_width


def test_report_of_an_episode_cut_half_way(tmp_path: Path) -> None:
    """An episode that died in its second iteration, before summary.json: the page has both iterations and the error."""
    rec0 = {"iteration": 0, "status": "acted", "objects": [{"id": "o0", "points": 10, "centroid": [0.5, 0.0, 0.03],
                                                            "box_dims": [0.05, 0.05, 0.06], "top_height": 0.06}],
            "facts": ["(on o1 o0)", "(block_grasp o0 o1)", "(block_push o1 o0 dir2)"], "plan": ["(grasp o1)", "(grasp o0)"],
            "decision": {"status": "feasible", "backtracks": [{"action": "(grasp o0)", "failed_waypoint": "grasp",
                                                               "reason": "no IK solution", "fact": "(ik_unfeasible o0)"}]},
            "action": "(grasp o1)", "outcome": {"result": "in_bin", "target": "obj1", "time": 1.0, "sim_time": 30.0},
            "timings": {"capture": 0.4, "perception": 0.5}}
    rec1 = {"iteration": 1, "status": "error", "error": "RobotError: the simulation died (fix: rerun)"}
    (tmp_path / "trace.json").write_text(json.dumps({"meta": {"scene": "mine", "seed": 3}, "iterations": [rec0, rec1]}))
    path = write_report(tmp_path)
    assert path == tmp_path / "report.html"
    text = path.read_text()
    page = parse(text)
    assert [s["id"] for s in page.sections] == ["iter-00", "iter-01"]
    assert "the simulation died" in text and "no summary.json" in text
    assert "o1 stands on o0" in text and "o0 blocks grasping o1" in text and "o1 blocks pushing o0 along dir2" in text
    assert "no IK solution" in text and "in_bin" in text


def test_report_without_any_trace_is_still_a_page(tmp_path: Path) -> None:
    (tmp_path / "summary.json").write_text(json.dumps({"stop_reason": "error: RobotError: no robot", "cleared": False}))
    text = write_report(tmp_path).read_text()  # type: ignore[union-attr]
    assert "error: RobotError: no robot" in text and "no iteration was recorded" in text


@pytest.mark.slow
@pytest.mark.pybullet
def test_failed_episode_has_its_report(tcf_cli, tmp_path: Path) -> None:
    out = tcf_cli("tcf", "robot.urdf=/nonexistent/panda.urdf", f"hydra.run.dir={tmp_path}")
    assert out.returncode != 0
    text = (tmp_path / "report.html").read_text()
    assert "does not exist" in text and "not cleared" in text


@pytest.mark.slow
@pytest.mark.pybullet
@pytest.mark.kinect
@pytest.mark.ik
def test_sweep_results_html_links_both_reports(tcf_cli, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    out = tcf_cli("tcf-bench", "-m", "bench=clearing", "bench.num_objects=2", "loop.max_iterations=1",
                  "output.cloud=false", "output.animation=false", "seed=0,1", f"hydra.sweep.dir={sweep}", timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.result["results_html"] == str(sweep / "results.html")
    page = parse((sweep / "results.html").read_text())
    reports = [h for h in page.links if h.endswith("report.html")]
    assert sorted(reports) == ["0/report.html", "1/report.html"]
    assert all((sweep / h).is_file() for h in reports)
    assert sum(src.startswith("data:image/png;base64,") for src in page.images) == 3  # the three plots


def test_markdown_tables_become_html_tables() -> None:
    html = markdown_html("# Title\n\n2 episodes.\n\n| a | b |\n|---|---|\n| 1 | x \\| y |\n")
    assert "<h2>Title</h2>" in html and "<p>2 episodes.</p>" in html
    assert "<th>a</th>" in html and "<td>x | y</td>" in html and "---" not in html


def test_labels_never_overlap_each_other_or_the_segments() -> None:
    """Eight touching segments in a row: every label box lies in the picture, off every segment and every other box."""
    from tcf.drawing import _place_labels

    import cv2

    img = np.zeros((240, 400, 3), np.uint8)
    segments = [(40 + 30 * k, 100, 68 + 30 * k, 140) for k in range(8)]
    anchors = [(f"o{k}", ((s[0] + s[2]) // 2, 120), (200, 100, 50)) for k, s in enumerate(segments)]
    placed = _place_labels(img, anchors, segments, cv2.FONT_HERSHEY_SIMPLEX)
    assert len(placed) == 8

    def overlap(a, b) -> bool:
        return not (a[2] <= b[0] or a[0] >= b[2] or a[3] <= b[1] or a[1] >= b[3])

    for i, r in enumerate(placed):
        assert 0 <= r[0] and 0 <= r[1] and r[2] <= 400 and r[3] <= 240
        assert not any(overlap(r, s) for s in segments)
        assert not any(overlap(r, q) for q in placed[:i])


class _Arm:
    """A robot backend's clock, trajectories and renderer, as the recorder uses them (``sim_time`` a property, as tcf.sim's)."""

    def __init__(self) -> None:
        self.t = 0.0

    @property
    def sim_time(self) -> float:
        return self.t

    def execute_trajectory(self, waypoints, duration: float) -> str:
        self.t += duration
        return "done"

    def render(self, camera):
        class Frame:
            rgb = np.full((camera.intrinsics.height, camera.intrinsics.width, 3), int(self.t * 10) % 256, np.uint8)
        return Frame()


def test_animation_frames_every_interval_of_simulated_time(tmp_path: Path) -> None:
    """A grasp's nine trajectory segments (their simulated seconds as measured) give a frame each 4 s, at least."""
    from tcf.report.animation import OverviewRecorder, overview_camera
    from tcf.scenes.spec import BinSpec, SceneSpec, TableSpec

    camera = overview_camera(SceneSpec("t", TableSpec(), BinSpec(), []), width=64)
    arm = _Arm()
    rec = OverviewRecorder(arm, camera, interval=4.0).start()
    for seconds in (4.35, 1.03, 1.57, 4.64, 10.06, 3.09, 0.0, 0.97, 4.89):
        assert arm.execute_trajectory(None, seconds) == "done"
    rec.stop()
    assert len(rec.frames) == 6 and rec.frames[0].shape == (48, 64, 3)
    arm.execute_trajectory(None, 10.0)  # unhooked: no more frames
    assert len(rec.frames) == 6
    import imageio.v3 as iio

    frames = iio.imread(rec.write(tmp_path / "episode.gif"), index=None)
    assert frames.shape[1:] == (48, 64, 3) and len(frames) >= 6


def test_results_html_links_reports_in_override_named_folders(tmp_path: Path) -> None:
    """Job folders named after their overrides (``hydra.sweep.subdir=${hydra.job.override_dirname}``)."""
    from urllib.parse import unquote

    from tcf.report.sweep import sweep_line, write_sweep_results

    jobs = [tmp_path / "seed=0,strategy=symbolic", tmp_path / "seed=1,strategy=symbolic"]
    for k, job in enumerate(jobs):
        job.mkdir()
        (job / "summary.json").write_text(json.dumps({"cleared": k == 0, "stop_reason": "table_clear" if k == 0 else "step_limit",
                                                      "objects_initial": 3, "objects_removed": 3 - k, "actions": {"grasp": 3}}))
        (job / "report.html").write_text("<html></html>")
    page = parse(write_sweep_results(tmp_path, jobs, "# agg\n\n| a |\n|---|\n| 1 |\n").read_text())
    links = [unquote(h) for h in page.links if h.endswith("report.html")]
    assert links == [f"{j.name}/report.html" for j in jobs] and all((tmp_path / h).is_file() for h in links)
    line = sweep_line("tcf", tmp_path, jobs, tmp_path / "results.html")
    assert (line["jobs"], line["cleared"], line["failed"], line["objects_removed"], line["actions"]) == (2, 1, 0, 5, 6)
