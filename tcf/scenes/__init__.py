"""Scene specifications (table, bin, objects), loading, validation and seeded generation.

``resolve_scene(cfg.scene)`` is the entry point: it reads a scene file or a fixed object
list, or runs the clutter generator, and validates the result (``world`` frame, SI units).
"""

from tcf.lazy import lazy_exports

# Lazy (PEP 562): the config schema's `tcf.scenes.spec` (every command) does not import the
# generator and the scene-file reader.
__getattr__, __dir__ = lazy_exports(__name__, {
    "clutter": ("generate_clutter",),
    "resolve": ("load_scene_file", "resolve_scene", "scene_to_dict", "validate_scene", "write_scene"),
    "spec": ("BinSpec", "ClutterSpec", "ObjectSpec", "SceneConfig", "SceneSpec", "TableSpec"),
})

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
