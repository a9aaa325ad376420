"""Prints how long loading and compiling each scenario into a Drake diagram takes.

Each scenario runs in a fresh Python process, so the import of pydrake is
counted, as a user running `mosaic show` would pay it. Target: under 2 s.

    python tests/perf/bench_compile.py
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

TASKS = Path(__file__).resolve().parents[2] / "tasks"

PROBE = """
import time
t0 = time.perf_counter()
from mosaic_spec.spec.loader import load_task
loaded = load_task({path!r})
t1 = time.perf_counter()
from mosaic_spec.scene.compiler import compile_scene
t2 = time.perf_counter()
scene = compile_scene(loaded)
context = scene.create_context()
t3 = time.perf_counter()
print(f"{{t1 - t0:.3f}} {{t2 - t1:.3f}} {{t3 - t2:.3f}} {{t3 - t0:.3f}}")
"""


def main() -> None:
    """Print one row per scenario: load, import pydrake, compile (+context), total."""
    print(f"{'task':34s} {'load':>7s} {'pydrake':>8s} {'compile':>8s} {'total':>7s}")
    for task in sorted(TASKS.glob("*.yaml")):
        out = subprocess.run([sys.executable, "-c", PROBE.format(path=str(task))],
                             check=True, capture_output=True, text=True).stdout.split()
        load, imp, comp, total = (float(x) for x in out)
        print(f"{task.name:34s} {load:7.3f} {imp:8.3f} {comp:8.3f} {total:7.3f}")


if __name__ == "__main__":
    main()
