"""Issue 28's acceptance points, checked against the sweep's raw results as they stand.

Usage (from the repository root)::

    python docs/results/table1/acceptance.py [RAW]

Prints one line per point and task: the figures compared and whether the point holds
(``holds``, ``fails``, or ``open`` while a planner has no solved trial to compare). Calls
are given twice: all of a solve's skill evaluations, and its search's alone (less the
shortcut's, which the runtime runs after every planner's search).
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

from mosaic_spec.bench.sweep import load_records

HERE = Path(__file__).resolve().parent
PAPER_TASKS = ("plate_transport", "plate_transport_clutter", "plate_transport_movable")
TIME_TASKS = ("plate_transport_clutter", "plate_transport_movable", "plate_transport_blocked")
RIVALS = ("incremental_roadmap", "options")


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def _figures(records: list[dict], task: str, planner: str) -> dict[str, float | None]:
    mine = [r for r in records if r["task"] == task and r["planner"] == planner]
    wins = [r for r in mine if r["success"]]
    return {
        "trials": len(mine),
        "success": len(wins) / len(mine) if mine else None,
        "calls": _median([float(r["evaluations"]) for r in wins]),
        "search": _median([float(r["evaluations"]) - float(r.get("shortcut_calls") or 0)
                           for r in wins]),
        "time": _median([float(r["planning_time_s"]) for r in wins]),
    }


def _verdict(ours: float | None, theirs: float | None, *, at_most: bool) -> str:
    if ours is None or theirs is None:
        return "open"
    return "holds" if (ours <= theirs if at_most else ours >= theirs) else "fails"


def _fmt(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def report(records: list[dict]) -> list[str]:
    tasks = list(dict.fromkeys(r["task"] for r in records))
    planners = list(dict.fromkeys(r["planner"] for r in records))
    lines = []
    for task in tasks:
        ours = _figures(records, task, "mosaic")
        for planner in (p for p in planners if p != "mosaic"):
            theirs = _figures(records, task, planner)
            lines.append(f"{task}: success, mosaic {_fmt(ours['success'], 2)} >= {planner} "
                         f"{_fmt(theirs['success'], 2)}: "
                         f"{_verdict(ours['success'], theirs['success'], at_most=False)}")
        if task in PAPER_TASKS and ours["success"] is not None:
            lines.append(f"{task}: mosaic success {_fmt(ours['success'], 2)} >= 0.95: "
                         f"{'holds' if ours['success'] >= 0.95 else 'fails'}")
        for planner in RIVALS:
            theirs = _figures(records, task, planner)
            for key in ("calls", "search"):
                lines.append(f"{task}: median {key}, mosaic {_fmt(ours[key])} <= {planner} "
                             f"{_fmt(theirs[key])}: "
                             f"{_verdict(ours[key], theirs[key], at_most=True)}")
            if task in TIME_TASKS:
                lines.append(f"{task}: median time, mosaic {_fmt(ours['time'])} s <= "
                             f"{planner} {_fmt(theirs['time'])} s: "
                             f"{_verdict(ours['time'], theirs['time'], at_most=True)}")
    over = max((float(r["planning_time_s"]) - float(r["time_limit_s"]) for r in records),
               default=0.0)
    lines.append(f"every trial within 5 s of its limit (longest past it: {max(over, 0):.1f} s): "
                 f"{'holds' if over <= 5.0 else 'fails'}")
    lines.append(f"trials on one commit: {len(records)} on "
                 f"{sorted({str(r.get('commit')) for r in records})} (>= 300: "
                 f"{'holds' if len(records) >= 300 else 'open'})")
    return lines


def main() -> None:
    raw = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "raw.jsonl"
    print("\n".join(report(load_records(raw))))


if __name__ == "__main__":
    main()
