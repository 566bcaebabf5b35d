"""tcf, the Table Clearing Framework: push-grasp task planning for cluttered tables.

The Python API (:mod:`tcf.api`)::

    import tcf
    seen = tcf.perceive("scan.ply")                 # or tcf.perceive(scene="clutter", seed=1)
    answer = tcf.plan(seen, planner="native")
    episode = tcf.run_episode(scene="clutter", **{"scene.num_objects": 3})

The names below load :mod:`tcf.api` on first use, so ``import tcf`` stays cheap for the
commands and plugins that import a submodule.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tcf.api import Episode, PerceivedObject, Perception, PlanAnswer, compose, perceive, plan, run_episode
    from tcf.errors import TcfError

__all__ = ["Episode", "PerceivedObject", "Perception", "PlanAnswer", "TcfError", "compose", "perceive", "plan",
           "run_episode", "__version__"]


def __getattr__(name: str) -> Any:
    """The API's names, imported when first asked for (PEP 562)."""
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            return version("tcf-clearing")
        except PackageNotFoundError:  # a source tree on sys.path, not installed
            return "0+unknown"
    if name == "TcfError":
        from tcf.errors import TcfError

        return TcfError
    if name in __all__:
        from tcf import api

        return getattr(api, name)
    raise AttributeError(f"module 'tcf' has no attribute {name!r}")
