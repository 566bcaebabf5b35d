"""pluggy hook specifications of tcf (project name ``"tcf"``).

A plugin is a module registered under the entry-point group ``tcf``; it implements
``tcf_register_backends`` to add lazy backend specs to the registry. The module must
import nothing heavy (no engine): the engine is imported inside the factory.

Example (``my_plugin/plugin.py``)::

    from tcf.hookspecs import hookimpl

    @hookimpl
    def tcf_register_backends(registry):
        registry.add("sensor", "my_sensor", factory="my_plugin.sensor:create",
                     config=MySensorConfig, requires=["numpy"])
"""

from __future__ import annotations

import pluggy

PROJECT = "tcf"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


class TcfHookSpecs:
    """The hooks a tcf plugin may implement."""

    @hookspec
    def tcf_register_backends(self, registry) -> None:  # type: ignore[no-untyped-def]
        """Add backend specs with ``registry.add(kind, name, factory=..., config=..., requires=...)``."""
