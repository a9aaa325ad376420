"""Compare plan files of two runs, ignoring timings: did a refactor change behaviour?

Usage::

    python tests/perf/compare_plans.py BEFORE_DIR AFTER_DIR

Every ``*.plan.json`` in BEFORE_DIR is compared with the file of the same name in
AFTER_DIR. Wall times, the time split and the task path (relative to where each
plan was written) are left out, and the task files are compared by name and
content hash (their absolute paths are where each run's checkout lay); everything
else (steps, thetas, trajectories, states, the graph summary, evaluation counts and
failure reasons) must be equal.
Prints one line per plan and exits 1 if any differs.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

IGNORED = {"task", "wall_time_s", "time_split_s", "solve_time_s", "sim_time_s", "wall_s"}


def _strip(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _task_files(v) if k == "task_files" else _strip(v)
                for k, v in value.items() if k not in IGNORED}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def _task_files(files: Any) -> Any:
    """The task files by name: their keys are absolute paths, which differ between two
    checkouts of the same commit."""
    if not isinstance(files, dict):
        return files
    return {Path(k).name: v for k, v in sorted(files.items())}


def differences(a: Any, b: Any, path: str = "") -> list[str]:
    """Where two JSON values differ, as key paths."""
    if type(a) is not type(b):
        return [f"{path}: {a!r:.80} != {b!r:.80}"]
    if isinstance(a, dict):
        out = [f"{path}.{k}: only in one" for k in sorted(set(a) ^ set(b))]
        for k in sorted(set(a) & set(b)):
            out += differences(a[k], b[k], f"{path}.{k}")
        return out
    if isinstance(a, list):
        out = [f"{path}: {len(a)} != {len(b)} items"] if len(a) != len(b) else []
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            out += differences(x, y, f"{path}[{i}]")
        return out
    return [] if a == b else [f"{path}: {a!r:.80} != {b!r:.80}"]


def main(before: Path, after: Path) -> int:
    changed = 0
    for old in sorted(before.glob("*.plan.json")):
        new = after / old.name
        if not new.exists():
            print(f"{old.name}: missing in {after}")
            changed += 1
            continue
        found = differences(_strip(json.loads(old.read_text())),
                            _strip(json.loads(new.read_text())))
        print(f"{old.name}: {'same but for timings' if not found else f'{len(found)} differences'}")
        for line in found[:10]:
            print(f"    {line}")
        changed += bool(found)
    return 1 if changed else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2])))
