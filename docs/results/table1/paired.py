"""MOSAIC against each baseline on the seeds both solved: planning time and calls, paired.

Usage (from the repository root)::

    python docs/results/table1/paired.py [RAW]

For each scenario and baseline: how many seeds each solved within the limit, and on the
seeds both solved, the median ratio of the baseline's planning time (and skill calls) to
MOSAIC's (above 1: MOSAIC was faster). Pairing by seed takes out how hard each seed's
start is, which the means over different sets of solved seeds do not.
"""

from __future__ import annotations

import statistics
import sys
from collections import defaultdict
from pathlib import Path

from mosaic_spec.bench.sweep import load_records

HERE = Path(__file__).resolve().parent


def fmt(ratios: list[float]) -> str:
    return f"{statistics.median(ratios):.2f}" if ratios else "–"


def main() -> None:
    records = load_records(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "raw.jsonl")
    by: dict[tuple[str, str], dict[int, dict]] = defaultdict(dict)
    for r in records:
        by[(Path(r["task"]).stem, r["planner"])][r["seed"]] = r
    tasks = sorted({t for t, _ in by}, key=lambda t: (len(t), t))
    planners = sorted({p for _, p in by} - {"mosaic"})
    print("| scenario | baseline | seeds | MOSAIC solved | baseline solved | both | "
          "time ratio (median) | calls ratio (median) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for task in tasks:
        ours = by[(task, "mosaic")]
        for planner in planners:
            theirs = by[(task, planner)]
            seeds = sorted(set(ours) & set(theirs))
            both = [s for s in seeds if ours[s]["success"] and theirs[s]["success"]]
            times = [theirs[s]["planning_time_s"] / ours[s]["planning_time_s"] for s in both]
            calls = [theirs[s]["evaluations"] / max(ours[s]["evaluations"], 1) for s in both]
            print(f"| {task} | {planner} | {len(seeds)} | "
                  f"{sum(ours[s]['success'] for s in seeds)} | "
                  f"{sum(theirs[s]['success'] for s in seeds)} | {len(both)} | "
                  f"{fmt(times)} | {fmt(calls)} |")


if __name__ == "__main__":
    main()
