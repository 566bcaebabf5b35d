"""A noise-free depth camera: the renderer's exact z-depth as a point cloud in ``world``."""

from __future__ import annotations

import math
import time

from tcf.camera import CameraSpec, Intrinsics, cloud_from_depth
from tcf.interfaces.robot import RobotBackend
from tcf.interfaces.sensor import Capture
from tcf.pose import Pose
from tcf.registry import BuildContext

from tcf_example_plugin.plugin import IdealDepthConfig


class IdealDepthSensor:
    """Satisfies :class:`tcf.interfaces.DepthSensor`; no randomness, so no seed is needed."""

    def __init__(self, cfg: IdealDepthConfig) -> None:
        fov_y = math.degrees(2 * math.atan(math.tan(math.radians(cfg.fov_deg) / 2) * cfg.height / cfg.width))
        self.camera = CameraSpec(
            Intrinsics.from_fov(cfg.width, cfg.height, cfg.fov_deg, fov_y),
            Pose.look_at(cfg.position, cfg.look_at, child="ideal_depth"),
            name="ideal_depth",
        )

    def capture(self, robot: RobotBackend) -> Capture:
        """Render through ``robot`` and return the exact cloud in ``world`` (m)."""
        t0 = time.perf_counter()
        frame = robot.render(self.camera)
        t1 = time.perf_counter()
        cloud = cloud_from_depth(frame.depth, frame.rgb, self.camera)
        return Capture(
            cloud=cloud,
            rgb=frame.rgb,
            depth=frame.depth,
            intrinsics=self.camera.intrinsics,
            pose=self.camera.pose,
            truth=frame,
            timings={"render": t1 - t0, "cloud": time.perf_counter() - t1},
        )


def create(cfg: IdealDepthConfig, ctx: BuildContext) -> IdealDepthSensor:
    """The factory named in the registration: ``(config, build context) -> backend``."""
    return IdealDepthSensor(cfg)
