"""The depth-accuracy measurement: a box's top height from a stereo capture, and its error bound.

A helper module with a unique name (imported by the tests and the benchmark). Frames: ``world``
(z up, m); depths are z-depths of the sensor's output (rectified first) camera (m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tcf.camera import depth_to_points
from tcf.interfaces.robot import RobotBackend
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_stereo.calibration import compare
from tcf_stereo.sensor import StereoSensor

#: Sub-pixel bias of the matchers' parabola interpolation ("pixel locking", Shimizu & Okutomi,
#: "Precise sub-pixel estimation on area-based matching", ICCV 2001: up to about 0.1 px).
DISPARITY_BIAS_PX = 0.1
#: Per-pixel disparity std on a well-textured surface (px), a conservative figure for BM/SGBM.
DISPARITY_SIGMA_PX = 0.25
#: Std of the median of N normal samples is sqrt(pi / 2) sigma / sqrt(N).
MEDIAN_EFFICIENCY = math.sqrt(math.pi / 2.0)


def single_box_scene(size: list[float], xy: list[float], yaw: float = 0.0, material: str = "diffuse",
                     color: list[float] | None = None) -> SceneSpec:
    """A table whose top is at z = 0 with one box ``size`` (m) standing at ``xy``."""
    return SceneSpec(
        name="stereo-box-top",
        table=TableSpec(),
        bin=BinSpec(),
        objects=[ObjectSpec(name="box", shape="box", size=list(size), position=[xy[0], xy[1], size[2] / 2.0],
                            rpy=[0.0, 0.0, yaw], material=material, color=color or [0.8, 0.2, 0.2, 1.0])],
    )


@dataclass
class BoxTop:
    """A measured box height above the table and the bound its error must respect (m).

    Attributes:
        measured: median world z of the valid top-face points (the renderer's top-face pixels of
            the output camera, eroded by ``margin`` px off the face's outline) minus the table height.
        expected: the box's true top (from the backend's pose) minus the table height.
        bound: g (z eps + z^2 / (f b) (b_d + 4 sqrt(pi/2) s_d / sqrt(N))) + r theta, with z the
            farthest top-face z-depth, f b the output camera's focal length times the baseline (px m),
            eps the calibration's relative error of f b (focal + baseline, against the true rig),
            b_d = DISPARITY_BIAS_PX, s_d = DISPARITY_SIGMA_PX, N the valid points, g the largest
            |d z_world / d depth| over the face's rays, r the face's largest distance from the
            optical axis (m) and theta the calibration's rotation error (rad). Terms: the scale error
            of the calibrated model, the sub-pixel bias, four standard errors of the median, the
            tilt of the cloud.
        n_points: N. completeness: N / the eroded face's pixels.
    """

    measured: float
    expected: float
    bound: float
    n_points: int
    completeness: float

    @property
    def error(self) -> float:
        """measured - expected (m)."""
        return self.measured - self.expected


def measure_box_top(robot: RobotBackend, sensor: StereoSensor, scene: SceneSpec, name: str = "box",
                    margin: int = 4) -> BoxTop:
    """Capture ``scene`` (already loaded in ``robot``) and measure box ``name``'s top height."""
    import cv2

    capture = sensor.capture(robot)
    truth = capture.truth
    assert truth is not None
    obj = next(o for o in scene.objects if o.name == name)
    pose = robot.object_poses()[name]
    top_true = float(pose.translation[2] + np.abs(pose.rotation[2, :]) @ (np.asarray(obj.size) / 2.0))
    body = next(i for i, n in truth.body_names.items() if n == name)
    h, w = truth.depth.shape
    true_world = capture.pose.apply(depth_to_points(truth.depth, capture.intrinsics)).reshape(h, w, 3)
    with np.errstate(invalid="ignore"):
        face = (truth.segmentation == body) & (np.abs(true_world[..., 2] - top_true) < 2e-3)
    face = cv2.erode(face.astype(np.uint8), np.ones((2 * margin + 1, 2 * margin + 1), np.uint8)).astype(bool)
    assert face.sum() > 100, "the top face is not in view"
    xyz = capture.cloud.xyz.reshape(h, w, 3)
    valid = face & np.isfinite(capture.depth)
    n = int(valid.sum())
    table = scene.table.height
    measured = float(np.median(xyz[valid][:, 2])) - table if n else float("nan")

    z = float(np.nanmax(truth.depth[face]))
    fb = capture.intrinsics.fx * sensor.calibration.baseline
    report = compare(sensor.calibration, sensor.rig, 0, 0.0, 0.0, 0.0, 0.0)
    eps = report.focal_rel_error + report.baseline_error / sensor.rig.baseline
    rays = capture.pose.rotation @ np.stack(
        [(np.nonzero(face)[1] - capture.intrinsics.cx) / capture.intrinsics.fx,
         (np.nonzero(face)[0] - capture.intrinsics.cy) / capture.intrinsics.fy, np.ones(int(face.sum()))])
    g = float(np.abs(rays[2]).max())  # d z_world / d depth along a pixel's ray
    cam = capture.pose.inverse().apply(true_world[face])
    r = float(np.hypot(cam[:, 0], cam[:, 1]).max())
    disparity = DISPARITY_BIAS_PX + 4.0 * MEDIAN_EFFICIENCY * DISPARITY_SIGMA_PX / math.sqrt(max(n, 1))
    bound = g * (z * eps + z * z / fb * disparity) + r * math.radians(report.rotation_error_deg)
    return BoxTop(measured, top_true - table, bound, n, n / max(int(face.sum()), 1))
