"""Calls against the number of objects: a goal of k parts, k = 1 to 4, on a scene of its own.

    python tests/perf/bench_objects.py [--k 1 2 3 4] [--seeds 0 1 2] [--time-limit 120]
        [--out out/bench_objects]

The scene is none of the shipped tasks': the UR10e on a 0.68 m stand beside a 0.7 x 1.1 m
desk, a wide dish that no skill of the shipped library may move standing by (so push and
pick are left out), and k objects of mixed shapes (cans of 3.5-4 cm radius, 5 cm boxes)
that must all go into one 26 x 40 cm bin area marked on the desk's far side. Each k is
solved with the shipped library, by ``mosaic solve`` in a process of its own, and each
plan is re-simulated by ``mosaic verify`` in a fresh process; a plan counts only if that
replay reaches the goal. Results are appended to ``OUT/solves.jsonl`` (one line per solve, a
rerun skips what is there), and the table is printed: per k, solved and verified, the
median calls, wall seconds and plan steps, and calls per object.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from statistics import median

sys.path.insert(0, str(Path(__file__).parent))
from bench_solves import solve_one, table  # a script beside this one

# (shape line, x, y) of each object, in the order k adds them; z follows from the shape.
OBJECTS = [
    ("cylinder: {radius: 0.04, length: 0.12}", 0.55, 0.30),
    ("box: [0.05, 0.05, 0.05]", 0.50, -0.28),
    ("cylinder: {radius: 0.035, length: 0.1}", 0.42, 0.05),
    ("box: [0.05, 0.06, 0.05]", 0.62, 0.42),
]
TOP_Z = 0.70


def task_text(k: int) -> str:
    """The task of ``k`` objects into the bin area."""
    lines = []
    for i, (shape, x, y) in enumerate(OBJECTS[:k]):
        half = 0.06 if "0.12" in shape else (0.05 if "length: 0.1" in shape else 0.025)
        lines.append(f"    item{i}: {{{shape}, mass: 0.2, pose: {{xyz: [{x}, {y}, "
                     f"{TOP_Z + half + 0.001:.3f}]}}}}")
    goal = "\n".join(f"    - object_in_region: {{object: item{i}, region: area}}"
                     for i in range(k))
    return f"""mosaic: 1
name: objects_{k}
description: {k} objects of mixed shapes into one area marked on a desk.
scene:
  robot:
    model: ur10e_gripper
    base: {{xyz: [0.0, 0.0, 0.68], rpy_deg: [0, 0, 180]}}
  fixtures:
    stand: {{box: [0.2, 0.2, 0.68], pose: {{xyz: [0.0, 0.0, 0.34]}}}}
    desk: {{box: [0.7, 1.1, 0.04], pose: {{xyz: [0.72, 0.0, 0.68]}}, friction: 0.5}}
  objects:
    dish: {{cylinder: {{radius: 0.11, length: 0.02}}, mass: 0.3, pose: {{xyz: [0.75, 0.1, 0.711]}}}}
{chr(10).join(lines)}
  regions:
    area: {{center: [0.93, -0.2, 0.75], size: [0.26, 0.4, 0.1]}}
goal:
  all:
{goal}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
planner: {{algorithm: mosaic, time_limit_s: 120, seed: 0}}
"""


def rows_of(out: Path, ks: list[int], seeds: list[int], time_limit: float
            ) -> list[dict[str, object]]:
    """Solve every (k, seed) not yet in ``out/solves.jsonl``; every row of this limit."""
    raw = out / "solves.jsonl"
    rows = [json.loads(line) for line in raw.read_text().splitlines()] if raw.exists() else []
    done = {(r["k"], r["seed"], r["time_limit_s"]) for r in rows}
    (out / ".mosaic-root").touch()
    for k in ks:
        task = out / f"objects_{k}.yaml"
        task.write_text(task_text(k))
        for seed in seeds:
            if (k, seed, time_limit) in done:
                continue
            row = {"k": k, **solve_one(task, seed, time_limit,
                                       out / f"objects_{k}.seed{seed}.plan.json")}
            print(json.dumps(row), flush=True)
            rows.append(row)
            with raw.open("a") as f:
                f.write(json.dumps(row) + "\n")
    return [r for r in rows if r["time_limit_s"] == time_limit]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--k", type=int, nargs="+", default=[1, 2, 3, 4])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--time-limit", type=float, default=120.0)
    parser.add_argument("--out", type=Path, default=Path("out/bench_objects"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows = rows_of(args.out, args.k, args.seeds, args.time_limit)
    print(table(rows, key="k"))
    for k in sorted({int(r["k"]) for r in rows}):  # type: ignore[call-overload]
        good = [r for r in rows if r["k"] == k and r.get("verified")]
        if good:
            calls = median(float(r["calls"]) for r in good)  # type: ignore[arg-type]
            print(f"k = {k}: {calls / k:.1f} calls per object")


if __name__ == "__main__":
    main()
