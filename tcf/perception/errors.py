"""Typed errors of perception; all are :class:`tcf.errors.TcfError` (message + fix)."""

from __future__ import annotations

from tcf.errors import TcfError


class PerceptionError(TcfError):
    """Perception could not interpret the point cloud."""


class EmptyCloudError(PerceptionError):
    """The point cloud has no points at all."""


class NoValidPointsError(EmptyCloudError):
    """Every point of the cloud is NaN or infinite."""


class NoPlaneError(PerceptionError):
    """No table plane with enough inliers was found."""


class TableNotDominantError(NoPlaneError):
    """The largest plane of the cloud is not a table: it is tilted away from up (a wall, a big box side)."""


class CloudUnitsError(PerceptionError):
    """The cloud's coordinates are not metres (e.g. millimetres)."""


class SegmenterOutputError(PerceptionError):
    """The segmenter returned something other than one integer id per point."""
