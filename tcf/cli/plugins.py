"""``tcf-plugins``: list every registered backend by kind and name, and whether it works here.

For each backend it shows the distribution and version that provides it and whether its
required imports really import on this machine (a broken native library shows up here);
plugins whose module failed to import are listed as unavailable with the error. The last
stdout line is the same information as JSON.
"""

from __future__ import annotations

import argparse
import sys

from tabulate import tabulate

from tcf.app import emit_result
from tcf.registry import KIND_NAMES, get_registry


def collect(check_imports: bool = True) -> list[dict]:
    """One row per backend (and per broken plugin): kind, name, distribution, version, status, error."""
    registry = get_registry()
    rows = []
    clashing = [s for specs in registry.conflicts.values() for s in specs[1:]]  # the first is in specs()
    for spec in [*registry.specs(), *clashing]:
        clash = registry.conflict(spec.kind, spec.name)
        error = clash.message if clash is not None else registry.import_error(spec) if check_imports else None
        if error is None and not check_imports:
            missing = registry.missing_imports(spec)
            error = f"missing {', '.join(missing)}" if missing else None
        rows.append(
            {
                "kind": spec.kind,
                "name": spec.name,
                "distribution": spec.distribution or spec.plugin,
                "version": spec.version,
                "available": error is None,
                "error": error,
                "description": spec.description,
            }
        )
    for broken in registry.broken:
        rows.append(
            {
                "kind": "?",
                "name": broken.plugin,
                "distribution": broken.distribution,
                "version": broken.version,
                "available": False,
                "error": broken.error,
                "description": "plugin failed to load",
            }
        )
    return rows


def main(argv: list[str] | None = None) -> None:
    """Print the plugin table, then the JSON line."""
    parser = argparse.ArgumentParser(prog="tcf-plugins", description=__doc__.splitlines()[0])
    parser.add_argument("--kind", choices=KIND_NAMES, help="only this kind")
    parser.add_argument("--no-import", action="store_true", help="check availability without importing (faster)")
    parser.add_argument("--version", action="store_true", help="print tcf's and the plugins' versions and exit")
    args = parser.parse_args(argv)
    if args.version:
        from tcf.cli.help import version_text

        sys.stdout.write(version_text("tcf-plugins") + "\n")
        return
    rows = [r for r in collect(not args.no_import) if args.kind in (None, r["kind"])]
    header = ("KIND", "NAME", "DISTRIBUTION", "VERSION", "STATUS")
    table = [
        (r["kind"], r["name"], r["distribution"], r["version"], "available" if r["available"] else f"unavailable: {r['error']}")
        for r in rows
    ]
    # The header as the first row: tabulate pads a header row by two more columns than the data.
    text = tabulate([header, *table], tablefmt="plain", stralign="left", disable_numparse=True)
    sys.stdout.write("\n".join(line.rstrip() for line in text.splitlines()) + "\n")
    if not rows:
        sys.stdout.write("no plugins registered (is TCF_DISABLE_PLUGIN_AUTOLOAD set?)\n")
    emit_result({"command": "tcf-plugins", "plugins": rows})


if __name__ == "__main__":
    main()
