"""Lazy package exports (PEP 562): a package names its public objects without importing them.

``from tcf.perception import perceive`` still works; the submodule is imported on that first
access, not when ``tcf.perception.config`` (which every command's config reads) is imported.
Start-up of ``tcf-plan`` must not pay for SciPy, open3d or an engine it never calls.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any, Callable


def lazy_exports(
    package: str, exports: dict[str, tuple[str, ...]]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` whose ``exports`` map submodule -> public names.

    Assign them at the package's top level: ``__getattr__, __dir__ = lazy_exports(__name__, {...})``.
    An attribute is imported from ``package.<submodule>`` on first access and cached in the package.
    """
    where = {name: module for module, names in exports.items() for name in names}

    def __getattr__(name: str) -> Any:
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *where})

    return __getattr__, __dir__
