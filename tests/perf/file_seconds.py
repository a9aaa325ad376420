"""Rewrite tests/file_seconds.json, each test file's seconds, from a pytest durations log.

    python -m pytest -q -n 2 --dist loadfile --durations=0 > durations.log
    python tests/perf/file_seconds.py durations.log

The default run hands whole files to its two workers in collection order, longest first
(tests/conftest.py), so that the short files even out the end. The figures need only be
roughly right: a stale one changes the order, never a result.
"""

from __future__ import annotations

import json
import re
import sys
from collections import Counter
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "file_seconds.json"
LINE = re.compile(r"([\d.]+)s (?:call|setup|teardown)\s+(tests/\S+?\.py)::")


def file_seconds(log: str) -> dict[str, float]:
    """Seconds per test file: the sum of its tests' call, setup and teardown times."""
    seconds: Counter[str] = Counter()
    for match in LINE.finditer(log):
        seconds[match.group(2)] += float(match.group(1))
    return {name: round(s, 1) for name, s in sorted(seconds.items(), key=lambda kv: -kv[1])}


def main() -> None:
    found = file_seconds(Path(sys.argv[1]).read_text())
    OUT.write_text(json.dumps(found, indent=1) + "\n")
    print(f"wrote {OUT}: {len(found)} files, {sum(found.values()):.0f} s in all")


if __name__ == "__main__":
    main()
