"""Reading the files a user gives, with bounds: size caps, strict UTF-8, bounded YAML aliases.

A file given as ``/dev/zero``, a 10 GB log or a YAML "billion laughs" must end in one line
naming the file and the cap, not in an exhausted memory or a hang. Every reader of a
user-given text file goes through :func:`read_text_capped`; YAML goes through
:func:`load_yaml_bounded`.

Caps (bytes; each reader passes its own):

- :data:`STATE_FILE_MAX_BYTES` (64 MiB): a ``tcf-plan`` state file (a 200-object state is
  about 0.5 MB);
- :data:`SCENE_FILE_MAX_BYTES` (16 MiB): a scene YAML file;
- :data:`YAML_MAX_NODES` (200 000): nodes of a YAML document with its aliases expanded.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tcf.errors import TcfError

STATE_FILE_MAX_BYTES = 64 * 1024 * 1024
SCENE_FILE_MAX_BYTES = 16 * 1024 * 1024
YAML_MAX_NODES = 200_000

__all__ = ["SCENE_FILE_MAX_BYTES", "STATE_FILE_MAX_BYTES", "YAML_MAX_NODES", "load_yaml_bounded",
           "read_text_capped", "size_text"]


def size_text(n: int) -> str:
    """``67108864`` -> ``"64 MiB"`` (bytes in binary units, for messages)."""
    value = float(n)
    for unit in ("bytes", "KiB", "MiB", "GiB"):
        if value < 1024 or unit == "GiB":
            return f"{value:g} {unit}" if unit == "bytes" else f"{value:.3g} {unit}"
        value /= 1024
    return f"{n} bytes"  # pragma: no cover


def read_text_capped(path: Path, *, limit: int, what: str, error: type[TcfError]) -> str:
    """The UTF-8 text of ``path``, read to at most ``limit`` bytes.

    Reads ``limit + 1`` bytes at most, so a device (``/dev/zero``) or a pipe that never ends is
    refused without reading it all. Raises ``error`` (a :class:`TcfError` type) naming the
    file (``what`` is e.g. ``"state file"``) for a file over the cap, bytes that are not UTF-8
    (with the offset) and read errors (with the OS reason). ``FileNotFoundError`` passes
    through: callers word "not found" themselves.
    """
    shown = f"{what} {str(path)!r}"
    try:
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except FileNotFoundError:
        raise
    except IsADirectoryError:
        raise error(f"cannot read {shown}: it is a folder, not a file", f"give the path of the {what} itself") from None
    except OSError as exc:
        raise error(f"cannot read {shown}: {exc.strerror or exc}", "check the path and its permissions") from None
    if len(data) > limit:
        raise error(
            f"{shown} is larger than the {size_text(limit)} a {what} may have (read stopped there)",
            f"give the right file: a {what} is small text (is it a device, a log or a binary file?)",
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise error(
            f"{shown} is not UTF-8 text: byte 0x{data[exc.start]:02x} at offset {exc.start} (line {line})",
            f"save the {what} as UTF-8 text",
        ) from None


def load_yaml_bounded(text: str, *, max_nodes: int = YAML_MAX_NODES) -> Any:
    """``yaml.safe_load(text)``, refusing documents whose aliases expand past ``max_nodes`` nodes.

    Anchors and aliases (``&a`` / ``*a``) are allowed, but PyYAML shares aliased objects while
    every consumer (OmegaConf, validation) copies them: nine levels of nine aliases are 9**9
    nodes, and a recursive alias never ends. The loaded value is walked with aliases expanded
    and a budget of ``max_nodes``; over it, recursive, or nested past Python's recursion limit
    raises ``ValueError`` saying which, which callers turn into their typed error.
    ``yaml.YAMLError`` passes through.
    """
    import yaml

    try:
        data = yaml.safe_load(text)
    except RecursionError:
        raise ValueError("it is nested too deeply for the YAML reader (over ~1000 levels)") from None
    budget = [max_nodes]
    active: set[int] = set()

    def walk(value: Any) -> None:
        budget[0] -= 1
        if budget[0] < 0:
            raise ValueError(f"its aliases expand to more than {max_nodes} nodes")
        if isinstance(value, (dict, list)):
            if id(value) in active:
                raise ValueError("an alias refers to a node that contains it (a recursive alias)")
            active.add(id(value))
            for item in (value.items() if isinstance(value, dict) else value):
                if isinstance(item, tuple):
                    walk(item[0])
                    walk(item[1])
                else:
                    walk(item)
            active.discard(id(value))

    try:
        walk(data)
    except RecursionError:
        raise ValueError("it is nested too deeply (over ~1000 levels)") from None
    return data
