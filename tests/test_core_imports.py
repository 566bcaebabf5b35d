"""The core knows no plugin, and plugins use only the core's public modules (DESIGN.md "Plugins").

Static checks with :mod:`ast` over the source files, so they need no plugin installed: every
``import`` statement, also the ones inside functions (a lazy import is still a dependency).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, imported module) of every import statement of ``path`` (relative imports: skipped)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out += [(node.lineno, node.module)]
    return out


def _sources(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*.py") if not any(part.endswith(".egg-info") for part in p.parts))


def test_the_core_imports_no_plugin_module() -> None:
    files = _sources(ROOT / "tcf")
    assert files, "no source files found under tcf/"
    found = [f"{p.relative_to(ROOT)}:{line}: import {mod}" for p in files for line, mod in _imports(p)
             if mod.split(".")[0].startswith("tcf_")]
    assert not found, ("the core must not import plugin modules (move the code into tcf/, or into the plugin): "
                       + "; ".join(found))


def test_plugins_import_no_cli_internals() -> None:
    files = [p for d in sorted((ROOT / "plugins").iterdir()) if d.is_dir() for p in _sources(d)]
    assert files, "no plugin source files found under plugins/"
    found = [f"{p.relative_to(ROOT)}:{line}: import {mod}" for p in files for line, mod in _imports(p)
             if mod == "tcf.cli" or mod.startswith("tcf.cli.")]
    assert not found, "plugins use the public app helpers of tcf.app, not tcf.cli: " + "; ".join(found)
