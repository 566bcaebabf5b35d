"""Scene specifications (table, bin, objects), loading, validation and seeded generation.

``resolve_scene(cfg.scene)`` is the entry point: it reads a scene file or a fixed object
list, or runs the clutter generator, and validates the result (``world`` frame, SI units).
"""

from tcf.scenes.clutter import generate_clutter
from tcf.scenes.resolve import load_scene_file, resolve_scene, scene_to_dict, validate_scene, write_scene
from tcf.scenes.spec import BinSpec, ClutterSpec, ObjectSpec, SceneConfig, SceneSpec, TableSpec

__all__ = [
    "BinSpec",
    "ClutterSpec",
    "ObjectSpec",
    "SceneConfig",
    "SceneSpec",
    "TableSpec",
    "generate_clutter",
    "load_scene_file",
    "resolve_scene",
    "scene_to_dict",
    "validate_scene",
    "write_scene",
]
