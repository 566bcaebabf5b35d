"""The tcf entry point of tcf-stereo: registers the ``stereo`` sensor lazily (imports no OpenCV)."""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_stereo.config import StereoConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the ``sensor``/``stereo`` backend spec."""
    registry.add(
        "sensor",
        "stereo",
        factory="tcf_stereo.sensor:create",
        config=StereoConfig,
        requires=["numpy", "cv2"],
        description="simulated stereo rig (two rendered cameras, 13 cm vertical baseline): chessboard "
        "calibration, rectification, OpenCV BM/SGBM matching, specular saturation and sensor noise",
    )
