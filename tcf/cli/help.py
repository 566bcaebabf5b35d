"""``--help`` and ``--version`` of the tcf commands, answered before Hydra composes a config.

Every tcf command's help is its primary config's ``hydra.help.template`` (``conf/config.yaml``,
``conf/perceive.yaml``, ``conf/plan.yaml``, ``conf/bench.yaml``; a plugin command's structured
config may carry one too, as ``tcf-calibrate``'s does): one paragraph, the config groups a user
chooses with the options installed here, examples and pointers. Two interpolations fill in what
the registry knows:

``${tcf.help_groups:robot,sensor,...}``  one line per group: a short description, then its
                                         options (registered backends, YAML presets in
                                         ``conf/<group>/``, ConfigStore entries; internal schema
                                         entries such as ``base`` hidden), ``*`` on the default,
                                         ``(unavailable)`` on a backend whose imports are missing;
``${tcf.help_names:action}``             the registered backend names of one kind.

:func:`answer` prints the help (and ``--version``: tcf's version and every plugin
distribution's, from the ``tcf`` entry points) without composing a config, so both stay fast;
the same template also works through Hydra's own ``--help`` (the resolvers are registered by
:func:`register_help_resolvers`). Hydra's flags stay behind ``--hydra-help``.
"""

from __future__ import annotations

import re
import string
import sys
import textwrap
from importlib import metadata
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

HELP_FLAGS = ("--help", "-h")
VERSION_FLAG = "--version"
WIDTH = 100  # columns the group lines are wrapped to
GROUPS_RESOLVER = "tcf.help_groups"
NAMES_RESOLVER = "tcf.help_names"
#: ConfigStore entries no user selects: the schemas under a group's presets (``scene: base``, ``faults: base``).
INTERNAL_OPTIONS = frozenset({"base"})
#: One line per config group a user chooses.
GROUP_DESCRIPTIONS = {
    "robot": "simulated robot and world",
    "sensor": "depth sensor",
    "segmenter": "point-cloud segmentation",
    "collision": "collision checker of the state generator",
    "planner": "symbolic planner (backends and presets)",
    "reachability": "reachability checker",
    "strategy": "how the next action is decided",
    "predictor": "look-ahead before a push",
    "scene": "the table (or scene.file=FILE.yaml)",
    "rules": "tcf's rules or the thesis's literal ones",
    "perception": "perception preset (real: a real sensor's data)",
    "faults": "injected execution faults (Sec. 7)",
    "bench": "the benchmark to run",
    "experiment": "a prepared sweep (run it with -m)",
}
_INTERPOLATION = re.compile(r"\$\{(tcf\.help_groups|tcf\.help_names):([^}]*)\}")


def wanted(argv: Sequence[str]) -> str | None:
    """``"help"``, ``"version"`` or None: what the command line (``argv[0]`` the program) asks first.

    ``--hydra-help`` and anything after ``--`` are left to Hydra.
    """
    for arg in argv[1:]:
        if arg == "--":
            return None
        if arg in HELP_FLAGS:
            return "help"
        if arg == VERSION_FLAG:
            return "version"
    return None


def answer(prog: str, config_name: str, argv: Sequence[str] | None = None,
           options: Mapping[str, Iterable[str]] | None = None) -> bool:
    """Print ``prog``'s help or version when ``argv`` asks for it; True when it did.

    Args:
        prog: the command's name (``tcf-plan``).
        config_name: its primary config (``plan``: ``conf/plan.yaml`` or a ConfigStore entry).
        argv: the command line, ``sys.argv`` when None.
        options: extra options per group the ConfigStore does not hold yet (``tcf-bench``'s benchmarks).

    A config without a ``hydra.help.template`` of its own gets Hydra's help (False is returned).
    """
    argv = sys.argv if argv is None else argv
    what = wanted(argv)
    if what == "version":
        sys.stdout.write(version_text(prog) + "\n")
        return True
    if what == "help":
        text = render_help(config_name, options)
        if text is None:
            return False
        sys.stdout.write(text.rstrip("\n") + "\n")
        return True
    return False


# --- versions ---------------------------------------------------------------------------------


def _core_module(value: str) -> bool:
    return value.split(":", 1)[0].split(".", 1)[0] == "tcf"


def _entry_points(group: str, installed: metadata.EntryPoints | None = None) -> list[metadata.EntryPoint]:
    """The entry points of ``group``, from ``installed`` (one scan of the metadata) when given."""
    return list((installed if installed is not None else metadata.entry_points()).select(group=group))


def core_distribution(installed: metadata.EntryPoints | None = None) -> tuple[str, str]:
    """(name, version) of the installed distribution that provides the ``tcf`` package.

    Found through its entry points in the ``tcf`` group (the built-in strategies and actions
    register as plugins do), else :func:`importlib.metadata.packages_distributions`; never by a
    hard-coded distribution name.
    """
    for ep in _entry_points("tcf", installed):
        if ep.dist is not None and _core_module(ep.value):
            return ep.dist.name, ep.dist.version
    for name in metadata.packages_distributions().get("tcf", []):
        try:
            return name, metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return "tcf", "unknown (not installed: run `make setup`)"


def plugin_distributions(installed: metadata.EntryPoints | None = None) -> list[tuple[str, str, list[str]]]:
    """(distribution, version, entry-point names) of every plugin distribution of the ``tcf`` group, sorted.

    Read from the entry points' metadata: nothing is imported (``tcf-plugins`` checks that each works).
    """
    found: dict[str, tuple[str, list[str]]] = {}
    for ep in _entry_points("tcf", installed):
        if _core_module(ep.value):  # the core's own (strategies, actions), whatever its distribution is called
            continue
        name = ep.dist.name if ep.dist is not None else f"({ep.value.split(':')[0]})"
        version = ep.dist.version if ep.dist is not None else "?"
        found.setdefault(name, (version, []))[1].append(ep.name)
    return [(name, version, sorted(eps)) for name, (version, eps) in sorted(found.items())]


def version_text(prog: str) -> str:
    """What ``PROG --version`` prints: the command's distribution, tcf's, the plugins', Hydra's and Python's.

    Only metadata is read (one scan of the installed entry points); no plugin is imported.
    """
    installed = metadata.entry_points()
    core, core_version = core_distribution(installed)
    lines = []
    scripts = _entry_points("console_scripts", installed)
    own = next((ep.dist for ep in scripts if ep.name == prog and ep.dist is not None), None)
    if own is not None and own.name != core:
        lines.append(f"{prog} {own.version} (distribution {own.name})")
        lines.append(f"tcf {core_version} (distribution {core})")
    else:
        lines.append(f"{prog} {core_version} (distribution {core})")
    plugins = plugin_distributions(installed)
    if plugins:
        width = max(len(name) for name, _, _ in plugins)
        lines.append("plugins (entry-point group tcf; `tcf-plugins` checks each backend imports):")
        lines += [f"  {name:<{width}}  {version:<8} {', '.join(eps)}" for name, version, eps in plugins]
    else:
        lines.append("plugins: none installed")
    others = []
    for dist in ("hydra-core", "omegaconf"):
        try:
            others.append(f"{dist} {metadata.version(dist)}")
        except metadata.PackageNotFoundError:
            pass
    lines.append(", ".join([*others, f"Python {sys.version.split()[0]}"]))
    return "\n".join(lines)


# --- help -------------------------------------------------------------------------------------


def _conf_dir() -> Path:
    return Path(__file__).resolve().parents[1] / "conf"


def primary_config(config_name: str) -> Any:
    """The primary config ``config_name`` as written (an OmegaConf node, not composed), or None.

    ``conf/<config_name>.yaml``, else the ConfigStore entry of that name (a plugin command's schema).
    """
    from omegaconf import OmegaConf

    path = _conf_dir() / f"{config_name}.yaml"
    if path.is_file():
        return OmegaConf.load(path)
    from hydra.core.config_store import ConfigStore

    node = ConfigStore.instance().repo.get(f"{config_name}.yaml")
    return None if node is None or not hasattr(node, "node") else node.node


def default_choices(config_name: str, root: Any = None, seen: frozenset[str] = frozenset()) -> dict[str, str | None]:
    """group -> default option of ``config_name``'s defaults list, following included primary configs."""
    from omegaconf import OmegaConf

    root = primary_config(config_name) if root is None else root
    if root is None or config_name in seen:
        return {}
    entries = root.get("defaults") if OmegaConf.is_dict(root) else None
    choices: dict[str, str | None] = {}
    for entry in OmegaConf.to_container(entries) if entries is not None else []:
        if isinstance(entry, str):
            if entry != "_self_" and "/" not in entry:
                choices.update(default_choices(entry, None, seen | {config_name}))
            continue
        if not isinstance(entry, dict):
            continue
        for key, value in entry.items():
            group = str(key).split()[-1].lstrip("/").split("@")[0]  # "override /scene" -> scene
            if not group.startswith("hydra"):
                choices[group] = None if value is None else str(value)
    return choices


def group_options(group: str, extra: Iterable[str] = ()) -> list[str]:
    """The options of ``group`` installed here: backends of that kind (unavailable ones marked),
    YAML presets in ``conf/<group>/`` and ConfigStore entries, minus internal schemas."""
    from tcf.registry import KIND_NAMES, get_registry

    names: dict[str, str] = {}
    if group in KIND_NAMES:
        registry = get_registry()
        for name in registry.names(group):
            spec = registry.get(group, name)
            bad = registry.conflict(group, name) is not None or registry.missing_imports(spec)
            names[name] = f"{name} (unavailable)" if bad else name
    folder = _conf_dir() / group
    if folder.is_dir():
        names.update({p.stem: p.stem for p in folder.glob("*.yaml")})
    from hydra.core.config_store import ConfigStore

    try:
        stored = ConfigStore.instance().list(group)
    except OSError:  # no such group in the ConfigStore
        stored = []
    for item in [*stored, *extra]:
        stem = str(item).removesuffix(".yaml")
        names.setdefault(stem, stem)
    return [label for name, label in sorted(names.items()) if name not in INTERNAL_OPTIONS]


def _wrapped(head: str, words: list[str]) -> list[str]:
    return textwrap.wrap(", ".join(words), width=WIDTH, initial_indent=head,
                         subsequent_indent=" " * 16, break_on_hyphens=False) or [head.rstrip()]


def group_lines(groups: Sequence[str], choices: Mapping[str, str | None],
                options: Mapping[str, Iterable[str]] | None = None) -> list[str]:
    """One line (wrapped at :data:`WIDTH`) per group: ``  group  description: default*, other, ...``."""
    lines = []
    for group in groups:
        names = group_options(group, (options or {}).get(group, ()))
        default = choices.get(group)
        names = sorted(names, key=lambda n: n.split()[0] != default)  # the default first
        shown = [f"{n}*" if n.split()[0] == default else n for n in names] or ["none installed"]
        description = GROUP_DESCRIPTIONS.get(group, "")
        lines += _wrapped(f"  {group:<13} " + (f"{description}: " if description else ""), shown)
    return lines


def _groups_resolver(*groups: str, _root_: Any = None) -> str:
    """``${tcf.help_groups:a,b}`` in Hydra's own ``--help``: the composed config knows the choices."""
    from omegaconf import OmegaConf

    chosen = OmegaConf.select(_root_, "hydra.runtime.choices") if OmegaConf.is_config(_root_) else None
    choices = {str(k): v for k, v in chosen.items()} if chosen is not None else {}  # none: no default marked
    return "\n".join(group_lines([g.strip() for g in groups], choices))


def _names_resolver(kind: str) -> str:
    from tcf.registry import get_registry

    return ", ".join(get_registry().names(str(kind).strip())) or "none installed"


def register_help_resolvers() -> None:
    """Register ``tcf.help_groups`` and ``tcf.help_names`` with OmegaConf (for Hydra's own ``--help``)."""
    from omegaconf import OmegaConf

    OmegaConf.register_new_resolver(GROUPS_RESOLVER, _groups_resolver, replace=True)
    OmegaConf.register_new_resolver(NAMES_RESOLVER, _names_resolver, replace=True)


def render_help(config_name: str, options: Mapping[str, Iterable[str]] | None = None) -> str | None:
    """The help text of the command whose primary config is ``config_name``, or None without a template."""
    from omegaconf import OmegaConf

    root = primary_config(config_name)
    if root is None:
        return None
    raw = OmegaConf.to_container(root, resolve=False) if OmegaConf.is_config(root) else {}
    template = (((raw or {}).get("hydra") or {}).get("help") or {}).get("template")  # type: ignore[union-attr]
    if not template:
        return None
    choices = default_choices(config_name, root)

    def fill(match: re.Match[str]) -> str:
        args = [a.strip() for a in match.group(2).split(",") if a.strip()]
        if match.group(1) == GROUPS_RESOLVER:
            return "\n".join(group_lines(args, choices, options))
        return _names_resolver(args[0]) if args else ""

    text = string.Template(_INTERPOLATION.sub(fill, str(template))).safe_substitute()
    if _INTERPOLATION.search(str(template)):  # the groups came from the registry: say what it could not load
        from tcf.registry import get_registry

        broken = sorted({b.plugin for b in get_registry().broken})
        if broken:
            text += f"\nPlugins that failed to load: {', '.join(broken)} (`tcf-plugins` shows why)."
    return text
