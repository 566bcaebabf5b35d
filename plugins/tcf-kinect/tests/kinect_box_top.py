"""The acceptance measurement: a box's top height from a Kinect capture, with its error bound.

Shared by the analytic-renderer and the PyBullet tests. Frames: ``world`` (z up, m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tcf.camera import depth_to_points
from tcf.interfaces.robot import RobotBackend
from tcf.scenes.spec import BinSpec, ObjectSpec, SceneSpec, TableSpec
from tcf_kinect.noise import axial_sigma, depth_discontinuities, dilate, quantisation_step
from tcf_kinect.sensor import KinectSensor

# Std of the median of N normal samples is sqrt(pi / 2) sigma / sqrt(N).
MEDIAN_EFFICIENCY = float(np.sqrt(np.pi / 2.0))


def single_box_scene(size: list[float], xy: list[float], yaw: float = 0.0, table_height: float = 0.0) -> SceneSpec:
    """A table whose top is at ``table_height`` (m) with one box ``size`` (m) standing at ``xy``."""
    return SceneSpec(
        name="kinect-box-top",
        table=TableSpec(height=table_height),
        bin=BinSpec(),
        objects=[
            ObjectSpec(
                name="box",
                shape="box",
                size=list(size),
                position=[xy[0], xy[1], table_height + size[2] / 2.0],
                rpy=[0.0, 0.0, yaw],
            )
        ],
    )


@dataclass
class BoxTop:
    """A measured box height above the table and the bound its error must respect (m).

    Attributes:
        measured: median world z of the box's top-face points minus the table height.
        expected: the box's true top (from the backend's pose) minus the table height.
        bound: g (q/2 + 4 sqrt(pi/2) sigma / sqrt(N) + sqrt(pi/2) sigma eps / (1 - eps)), where at
            the farthest top-face z-depth q is the quantisation step and sigma = sigma_z(z) the
            model's per-pixel depth std; N the valid top-face points; eps the share of them
            within the lateral-noise band of an edge (one-sided outliers: they may read the
            table); g the largest |d z_world / d depth| over the face's rays (< 1).
            Terms: worst-case quantisation bias, 4 standard errors of the median, and the
            median's shift by a fraction eps of outliers.
        n_points: N.
        depth: the farthest true z-depth of the face (m).
    """

    measured: float
    expected: float
    bound: float
    n_points: int
    depth: float

    @property
    def error(self) -> float:
        """measured - expected (m)."""
        return self.measured - self.expected


def measure_box_top(robot: RobotBackend, sensor: KinectSensor, scene: SceneSpec, name: str = "box") -> BoxTop:
    """Capture ``scene`` (already loaded in ``robot``) and measure box ``name``'s top height."""
    capture = sensor.capture(robot)
    truth = capture.truth
    assert truth is not None
    obj = next(o for o in scene.objects if o.name == name)
    pose = robot.object_poses()[name]
    # Top of the (upright) box in world: centre plus the half extents' reach along world z.
    top_true = float(pose.translation[2] + np.abs(pose.rotation[2, :]) @ (np.asarray(obj.size) / 2.0))

    body = next(i for i, n in truth.body_names.items() if n == name)
    seg = truth.segmentation.reshape(-1)
    true_world = capture.pose.apply(depth_to_points(truth.depth, capture.intrinsics))
    # The top face: the box's pixels whose true surface point is at the top (the side faces
    # the oblique camera sees are not).
    face = (seg == body) & (np.abs(true_world[:, 2] - top_true) < 1e-3)
    valid = face & capture.cloud.finite_mask()
    n = int(valid.sum())
    assert n > 100, f"only {n} top-face points of {name} were measured"
    measured = float(np.median(capture.cloud.xyz[valid, 2])) - scene.table.height

    cfg, k = sensor.config, capture.intrinsics
    z_far = float(np.nanmax(truth.depth.reshape(-1)[face]))
    q = float(quantisation_step(z_far, k.fx, cfg.baseline, cfg.disparity_step_px))
    sigma = float(axial_sigma(z_far, cfg.axial_sigma_a, cfg.axial_sigma_b, cfg.axial_sigma_z0))
    band = dilate(depth_discontinuities(truth.depth, cfg.edge_jump), cfg.edge_band_px).reshape(-1)
    eps = float((band & valid).sum() / n)
    h, w = truth.depth.shape
    v, u = np.divmod(np.nonzero(valid)[0], w)
    rays = np.stack([(u - k.cx) / k.fx, (v - k.cy) / k.fy, np.ones(n)], axis=1)
    g = float(np.abs(rays @ capture.pose.rotation[2, :]).max())
    bound = g * (q / 2.0 + 4.0 * MEDIAN_EFFICIENCY * sigma / np.sqrt(n) + MEDIAN_EFFICIENCY * sigma * eps / (1.0 - eps))
    return BoxTop(measured, top_true - scene.table.height, bound, n, z_far)
