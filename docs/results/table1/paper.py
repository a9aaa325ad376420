"""The paper's Table 1 beside ours: success and mean planning time per scenario and planner.

Usage (from the repository root)::

    python docs/results/table1/paper.py [RAW_120] [RAW_600]

RAW_120 is the Table-1 sweep (``docs/results/table1/raw.jsonl``), RAW_600 the longer-limit
sweep (``docs/results/table1-600s/raw.jsonl``); a missing file counts as no trials.
``update_doc.py`` writes this table into docs/results.md between the ``paper`` markers.
The paper reports no skill calls, so only ours have them.
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

from mosaic_spec.bench.report import DISPLAY_NAMES
from mosaic_spec.bench.sweep import load_records

HERE = Path(__file__).resolve().parent

# The paper's Table 1 (MOSAIC, extended abstract): success rate [%] and average planning
# time [s] ("–" where nothing succeeded), per scenario, in DISPLAY_NAMES' planner order.
PAPER: dict[str, dict[str, tuple[float, float | None]]] = {
    "plate_transport": {"mosaic": (100, 97.9), "roadmap": (100, 602.4),
                        "incremental_roadmap": (94, 360.4), "options": (72, 535.2),
                        "cem": (35, 919.3)},
    "plate_transport_clutter": {"mosaic": (85, 286.7), "roadmap": (65, 737.2),
                                "incremental_roadmap": (80, 459.7), "options": (50, 486.4),
                                "cem": (0, None)},
    "plate_transport_movable": {"mosaic": (75, 423.2), "roadmap": (65, 788.4),
                                "incremental_roadmap": (55, 685.8), "options": (20, 952.0),
                                "cem": (0, None)},
}
SCENARIOS = {"plate_transport": "(a) Transport", "plate_transport_clutter": "(b) in Clutter",
             "plate_transport_movable": "(c) Among Movable Objects"}


def _ours(records: list[dict], task: str, planner: str) -> str:
    mine = [r for r in records if r["task"] == task and r["planner"] == planner]
    if not mine:
        return "not run"
    wins = [r for r in mine if r["success"]]
    rate = 100 * len(wins) / len(mine)
    if not wins:
        return f"{rate:.0f} % of {len(mine)}, –"
    mean = statistics.fmean(float(r["planning_time_s"]) for r in wins)
    calls = statistics.median(float(r["evaluations"]) for r in wins)
    return f"{rate:.0f} % of {len(mine)}, {mean:.1f} s, {calls:g} calls"


def table(short: list[dict], long: list[dict]) -> str:
    """One row per scenario and planner: the paper's figures, ours at 120 s and at 600 s
    (success over trials, mean planning time of the successes, median calls)."""
    lines = ["| scenario | planner | paper: success, mean time | ours at 120 s | ours at 600 s |",
             "|---|---|---|---|---|"]
    for task, label in SCENARIOS.items():
        for planner, name in DISPLAY_NAMES.items():
            rate, mean = PAPER[task][planner]
            paper = f"{rate:.0f} %, " + ("–" if mean is None else f"{mean:.1f} s")
            lines.append(f"| {label} | {name} | {paper} | {_ours(short, task, planner)} | "
                         f"{_ours(long, task, planner)} |")
    return "\n".join(lines)


def _records(path: Path) -> list[dict]:
    return load_records(path) if path.exists() else []


def main() -> None:
    short = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "raw.jsonl"
    long = Path(sys.argv[2]) if len(sys.argv) > 2 else HERE.parent / "table1-600s" / "raw.jsonl"
    print(table(_records(short), _records(long)))


if __name__ == "__main__":
    main()
