"""The tcf entry point of tcf-kinect: registers the ``kinect`` sensor lazily (imports no engine)."""

from __future__ import annotations

from tcf.hookspecs import hookimpl
from tcf_kinect.config import KinectConfig


@hookimpl
def tcf_register_backends(registry) -> None:  # type: ignore[no-untyped-def]
    """Add the ``sensor``/``kinect`` backend spec."""
    registry.add(
        "sensor",
        "kinect",
        factory="tcf_kinect.sensor:create",
        config=KinectConfig,
        requires=["numpy"],
        description="simulated Kinect v1: 640x480 z-depth from the robot's renderer with structured-light "
        "noise (disparity quantisation, axial and edge noise, projector shadow, 0.5-4 m range)",
    )
