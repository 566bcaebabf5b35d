"""The one registry of backends: kind -> name -> lazy spec.

Plugins add :class:`BackendSpec` entries through the ``tcf_register_backends`` hook
(:mod:`tcf.hookspecs`). A spec holds the factory as a ``"module:attr"`` string, the
config dataclass and the import names it needs, so listing plugins or composing a config
never imports an engine. :func:`get_registry` discovers the plugins of the entry-point
group ``tcf`` once per process; a plugin whose module fails to import is kept in
``Registry.broken`` with its error and never breaks the others.

Environment switches, as pytest's: ``TCF_DISABLE_PLUGIN_AUTOLOAD=1`` stops entry-point
discovery; ``TCF_PLUGINS=a,b`` loads the entry points (or importable modules) named.
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.metadata as metadata
import importlib.util
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

import pluggy

from tcf.errors import PluginError, PluginNotFoundError, PluginUnavailableError
from tcf.hookspecs import PROJECT, TcfHookSpecs

#: What a plugin's import or hook may raise and still be contained as a broken plugin: any
#: exception, and the two BaseExceptions a module can raise on import on purpose or by accident
#: (``sys.exit()`` in a module body; a ``KeyboardInterrupt`` raised by the module itself).
PLUGIN_FAILURES: tuple[type[BaseException], ...] = (Exception, SystemExit, KeyboardInterrupt)

KIND_NAMES = ("sensor", "segmenter", "collision", "planner", "reachability", "robot", "strategy", "action",
              "predictor")
ENTRY_POINT_GROUP = "tcf"


@dataclass(frozen=True)
class BackendSpec:
    """A lazily loaded backend of one kind.

    Attributes:
        kind: one of ``KIND_NAMES``.
        name: the name users select it by (``robot=pybullet``).
        factory: ``"module:attr"`` of a callable ``(cfg, ctx) -> backend``.
        config: the dataclass of its parameters; its field ``name`` defaults to ``name``.
        requires: import names the backend needs (checked before the factory is imported).
        description: one line for ``tcf-plugins``.
        plugin: the entry point (or module) that registered it.
        distribution, version: the installed distribution that provides it.
    """

    kind: str
    name: str
    factory: str
    config: type
    requires: tuple[str, ...] = ()
    description: str = ""
    plugin: str = ""
    distribution: str = ""
    version: str = ""


@dataclass(frozen=True)
class BrokenPlugin:
    """An entry point whose module (or hook) raised: shown by ``tcf-plugins`` and in selection errors."""

    plugin: str
    distribution: str
    version: str
    error: str


@dataclass
class BuildContext:
    """What a factory gets besides its config: the run's seed and folder, and built parts."""

    seed: int = 0
    run_dir: Path | None = None
    robot: Any = None


def _missing_imports(requires: Iterable[str]) -> list[str]:
    missing = []
    for mod in requires:
        try:
            if importlib.util.find_spec(mod) is None:
                missing.append(mod)
        except (ImportError, ValueError):
            missing.append(mod)
    return missing


class Registry:
    """kind -> name -> :class:`BackendSpec`, plus the plugins that failed to load."""

    def __init__(self) -> None:
        self._specs: dict[str, dict[str, BackendSpec]] = {k: {} for k in KIND_NAMES}
        self.broken: list[BrokenPlugin] = []
        # (kind, name) -> every spec registered under that name by different plugins (see conflict())
        self.conflicts: dict[tuple[str, str], list[BackendSpec]] = {}
        self._source: tuple[str, str, str] = ("", "", "")

    # registration ------------------------------------------------------------------
    def add(
        self,
        kind: str,
        name: str,
        *,
        factory: str,
        config: type,
        requires: Iterable[str] = (),
        description: str = "",
    ) -> BackendSpec:
        """Register a backend (called from a plugin's ``tcf_register_backends``)."""
        if kind not in self._specs:
            raise PluginError(
                f"plugin {self._source[0] or '?'} registers unknown kind {kind!r}",
                f"use one of {', '.join(KIND_NAMES)}",
            )
        if ":" not in factory:
            raise PluginError(f"{kind} backend {name!r}: factory {factory!r} is not 'module:attr'")
        if not dataclasses.is_dataclass(config):
            raise PluginError(f"{kind} backend {name!r}: config {config!r} is not a dataclass")
        fields = {f.name: f for f in dataclasses.fields(config)}
        if "name" not in fields or fields["name"].default != name:
            raise PluginError(
                f"{kind} backend {name!r}: config {config.__name__} needs a field `name: str = {name!r}`"
            )
        previous = self._specs[kind].get(name)
        plugin, dist, version = self._source
        spec = BackendSpec(kind, name, factory, config, tuple(requires), description, plugin, dist, version)
        if previous is not None and previous.plugin != plugin:
            # Neither wins: whichever entry point loads first would silently take the name (a
            # third party's "pybullet" replaced the real one). Selecting it is an error naming both.
            self.conflicts.setdefault((kind, name), [previous]).append(spec)
            return spec
        self._specs[kind][name] = spec
        return spec

    def conflict(self, kind: str, name: str) -> PluginError | None:
        """The error for a backend name two plugins register (None when only one does).

        Every run that selects the name gets it, naming every distribution and entry point that
        registers it; ``tcf-plugins`` shows it on each of their rows.
        """
        specs = self.conflicts.get((kind, name))
        if not specs:
            return None
        who = " and ".join(f"{s.distribution or '?'} (entry point {s.plugin or '?'})" for s in specs)
        return PluginError(
            f"{kind} backend {name!r} is registered by {len(specs)} plugins: {who}; tcf uses neither, so that "
            "neither can silently replace the other",
            f"uninstall the distribution that should not provide {kind} {name!r} "
            "(`pip uninstall NAME`; `tcf-plugins` lists both), or rename its backend",
        )

    # lookup ------------------------------------------------------------------------
    def names(self, kind: str) -> list[str]:
        """Registered backend names of ``kind``, sorted."""
        return sorted(self._specs[kind])

    def specs(self) -> list[BackendSpec]:
        """Every registered spec, by kind then name."""
        return [self._specs[k][n] for k in KIND_NAMES for n in sorted(self._specs[k])]

    def get(self, kind: str, name: str) -> BackendSpec:
        """The spec of ``kind``/``name``; a :class:`PluginNotFoundError` lists the choices."""
        if kind not in self._specs:
            raise PluginNotFoundError(f"unknown backend kind {kind!r}", f"use one of {', '.join(KIND_NAMES)}")
        try:
            spec = self._specs[kind][name]
        except KeyError:
            raise self.not_found(kind, name) from None
        clash = self.conflict(kind, name)
        if clash is not None:
            raise clash
        return spec

    def not_found(self, kind: str, name: str) -> PluginError:
        """The error for selecting an unregistered ``kind``/``name`` (mentions broken plugins of that name)."""
        for b in self.broken:
            if b.plugin == name or b.plugin.split(".")[0] == name:
                others = ", ".join(self.names(kind)) or "none installed"
                return PluginUnavailableError(
                    f"{kind} plugin {name!r} (distribution {b.distribution or '?'}) failed to load: {b.error}",
                    f"install the missing package or fix {b.distribution or name} (`tcf-plugins` shows every "
                    f"plugin's status), or choose an available {kind}: {others}",
                )
        choices = ", ".join(self.names(kind)) or "none installed"
        select = "list the kinds with actions=[grasp,push,...]" if kind == "action" else f"choose one with {kind}=NAME"
        return PluginNotFoundError(
            f"unknown {kind} {name!r}; available: {choices}",
            f"{select}, or install the plugin that provides it (see `tcf-plugins`)",
        )

    def missing_imports(self, spec: BackendSpec) -> list[str]:
        """The required imports of ``spec`` that are not installed (cheap: no import)."""
        return _missing_imports(spec.requires)

    def import_error(self, spec: BackendSpec) -> str | None:
        """Really import the spec's requirements and factory module; the error text, or None."""
        for mod in (*spec.requires, spec.factory.split(":")[0]):
            try:
                importlib.import_module(mod)
            except PLUGIN_FAILURES as exc:  # a broken native library raises OSError, ImportError, ...
                return f"import {mod}: {type(exc).__name__}: {exc}"
        return None

    # instantiation -----------------------------------------------------------------
    def load_factory(self, spec: BackendSpec) -> Callable[..., Any]:
        """Import the factory of ``spec``, with a clear error naming a missing package."""
        missing = self.missing_imports(spec)
        if missing:
            dist = spec.distribution or spec.plugin
            raise PluginUnavailableError(
                f"{spec.kind} backend {spec.name!r} needs the Python package(s) {', '.join(missing)}, "
                "which are not installed",
                f"pip install {' '.join(missing)} (or reinstall {dist} with its dependencies: `make setup`)",
            )
        module_name, _, attr = spec.factory.partition(":")
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            raise PluginUnavailableError(
                f"{spec.kind} backend {spec.name!r}: importing {module_name} failed: missing package {exc.name!r}",
                f"pip install {exc.name}",
            ) from exc
        except ImportError as exc:
            raise PluginUnavailableError(
                f"{spec.kind} backend {spec.name!r}: importing {module_name} failed: {exc}",
                "reinstall the plugin's dependencies (`make setup`); a native library may be missing",
            ) from exc
        except PLUGIN_FAILURES as exc:  # a module that raises on import (RuntimeError, OSError, SystemExit, ...)
            dist = spec.distribution or spec.plugin or module_name
            raise PluginUnavailableError(
                f"{spec.kind} backend {spec.name!r}: importing {module_name} raised {type(exc).__name__}: {exc}",
                f"fix or reinstall {dist} (`tcf-plugins` shows every backend's status), "
                f"or choose another {spec.kind} with {spec.kind}=NAME",
            ) from exc
        try:
            return getattr(module, attr)
        except AttributeError:
            raise PluginError(
                f"{spec.kind} backend {spec.name!r}: {module_name} has no attribute {attr!r}",
                f"fix the factory '{spec.factory}' registered by {spec.distribution or spec.plugin or 'its plugin'}",
            ) from None

    def create(self, kind: str, cfg: Any, ctx: BuildContext | None = None) -> Any:
        """Build the backend selected by ``cfg`` (a dataclass or a mapping with ``name``)."""
        name = cfg.name if hasattr(cfg, "name") else cfg["name"]
        spec = self.get(kind, name)
        if not isinstance(cfg, spec.config):
            cfg = to_dataclass(cfg, spec.config)
        return self.load_factory(spec)(cfg, ctx or BuildContext())


def to_dataclass(cfg: Any, schema: type) -> Any:
    """Convert an OmegaConf node or a dict to ``schema`` (a dataclass), validating keys and types."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    from tcf.errors import ConfigError

    try:
        node = OmegaConf.merge(OmegaConf.structured(schema), cfg)
        return OmegaConf.to_object(node)
    except OmegaConfBaseException as exc:
        msg = str(exc).splitlines()[0]
        keys = ", ".join(f.name for f in dataclasses.fields(schema))
        raise ConfigError(
            f"invalid config for {schema.__name__}: {msg}",
            f"use only its keys ({keys}) with values of the types it declares",
        ) from exc


def _entry_points() -> list[metadata.EntryPoint]:
    return sorted(metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda ep: ep.name)


def discover(autoload: bool | None = None, extra: Iterable[str] | None = None) -> Registry:
    """Build a registry from the ``tcf`` entry points and ``TCF_PLUGINS``, isolating broken plugins."""
    if autoload is None:
        autoload = os.environ.get("TCF_DISABLE_PLUGIN_AUTOLOAD", "") in ("", "0")
    if extra is None:
        extra = [p.strip() for p in os.environ.get("TCF_PLUGINS", "").split(",") if p.strip()]
    extra = list(extra)

    pm = pluggy.PluginManager(PROJECT)
    pm.add_hookspecs(TcfHookSpecs)
    registry = Registry()
    loaded: list[tuple[object, tuple[str, str, str]]] = []

    def load(label: str, dist: str, version: str, loader: Callable[[], object]) -> None:
        try:
            module = loader()
            pm.register(module, name=label)
        except PLUGIN_FAILURES as exc:
            registry.broken.append(BrokenPlugin(label, dist, version, f"{type(exc).__name__}: {exc}"))
            return
        loaded.append((module, (label, dist, version)))

    eps = {ep.name: ep for ep in _entry_points()}
    for ep in eps.values():
        if autoload or ep.name in extra:
            dist = ep.dist.name if ep.dist else ""
            version = ep.dist.version if ep.dist else ""
            load(ep.name, dist, version, ep.load)
    for name in extra:
        if name not in eps:
            load(name, "", "", lambda name=name: importlib.import_module(name))

    # Call each plugin's hook on its own, so a spec knows its plugin and one bad hook is isolated.
    for module, source in loaded:
        others = [m for m, _ in loaded if m is not module]
        caller = pm.subset_hook_caller("tcf_register_backends", remove_plugins=others)
        registry._source = source
        try:
            caller(registry=registry)
        except PLUGIN_FAILURES as exc:
            registry.broken.append(BrokenPlugin(source[0], source[1], source[2], f"{type(exc).__name__}: {exc}"))
    registry._source = ("", "", "")
    return registry


_REGISTRY: Registry | None = None


def get_registry(refresh: bool = False) -> Registry:
    """The process-wide registry, discovered on first use."""
    global _REGISTRY
    if _REGISTRY is None or refresh:
        _REGISTRY = discover()
    return _REGISTRY
