"""Solves of tasks over seeds, each in a fresh process, each plan verified in another.

    python tests/perf/bench_solves.py tasks/plate_and_can_to_bin.yaml tasks/clear_the_table.yaml
        [--seeds 0 1 ... 9] [--time-limit 120] [--planner mosaic] [--out DIR]

Each (task, seed) runs ``mosaic solve TASK --seed S --time-limit T --out PLAN --quiet`` in
a process of its own, then ``mosaic verify PLAN`` in another: a plan counts only if that
fresh replay reaches the goal. One line per solve is appended to ``DIR/solves.jsonl`` (a
rerun skips the (task, seed, limit, planner) already there, so a sweep resumes), and the
table is printed: per task, verified of tried, the median planning wall time, calls and
plan steps (as the search found them), and calls per plan step.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from statistics import median

REPO = Path(__file__).resolve().parents[2]


def _mosaic() -> str:
    return str(Path(sys.executable).with_name("mosaic"))


def _relative(task: Path) -> str:
    try:
        return str(task.resolve().relative_to(REPO))
    except ValueError:
        return str(task)


def solve_one(task: Path, seed: int, time_limit: float, plan: Path,
              planner: str | None = None) -> dict[str, object]:
    """Solve and verify one (task, seed) in fresh processes; the row for solves.jsonl."""
    command = [_mosaic(), "solve", str(task), "--seed", str(seed), "--time-limit",
               str(time_limit), "--out", str(plan), "--quiet", "--allow-outside"]
    if planner is not None:
        command += ["--planner", planner]
    plan.unlink(missing_ok=True)
    solve = subprocess.run(command, capture_output=True, text=True)
    commit = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    row: dict[str, object] = {"task": _relative(task), "seed": seed,
                              "time_limit_s": time_limit, "planner": planner or "task's",
                              "commit": commit, "solve_exit": solve.returncode}
    if not plan.exists():
        row["error"] = (solve.stderr or solve.stdout).strip().splitlines()[-1:]
        return row
    record = json.loads(plan.read_text())
    verified = False
    if record["solved"]:
        verify = subprocess.run([_mosaic(), "verify", str(plan)], capture_output=True,
                                text=True)
        verified = verify.returncode == 0
    stats = record.get("stats", {})
    row.update(solved=record["solved"], verified=verified, calls=stats.get("evaluations"),
               wall_s=stats.get("wall_time_s"), steps=len(record.get("steps", [])),
               steps_found=record.get("steps_found"),
               shortcut_calls=record.get("shortcut_calls", 0),
               objects=[s.get("object") for s in record.get("steps", [])])
    return row


def _median(rows: Sequence[dict[str, object]], key: str) -> float:
    return float(median(float(r[key]) for r in rows))  # type: ignore[arg-type]


def table(rows: Sequence[dict[str, object]], key: str = "task") -> str:
    """Per ``key``: verified of tried, median wall, calls, steps (as found), calls per step."""
    out = [f"| {key} | verified / tried | median wall s | median calls | median steps "
           "(as found) | median calls per step |", "|---|---|---|---|---|---|"]
    for name in dict.fromkeys(str(r[key]) for r in rows):
        mine = [r for r in rows if str(r[key]) == name]
        good = [r for r in mine if r.get("verified")]
        if not good:
            out.append(f"| {name} | 0 / {len(mine)} | - | - | - | - |")
            continue
        found = median(float(r.get("steps_found") or r["steps"]) for r in good)  # type: ignore[arg-type]
        per_step = median(float(r["calls"]) / float(r["steps"]) for r in good)  # type: ignore[arg-type]
        out.append(f"| {name} | {len(good)} / {len(mine)} | {_median(good, 'wall_s'):.1f} | "
                   f"{_median(good, 'calls'):.0f} | {_median(good, 'steps'):.0f} ({found:.0f}) "
                   f"| {per_step:.1f} |")
    return "\n".join(out)


def sweep(jobs: Sequence[tuple[Path, int]], time_limit: float, out: Path,
          planner: str | None = None) -> list[dict[str, object]]:
    """Run every (task, seed) not yet in ``out/solves.jsonl``; every row of this limit."""
    out.mkdir(parents=True, exist_ok=True)
    raw = out / "solves.jsonl"
    rows = [json.loads(line) for line in raw.read_text().splitlines()] if raw.exists() else []
    label = planner or "task's"
    done = {(r["task"], r["seed"], r["time_limit_s"], r.get("planner")) for r in rows}
    for task, seed in jobs:
        if (_relative(task), seed, time_limit, label) in done:
            continue
        row = solve_one(task, seed, time_limit, out / f"{task.stem}.seed{seed}.plan.json",
                        planner)
        print(json.dumps(row), flush=True)
        rows.append(row)
        with raw.open("a") as f:
            f.write(json.dumps(row) + "\n")
    return [r for r in rows if r["time_limit_s"] == time_limit and r.get("planner") == label]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", nargs="+", type=Path)
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    parser.add_argument("--time-limit", type=float, default=120.0)
    parser.add_argument("--planner", default=None)
    parser.add_argument("--out", type=Path, default=Path("out/bench_solves"))
    args = parser.parse_args()
    jobs = [(task, seed) for seed in args.seeds for task in args.tasks]
    print(table(sweep(jobs, args.time_limit, args.out, args.planner)))


if __name__ == "__main__":
    main()
