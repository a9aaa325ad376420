"""The report of a sweep: a table like the paper's Table 1 (Markdown and CSV) and plots.

Everything is derived from ``raw.jsonl`` alone, so the report can be rebuilt
without re-running (``mosaic bench --report-only``). Per (task, time limit,
planner):

* success rate: trials with a verified plan within the time limit, over all trials;
* mean and median planning time: over the successful trials (the paper's "average
  planning time"; "–" when there is none);
* skill evaluations per solve (their mean and median) and plan length (its mean): over
  the successful trials; and the median of the search's own calls, the evaluations less
  the shortcut's (the runtime's pass over every planner's plan after its search).

The CSV also holds the mean planning time over *all* trials with failures counted
at the limit, which does not flatter a planner that solves only easy seeds.

One PNG per task plots the success rate against the time budget: the success at
budget ``b`` is the fraction of trials that succeeded with a planning time of at
most ``b``, one curve per planner.
"""

from __future__ import annotations

import csv
import io
import re
import statistics
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "DISPLAY_NAMES",
    "ReportRow",
    "plot_success",
    "render_csv",
    "render_markdown",
    "summarise",
    "write_report",
]

DISPLAY_NAMES = {
    "mosaic": "MOSAIC",
    "roadmap": "MOSAIC-Roadmap",
    "incremental_roadmap": "Incremental MOSAIC-Roadmap",
    "options": "Skills as Options",
    "cem": "CEM",
}
"""The paper's names of the registered planners, in Table 1's order."""


@dataclass(frozen=True)
class ReportRow:
    """The figures of one (task, time limit, planner).

    Attributes:
        task: Task name.
        time_limit_s: The trials' time limit, seconds.
        planner: Registered planner name.
        trials: Trials run.
        successes: Trials with a verified plan within the limit.
        errors: Trials that crashed (counted as failures).
        mean_time_s: Mean planning time of the successes, seconds (None without any).
        median_time_s: Median planning time of the successes, seconds.
        evaluations_per_solve: Mean skill evaluations of the successes.
        plan_length: Mean number of steps of the successes' plans.
        mean_time_all_s: Mean planning time of all trials, failures at the limit, seconds.
        plan_length_found: Mean number of steps of the successes' plans as the search found
            them, before the shortcut (None for trials recorded before the shortcut).
        median_evaluations: Median skill evaluations of the successes.
        median_search_evaluations: Median evaluations of the successes before the
            shortcut (None for trials recorded before the shortcut).
    """

    task: str
    time_limit_s: float
    planner: str
    trials: int
    successes: int
    errors: int
    mean_time_s: float | None
    median_time_s: float | None
    evaluations_per_solve: float | None
    plan_length: float | None
    mean_time_all_s: float
    plan_length_found: float | None = None
    median_evaluations: float | None = None
    median_search_evaluations: float | None = None

    @property
    def success_rate(self) -> float:
        """Successes over trials, 0 to 1."""
        return self.successes / self.trials if self.trials else 0.0


def _mean(values: Sequence[float]) -> float | None:
    return statistics.fmean(values) if values else None


def _planner_order(names: set[str], order: Sequence[str] | None) -> list[str]:
    preferred = list(order or []) + [p for p in DISPLAY_NAMES if p not in (order or [])]
    return [p for p in preferred if p in names] + sorted(names - set(preferred))


def summarise(records: Sequence[dict[str, Any]],
              planners: Sequence[str] | None = None) -> list[ReportRow]:
    """Rows per (task, time limit, planner): tasks in first-seen order, then the limit,
    then planners in the given order (default: Table 1's)."""
    groups: dict[tuple[str, float, str], list[dict[str, Any]]] = {}
    for r in records:
        groups.setdefault((r["task"], float(r["time_limit_s"]), r["planner"]), []).append(r)
    tasks = list(dict.fromkeys(r["task"] for r in records))
    rows = []
    for task in tasks:
        limits = sorted({k[1] for k in groups if k[0] == task})
        for limit in limits:
            names = {k[2] for k in groups if k[0] == task and k[1] == limit}
            for planner in _planner_order(names, planners):
                trials = groups[(task, limit, planner)]
                wins = [r for r in trials if r["success"]]
                times = [float(r["planning_time_s"]) for r in wins]
                all_times = [float(r["planning_time_s"]) if r["success"] else limit
                             for r in trials]
                rows.append(ReportRow(
                    task, limit, planner, len(trials), len(wins),
                    sum(r.get("error") is not None for r in trials), _mean(times),
                    statistics.median(times) if times else None,
                    _mean([float(r["evaluations"]) for r in wins]),
                    _mean([float(r["plan_length"]) for r in wins]),
                    statistics.fmean(all_times),
                    _mean([float(r["plan_length_found"]) for r in wins
                           if r.get("plan_length_found") is not None]) or None,
                    statistics.median([float(r["evaluations"]) for r in wins])
                    if wins else None,
                    _median_search(wins)))
    return rows


def _median_search(wins: Sequence[dict[str, Any]]) -> float | None:
    """The median calls of the successes' searches, their shortcut's calls left out."""
    searched = [float(r["evaluations"]) - float(r["shortcut_calls"]) for r in wins
                if r.get("shortcut_calls") is not None]
    return statistics.median(searched) if searched else None


def _fmt(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def render_markdown(rows: Sequence[ReportRow]) -> str:
    """Table 1's layout: a block per task and time limit, planners as columns."""
    out = []
    blocks: dict[tuple[str, float], list[ReportRow]] = {}
    for row in rows:
        blocks.setdefault((row.task, row.time_limit_s), []).append(row)
    for (task, limit), block in blocks.items():
        trials = sorted({r.trials for r in block})
        count = str(trials[0]) if len(trials) == 1 else f"{trials[0]}–{trials[-1]}"
        noun = "trial" if trials == [1] else "trials"
        out.append(f"**{task}** (time limit {limit:g} s, {count} {noun} per planner)\n")
        out.append("| | " + " | ".join(DISPLAY_NAMES.get(r.planner, r.planner)
                                         for r in block) + " |")
        out.append("|---|" + "---:|" * len(block))
        lines = [
            ("Success rate [%]", [f"{100 * r.success_rate:.0f}" for r in block]),
            ("Mean planning time [s]", [_fmt(r.mean_time_s) for r in block]),
            ("Median planning time [s]", [_fmt(r.median_time_s) for r in block]),
            ("Skill evaluations per solve", [_fmt(r.evaluations_per_solve) for r in block]),
            ("Median skill evaluations per solve",
             [_fmt(r.median_evaluations) for r in block]),
            ("Plan length [steps]", [_fmt(r.plan_length) for r in block]),
        ]
        if any(r.plan_length_found is not None for r in block):
            lines.append(("Plan length as found [steps]",
                          [_fmt(r.plan_length_found) for r in block]))
        if any(r.median_search_evaluations is not None for r in block):
            lines.append(("Median search calls (less the shortcut's)",
                          [_fmt(r.median_search_evaluations) for r in block]))
        if any(r.errors for r in block):
            lines.append(("Crashed trials", [str(r.errors) for r in block]))
        for label, values in lines:
            out.append(f"| {label} | " + " | ".join(values) + " |")
        out.append("")
    return "\n".join(out)


def render_csv(rows: Sequence[ReportRow]) -> str:
    """One line per (task, time limit, planner), every figure."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["task", "time_limit_s", "planner", "trials", "successes", "success_rate",
                     "mean_time_s", "median_time_s", "evaluations_per_solve", "plan_length",
                     "mean_time_all_s", "errors", "median_evaluations",
                     "median_search_evaluations"])

    def num(value: float | None) -> str:
        return "" if value is None else f"{value:.3f}"

    for r in rows:
        writer.writerow([r.task, f"{r.time_limit_s:g}", r.planner, r.trials, r.successes,
                         f"{r.success_rate:.3f}", num(r.mean_time_s), num(r.median_time_s),
                         num(r.evaluations_per_solve), num(r.plan_length),
                         num(r.mean_time_all_s), r.errors, num(r.median_evaluations),
                         num(r.median_search_evaluations)])
    return buffer.getvalue()


def plot_success(records: Sequence[dict[str, Any]], task: str, path: Path,
                 planners: Sequence[str] | None = None) -> None:
    """Success rate against time budget for one task (its largest time limit), as a PNG."""
    import matplotlib

    matplotlib.use("Agg")  # files only; no display here or in CI
    import matplotlib.pyplot as plt
    import numpy as np

    mine = [r for r in records if r["task"] == task]
    limit = max(float(r["time_limit_s"]) for r in mine)
    mine = [r for r in mine if float(r["time_limit_s"]) == limit]
    budgets = np.linspace(0.0, limit, 241)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    for planner in _planner_order({r["planner"] for r in mine}, planners):
        trials = [r for r in mine if r["planner"] == planner]
        times = np.array([float(r["planning_time_s"]) for r in trials if r["success"]])
        rate = [100.0 * np.count_nonzero(times <= b) / len(trials) for b in budgets]
        ax.step(budgets, rate, where="post", label=DISPLAY_NAMES.get(planner, planner))
    ax.set_xlabel("time budget [s]")
    ax.set_ylabel("success rate [%]")
    ax.set_ylim(-3, 103)
    ax.set_xlim(0, limit)
    ax.grid(alpha=0.3)
    counts = Counter(r["planner"] for r in mine).values()
    count = f"{min(counts)}" if min(counts) == max(counts) else f"{min(counts)}–{max(counts)}"
    ax.set_title(f"{task}: success within the budget ({count} trials per planner)")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _file_name(task: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", task)


def write_report(out: Path, records: Sequence[dict[str, Any]],
                 planners: Sequence[str] | None = None) -> list[Path]:
    """Write ``table.md``, ``table.csv`` and ``success_<task>.png`` into ``out``.

    Returns:
        The files written.
    """
    rows = summarise(records, planners)
    written = [out / "table.md", out / "table.csv"]
    written[0].write_text(render_markdown(rows), encoding="utf-8")
    written[1].write_text(render_csv(rows), encoding="utf-8")
    for task in dict.fromkeys(r["task"] for r in records):
        path = out / f"success_{_file_name(task)}.png"
        plot_success(records, task, path, planners)
        written.append(path)
    return written
