"""Refresh ``tests/durations.json`` (seconds per test id) from a pytest ``--durations=0`` report.

The parallel run (``make test``) starts the longest work units first by these figures
(tests/conftest.py); a test the file does not know is estimated (20 s when marked slow, else
0.5 s). Refresh after adding long tests::

    .venv/bin/python -m pytest -n 2 --dist loadgroup --no-loadscope-reorder --durations=0 > /tmp/durations.txt
    .venv/bin/python tests/durations.py /tmp/durations.txt

Each test's setup, call and teardown are summed (a module-scoped fixture's build is on the
first test of its module); tests under 0.05 s are left out (the estimate is as good).
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

LINE = re.compile(r"^\s*([0-9.]+)s\s+(setup|call|teardown)\s+(\S.*?)\s*$")
OUT = Path(__file__).with_name("durations.json")


def parse(text: str) -> dict[str, float]:
    """Seconds per test id (setup + call + teardown) of a ``--durations=0`` report's lines."""
    total: dict[str, float] = {}
    for line in text.splitlines():
        m = LINE.match(line)
        if m and "::" in m.group(3):
            total[m.group(3)] = total.get(m.group(3), 0.0) + float(m.group(1))
    return total


def main(argv: list[str]) -> int:
    """Write tests/durations.json from the report file ``argv[0]`` (or stdin)."""
    text = Path(argv[0]).read_text() if argv else sys.stdin.read()
    total = parse(text)
    if not total:
        sys.stderr.write("durations.py: error: no `N.NNs call tests/...::test` line in the report "
                         "(fix: run pytest with --durations=0 and give its output)\n")
        return 1
    kept = {k: round(v, 2) for k, v in sorted(total.items()) if v >= 0.05}
    OUT.write_text(json.dumps(kept, indent=0, sort_keys=True) + "\n")
    print(f"{OUT}: {len(kept)} of {len(total)} tests, {sum(total.values()):.0f} s in all")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
