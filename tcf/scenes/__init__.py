"""Scene specifications (table, bin, objects), loading and seeded generation."""

from tcf.scenes.spec import BinSpec, ClutterSpec, ObjectSpec, SceneConfig, SceneSpec, TableSpec

__all__ = ["BinSpec", "ClutterSpec", "ObjectSpec", "SceneConfig", "SceneSpec", "TableSpec"]
