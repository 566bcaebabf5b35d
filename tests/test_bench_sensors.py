"""``tcf-bench bench=sensors`` on a reduced config: the Kinect and an unregistered sensor on the
stacked-blocks and the transparent-bottle scenes. Checks the table, the pictures and the
figures: the Kinect recovers the stack's ``on`` fact and segments the diffuse blocks, misses the
transparent bottle (it sees the table through it: a large depth error, no segment), and the
unregistered sensor is reported ``unavailable`` with the reason instead of failing the run."""

from __future__ import annotations

import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)
pytest.importorskip("tcf_kinect", exc_type=ModuleNotFoundError)
pytest.importorskip("tcf_segmenters", exc_type=ModuleNotFoundError)

pytestmark = [pytest.mark.slow, pytest.mark.pybullet, pytest.mark.kinect, pytest.mark.render,
              pytest.mark.segmenters]


@pytest.fixture(scope="module")
def bench(tmp_path_factory, tcf_cli_module):  # type: ignore[no-untyped-def]
    run_dir = tmp_path_factory.mktemp("bench_sensors")
    out = tcf_cli_module(
        "tcf-bench",
        "bench=sensors",
        "bench.scenes=[sensor_blocks_stack,sensor_bottle]",
        "bench.sensors=[{name:kinect},{name:no_such_sensor,matcher:bm}]",
        f"hydra.run.dir={run_dir}",
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return run_dir, out


def _row(result: dict, sensor: str, scene: str) -> dict:
    return next(r for r in result["sensors"] if r["sensor"].startswith(sensor) and r["scene"] == scene)


def test_writes_the_table_and_the_pictures(bench) -> None:  # type: ignore[no-untyped-def]
    run_dir, out = bench
    result = out.result
    assert result["command"] == "tcf-bench" and result["bench"] == "sensors"
    assert result["run_dir"] == str(run_dir.resolve())
    md = (run_dir / "sensors.md").read_text()
    for text in ("rmse mm", "complete", "IoU", "capture ms", "sensor_blocks_stack", "sensor_bottle", "unavailable"):
        assert text in md, text
    assert sorted(result["pictures"]) == ["sensors_sensor_blocks_stack.png", "sensors_sensor_bottle.png"]
    for name in result["pictures"]:
        png = (run_dir / name).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000, name
    assert len(result["sensors"]) == 4


def test_kinect_figures_are_sane(bench) -> None:  # type: ignore[no-untyped-def]
    _, out = bench
    blocks = _row(out.result, "kinect", "sensor_blocks_stack")
    assert blocks["status"] == "ok"
    assert 1.0 < blocks["rmse_mm"] < 20.0  # noise, edges: millimetres, not centimetres
    assert blocks["completeness"] > 0.85
    # Inside the faces the depth is millimetre-accurate; at the outlines edge noise dominates.
    assert blocks["interior_rmse_mm"] < 4.0 < blocks["edge_rmse_mm"]
    assert blocks["edge_completeness"] < blocks["completeness"]
    assert blocks["on_expected"] == [["purple_block", "yellow_block"]]
    assert blocks["on_recovered"] is True
    assert all(o["iou"] > 0.5 for o in blocks["objects"].values()), blocks["objects"]
    assert blocks["capture_ms"] > 0 and blocks["matching_ms"] is None  # no stereo matching

    bottle = _row(out.result, "kinect", "sensor_bottle")
    assert bottle["on_recovered"] is None  # nothing stacked
    clear = bottle["objects"]["bottle"]
    assert clear["material"] == "transparent"
    assert clear["rmse_mm"] > 50.0  # it reads the table behind the bottle
    assert clear["iou"] < 0.1 and clear["perceived_as"] is None
    for name in ("blue_block", "orange_block", "green_block"):
        assert bottle["objects"][name]["iou"] > 0.5, (name, bottle["objects"][name])


def test_an_unregistered_sensor_is_unavailable(bench) -> None:  # type: ignore[no-untyped-def]
    _, out = bench
    for scene in ("sensor_blocks_stack", "sensor_bottle"):
        row = _row(out.result, "no_such_sensor", scene)
        assert row["status"] == "unavailable"
        assert "no_such_sensor" in row["reason"] and "kinect" in row["reason"]  # lists the choices
        assert row["sensor"] == "no_such_sensor(matcher=bm)"
