"""Perception: tabletop extraction, outlier filtering and object modelling (thesis Sec. 4.3-4.4.1).

Pure functions of numpy arrays (metres, in the cloud's frame); no robot backend, no Hydra.
The segmenter is whatever :class:`tcf.interfaces.segmenter.Segmenter` the caller passes.
"""

from typing import TYPE_CHECKING

from tcf.lazy import lazy_exports

# Imported on first use, so that tcf.perception.config (every command's config) costs no SciPy or open3d.
__getattr__, __dir__ = lazy_exports(__name__, {
    "config": ("PerceptionConfig",),
    "errors": ("CloudUnitsError", "EmptyCloudError", "NoPlaneError", "NoValidPointsError", "PerceptionError",
               "SegmenterOutputError", "TableNotDominantError"),
    "filtering": ("statistical_outlier_mask",),
    "modelling": ("model_object", "model_objects", "pushing_directions", "top_surface_mask"),
    "pipeline": ("PerceptionResult", "perceive"),
    "tabletop": ("Tabletop", "extract_tabletop", "orient_plane"),
})

if TYPE_CHECKING:
    from tcf.perception.config import PerceptionConfig
    from tcf.perception.errors import (
        CloudUnitsError,
        EmptyCloudError,
        NoPlaneError,
        NoValidPointsError,
        PerceptionError,
        SegmenterOutputError,
        TableNotDominantError,
    )
    from tcf.perception.filtering import statistical_outlier_mask
    from tcf.perception.modelling import model_object, model_objects, pushing_directions, top_surface_mask
    from tcf.perception.pipeline import PerceptionResult, perceive
    from tcf.perception.tabletop import Tabletop, extract_tabletop, orient_plane


__all__ = [
    "CloudUnitsError",
    "EmptyCloudError",
    "NoPlaneError",
    "NoValidPointsError",
    "PerceptionConfig",
    "PerceptionError",
    "PerceptionResult",
    "SegmenterOutputError",
    "TableNotDominantError",
    "Tabletop",
    "extract_tabletop",
    "model_object",
    "model_objects",
    "orient_plane",
    "perceive",
    "pushing_directions",
    "statistical_outlier_mask",
    "top_surface_mask",
]
