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


#: open3d's module that imports plotly and dash (a quarter of a second) for three drawing helpers tcf never calls.
OPEN3D_PLOTLY = "open3d.visualization.draw_plotly"
_OPEN3D_PLOTLY_NAMES = ("get_plotly_fig", "draw_plotly", "draw_plotly_server")


def _real_open3d_plotly() -> Any:
    """Import open3d's real ``draw_plotly`` module (plotly, dash) in place of the deferred one."""
    import importlib.machinery
    import importlib.util

    deferred = sys.modules.get(OPEN3D_PLOTLY)
    if deferred is not None and not getattr(deferred, "__tcf_deferred__", False):
        return deferred
    spec = importlib.machinery.PathFinder.find_spec(OPEN3D_PLOTLY, sys.modules["open3d.visualization"].__path__)
    assert spec is not None and spec.loader is not None, OPEN3D_PLOTLY
    module = importlib.util.module_from_spec(spec)
    sys.modules[OPEN3D_PLOTLY] = module
    spec.loader.exec_module(module)
    return module


class _DeferredOpen3dPlotly:
    """A meta-path finder and loader: ``open3d.visualization.draw_plotly`` becomes three stand-ins
    that import the real module (plotly, dash) when one of them is first called."""

    def find_spec(self, fullname: str, path: Any = None, target: Any = None) -> Any:
        if fullname != OPEN3D_PLOTLY:
            return None
        import importlib.util

        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec: Any) -> None:
        return None

    def exec_module(self, module: Any) -> None:
        module.__tcf_deferred__ = True
        for name in _OPEN3D_PLOTLY_NAMES:
            def stand_in(*args: Any, _name: str = name, **kwargs: Any) -> Any:
                return getattr(_real_open3d_plotly(), _name)(*args, **kwargs)

            stand_in.__name__ = name
            stand_in.__doc__ = f"open3d.visualization.{name}, imported with plotly and dash on this first call."
            setattr(module, name, stand_in)


def defer_open3d_plotly() -> None:
    """Make ``import open3d`` skip plotly and dash (0.25-0.3 s of CPU) until a plotly helper is called.

    For tcf's commands (:func:`tcf.app.hydra_app`): call it before open3d is imported; later it
    does nothing. ``open3d.visualization.draw_plotly(...)`` and its two siblings still work.
    """
    if "open3d" in sys.modules or any(isinstance(f, _DeferredOpen3dPlotly) for f in sys.meta_path):
        return
    sys.meta_path.insert(0, _DeferredOpen3dPlotly())
