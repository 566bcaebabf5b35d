"""The episode animation: frames from a fixed overview camera, written as ``episode.gif``.

:class:`OverviewRecorder` renders the robot backend's world (:meth:`RobotBackend.render`)
from a camera that sees the table, the bin and the arm: one frame when the episode starts
and one after a joint trajectory of the executor whenever ``output.animation_interval``
simulated seconds have passed since the last (a grasp gives about five). Frames are small
(``output.animation_width`` pixels wide, 4:3); what they cost the default episode is
measured in docs/results.md.

Frames: the camera is posed in ``world`` (the robot base frame, z up), looking at a
point between the table's centre and the bin from the far side of the table, ``0.6 m`` up.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from tcf.camera import CameraSpec, Intrinsics
from tcf.pose import Pose

log = logging.getLogger("tcf")

#: The animation's file name in the run folder.
ANIMATION_FILE = "episode.gif"


def overview_camera(scene: Any, width: int = 320) -> CameraSpec:
    """A fixed camera (pose in ``world``, 4:3, 60 degrees wide) seeing the table top and the bin of
    ``scene`` (a :class:`tcf.scenes.spec.SceneSpec`) from beyond the table's far edge."""
    if width < 32:
        from tcf.errors import ConfigError

        raise ConfigError(f"output.animation_width must be >= 32 pixels, got {width}", "give e.g. output.animation_width=320")
    table_c = np.array([*scene.table.center, scene.table.height], float)
    bin_c = np.array([*scene.bin.center, scene.bin.rim_height], float)
    target = 0.6 * table_c + 0.4 * bin_c
    # From the side opposite the robot (world +x), a little to +y, looking down about 40 degrees.
    eye = target + np.array([0.62, 0.22, 0.6])
    height = max(int(round(width * 0.75)), 24)
    return CameraSpec(Intrinsics.from_fov(width, height, 60.0, 47.0), Pose.look_at(eye, target, child="overview"),
                      near=0.05, far=6.0, name="overview")


class OverviewRecorder:
    """Collects overview frames while an episode runs and writes them as a GIF.

    Wraps the robot's ``execute_trajectory`` (instance attribute, the class is untouched) to
    take a frame after a trajectory when ``interval`` simulated seconds have passed since the
    last frame (a grasp gives about five, a push two or three); :meth:`frame` takes one on
    demand. Rendering errors are logged once and stop the recording: the animation is never a
    reason for an episode to fail.
    """

    def __init__(self, robot: Any, camera: CameraSpec, interval: float = 4.0, max_frames: int = 400) -> None:
        self.robot = robot
        self.camera = camera
        self.interval = float(interval)  # simulated s between frames, at least
        self.max_frames = int(max_frames)
        self._last = -np.inf  # sim time of the last frame
        self.frames: list[np.ndarray] = []
        self.render_time = 0.0  # wall-clock s spent rendering
        self.failed: str = ""
        self._original: Callable[..., Any] | None = None

    def start(self) -> OverviewRecorder:
        """Take the first frame and hook the robot's trajectories; returns self."""
        original = self.robot.execute_trajectory
        self._original = original

        def execute_trajectory(*args: Any, **kwargs: Any) -> Any:
            result = original(*args, **kwargs)
            if self._sim_time() - self._last >= self.interval:
                self.frame()
            return result

        self.robot.execute_trajectory = execute_trajectory
        self.frame()
        return self

    def stop(self) -> None:
        """Unhook the robot (its class's ``execute_trajectory`` is used again)."""
        if self._original is not None:
            try:
                del self.robot.execute_trajectory
            except AttributeError:
                pass
            self._original = None

    def _sim_time(self) -> float:
        try:
            clock = self.robot.sim_time  # a property of tcf.sim backends, a method in the protocol
            return float(clock() if callable(clock) else clock)
        except Exception:  # noqa: BLE001 - a backend without a clock: a frame per trajectory
            self._last = -np.inf
            return np.inf

    def frame(self) -> None:
        """Render one (H, W, 3) uint8 RGB overview frame (skipped past ``max_frames`` or after a failure)."""
        if self.failed or len(self.frames) >= self.max_frames:
            return
        t0 = time.perf_counter()
        self._last = self._sim_time()
        try:
            self.frames.append(np.ascontiguousarray(self.robot.render(self.camera).rgb[:, :, :3], dtype=np.uint8))
        except Exception as exc:  # noqa: BLE001 - a picture is never worth an episode
            self.failed = f"{type(exc).__name__}: {exc}"
            log.warning("animation: overview render failed, no more frames: %s", self.failed)
        self.render_time += time.perf_counter() - t0

    def write(self, path: str | Path, fps: float = 4.0) -> Path | None:
        """Write the frames as an animated GIF (looping, ``fps`` frames per second); None without frames."""
        if not self.frames:
            return None
        import imageio.v3 as iio

        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp")
        # Pillow's GIF writer (one duration in ms: it fails on a list when it merges identical
        # frames); the last frame is repeated to hold it about 2 s.
        hold = max(int(round(2.0 * fps)) - 1, 0)
        frames = np.stack(self.frames + [self.frames[-1]] * hold)
        iio.imwrite(tmp, frames, extension=".gif", duration=int(round(1000 / fps)), loop=0)
        tmp.replace(path)
        return path
