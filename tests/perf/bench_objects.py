"""Calls against the number of objects: a goal of k parts, k = 1 to 4, on a scene of its own.

    python tests/perf/bench_objects.py [--k 1 2 3 4] [--seeds 0 1 2] [--time-limit 120]
        [--out out/bench_objects]

The scene is none of the shipped tasks': the UR10e on a 0.68 m stand beside a 0.7 x 1.1 m
desk, a wide dish that no skill of the shipped library may move standing by (so push and
pick are left out), and k objects of mixed shapes (cans of 3.5-4 cm radius, 5 cm boxes)
that must all go into one 26 x 40 cm bin area marked on the desk's far side. Each k is
solved with the shipped library, by ``mosaic solve`` in a process of its own, and each
plan is re-simulated by ``mosaic verify`` in a fresh process; a plan counts only if that
replay reaches the goal. Results are appended to ``OUT/raw.jsonl`` (one line per solve, a
rerun skips what is there), and the table is printed: per k, solved and verified, the
median calls, wall seconds and plan steps, and calls per object.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from statistics import median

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


def _mosaic() -> str:
    return str(Path(sys.executable).with_name("mosaic"))


def solve_one(out: Path, k: int, seed: int, time_limit: float) -> dict[str, object]:
    """Solve and verify one (k, seed) in fresh processes; the row for raw.jsonl."""
    task = out / f"objects_{k}.yaml"
    task.write_text(task_text(k))
    (out / ".mosaic-root").touch()
    plan = out / f"objects_{k}.seed{seed}.plan.json"
    solve = subprocess.run([_mosaic(), "solve", str(task), "--seed", str(seed),
                            "--time-limit", str(time_limit), "--out", str(plan), "--quiet"],
                           capture_output=True, text=True, env={**os.environ})
    row: dict[str, object] = {"k": k, "seed": seed, "time_limit_s": time_limit,
                              "solve_exit": solve.returncode}
    if not plan.exists():
        row["error"] = (solve.stderr or solve.stdout).strip().splitlines()[-1:]
        return row
    record = json.loads(plan.read_text())
    verify = subprocess.run([_mosaic(), "verify", str(plan)], capture_output=True, text=True)
    stats = record.get("stats", {})
    row.update(solved=record["solved"], verified=record["solved"] and verify.returncode == 0,
               calls=stats.get("evaluations"), wall_s=stats.get("wall_time_s"),
               steps=len(record.get("steps", [])), steps_found=record.get("steps_found"),
               shortcut_calls=record.get("shortcut_calls", 0))
    return row


def table(rows: list[dict[str, object]]) -> str:
    """Per k: solved and verified of tried, median calls, wall, steps, calls per object."""
    out = ["| k | verified / tried | median calls | median wall s | median steps (found) "
           "| calls per object |", "|---|---|---|---|---|---|"]
    for k in sorted({int(r["k"]) for r in rows}):  # type: ignore[call-overload]
        mine = [r for r in rows if r["k"] == k]
        good = [r for r in mine if r.get("verified")]
        if not good:
            out.append(f"| {k} | 0 / {len(mine)} | - | - | - | - |")
            continue
        calls = median(float(r["calls"]) for r in good)  # type: ignore[arg-type]
        wall = median(float(r["wall_s"]) for r in good)  # type: ignore[arg-type]
        steps = median(float(r["steps"]) for r in good)  # type: ignore[arg-type]
        found = median(float(r["steps_found"] or r["steps"]) for r in good)  # type: ignore[arg-type]
        out.append(f"| {k} | {len(good)} / {len(mine)} | {calls:.0f} | {wall:.1f} | "
                   f"{steps:.0f} ({found:.0f}) | {calls / k:.1f} |")
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--k", type=int, nargs="+", default=[1, 2, 3, 4])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--time-limit", type=float, default=120.0)
    parser.add_argument("--out", type=Path, default=Path("out/bench_objects"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    raw = args.out / "raw.jsonl"
    rows = [json.loads(line) for line in raw.read_text().splitlines()] if raw.exists() else []
    done = {(r["k"], r["seed"], r["time_limit_s"]) for r in rows}
    for k in args.k:
        for seed in args.seeds:
            if (k, seed, args.time_limit) in done:
                continue
            row = solve_one(args.out, k, seed, args.time_limit)
            print(json.dumps(row), flush=True)
            rows.append(row)
            with raw.open("a") as f:
                f.write(json.dumps(row) + "\n")
    print(table([r for r in rows if r["time_limit_s"] == args.time_limit]))


if __name__ == "__main__":
    main()
