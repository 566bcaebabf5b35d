"""The stereo sensor on the PyBullet backend: depth accuracy on box tops against ground truth for
both matchers, and the specular highlights that saturate pixels (thesis Sec. 4.2.3)."""

from __future__ import annotations

from typing import Iterator

import numpy as np
import pytest

pytest.importorskip("tcf_pybullet", exc_type=ModuleNotFoundError)

from tcf.registry import BuildContext, discover  # noqa: E402
from tcf_stereo.config import StereoConfig  # noqa: E402

from stereo_box_top import measure_box_top, single_box_scene  # noqa: E402

pytestmark = [pytest.mark.stereo, pytest.mark.pybullet, pytest.mark.render]


@pytest.fixture(scope="module")
def pybullet_robot() -> Iterator[object]:
    registry = discover()
    robot = registry.create("robot", registry.get("robot", "pybullet").config(), BuildContext(seed=0))
    yield robot
    robot.close()


def _stereo(seed: int = 0, **changes: object):  # type: ignore[no-untyped-def]
    return discover().create("sensor", StereoConfig(**changes), BuildContext(seed=seed))


@pytest.mark.parametrize("matcher", ["bm", "sgbm"])
@pytest.mark.parametrize(
    "size, xy, yaw",
    [
        pytest.param([0.06, 0.04, 0.08], [0.52, 0.0], 0.3, id="tall-box-centre"),
        pytest.param([0.05, 0.05, 0.03], [0.40, -0.15], 0.0, id="flat-box-near-corner"),
    ],
)
def test_box_top_height_within_the_derived_bound(pybullet_robot, matcher: str, size: list[float],  # type: ignore[no-untyped-def]
                                                 xy: list[float], yaw: float) -> None:
    """The box's top height from the stereo cloud (median world z of its top face) is within the
    bound derived from the calibration's errors and the matchers' sub-pixel accuracy
    (stereo_box_top.BoxTop.bound: about 2-3 mm at 0.75-0.85 m), and the face is measured whole."""
    scene = single_box_scene(size, xy, yaw)
    pybullet_robot.load_scene(scene)
    top = measure_box_top(pybullet_robot, _stereo(1, matcher=matcher), scene)
    assert abs(top.expected - size[2]) < 5e-4  # the box stands on the table
    assert top.bound < 0.004
    assert top.completeness > 0.9, top
    assert abs(top.error) <= top.bound, (top, top.error)


def test_specular_highlights_saturate_the_images_and_hurt_matching(pybullet_robot) -> None:  # type: ignore[no-untyped-def]
    """A specular box under the light: saturated (255) pixels on it in both raw images, at different
    places (the highlight follows the view), none with sensor.specular=false; its top face loses
    valid depth or accuracy compared with the same box diffuse (the thesis's metallic jar)."""
    size, xy = [0.08, 0.08, 0.05], [0.52, 0.0]
    grey = [0.6, 0.6, 0.62, 1.0]
    results = {}
    for material in ("diffuse", "specular"):
        scene = single_box_scene(size, xy, 0.0, material=material, color=grey)
        pybullet_robot.load_scene(scene)
        sensor = _stereo(1)
        top = measure_box_top(pybullet_robot, sensor, scene, margin=2)
        raw1, raw2 = sensor.last["raw1"], sensor.last["raw2"]
        truth1 = pybullet_robot.render(sensor.rig.camera1(sensor.config))
        box = [i for i, n in truth1.body_names.items() if n == "box"][0]
        saturated1 = (raw1 == 255).all(axis=2)
        saturated2 = (raw2 == 255).all(axis=2)
        results[material] = (top, int((saturated1 & (truth1.segmentation == box)).sum()), saturated1, saturated2)
    top_d, sat_d, _, _ = results["diffuse"]
    top_s, sat_s, s1, s2 = results["specular"]
    assert sat_d == 0 and sat_s > 100, (sat_d, sat_s)
    assert not np.array_equal(s1, s2)  # view-dependent
    worse = top_s.completeness < top_d.completeness - 0.02 or abs(top_s.error) > abs(top_d.error) + 0.001
    assert worse, (top_d, top_s)
    # Switched off, the highlight is gone.
    pybullet_robot.load_scene(single_box_scene(size, xy, 0.0, material="specular", color=grey))
    sensor = _stereo(1, specular=False)
    sensor.capture(pybullet_robot)
    truth1 = pybullet_robot.render(sensor.rig.camera1(sensor.config))
    box = [i for i, n in truth1.body_names.items() if n == "box"][0]
    assert not ((sensor.last["raw1"] == 255).all(axis=2) & (truth1.segmentation == box)).any()


def test_pybullet_textures_are_seeded_subtle_and_switchable(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """robot.textures (tcf-pybullet, for stereo): the table and the objects get a texture whose
    mean is the body's colour; the same config gives the same pictures; textures=false is flat."""
    from tcf.testing.sensor_contract import default_contract_scene
    from tcf_pybullet.config import PybulletConfig

    registry = discover()
    scene = default_contract_scene()
    camera = StereoConfig()
    pictures = {}
    for label, cfg in (("on", PybulletConfig(texture_dir=str(tmp_path))), ("again", PybulletConfig(texture_dir=str(tmp_path))),
                       ("off", PybulletConfig(textures=False))):
        robot = registry.create("robot", cfg, BuildContext(seed=0))
        try:
            robot.load_scene(scene)
            sensor = _stereo(0)
            pictures[label] = robot.render(sensor.rig.camera1(camera))
        finally:
            robot.close()
    on, off = pictures["on"], pictures["off"]
    np.testing.assert_array_equal(on.rgb, pictures["again"].rgb)
    table = [i for i, n in on.body_names.items() if n == "table"][0]
    mask = on.segmentation == table
    grey_on = on.rgb[mask].astype(float).mean(axis=1)
    grey_off = off.rgb[mask].astype(float).mean(axis=1)
    # Flat shading varies slowly; the texture adds local contrast (4-neighbour differences).
    def local(img: np.ndarray) -> float:
        g = img.astype(float).mean(axis=2)
        return float(np.median(np.abs(np.diff(g, axis=1))[mask[:, 1:] & mask[:, :-1]]))
    assert local(on.rgb) > 2.0 > local(off.rgb) + 1.0, (local(on.rgb), local(off.rgb))
    assert abs(grey_on.mean() - grey_off.mean()) < 0.08 * grey_off.mean()  # subtle: the mean colour stays
    assert len(list(tmp_path.glob("*.png"))) >= 3  # table, bin, objects
