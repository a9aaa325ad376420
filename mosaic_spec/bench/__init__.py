"""Benchmarks: skill statistics, planner sweeps, their report and the command behind
``mosaic bench``.

* :mod:`~mosaic_spec.bench.run`: :func:`run_bench`, a sweep end to end (``mosaic bench``);
* :mod:`~mosaic_spec.bench.sweep`: the trials, resumable ``raw.jsonl``, the executors;
* :mod:`~mosaic_spec.bench.report`: Table 1 (Markdown, CSV) and the success plots;
* :mod:`~mosaic_spec.bench.skills`: per-skill figures (``mosaic skills bench``);
* trials on a Ray cluster use :mod:`~mosaic_spec.runtime.ray_executor` (optional ``ray``).

The names below are imported from their submodule on first use, so that importing one
submodule (the report, say) does not import the planners.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec.bench.report import render_csv, render_markdown, summarise, write_report
    from mosaic_spec.bench.run import BenchOutcome, run_bench
    from mosaic_spec.bench.skills import SkillBenchRow, bench_skills, bench_task_skills
    from mosaic_spec.bench.sweep import (
        SweepSettings,
        SweepSummary,
        TrialSpec,
        load_records,
        plan_trials,
        run_sweep,
    )

_HOMES = {
    "mosaic_spec.bench.report": ("render_csv", "render_markdown", "summarise", "write_report"),
    "mosaic_spec.bench.run": ("BenchOutcome", "run_bench"),
    "mosaic_spec.bench.skills": ("SkillBenchRow", "bench_skills", "bench_task_skills"),
    "mosaic_spec.bench.sweep": ("SweepSettings", "SweepSummary", "TrialSpec", "load_records",
                                "plan_trials", "run_sweep"),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

__all__ = [
    "BenchOutcome",
    "SkillBenchRow",
    "SweepSettings",
    "SweepSummary",
    "TrialSpec",
    "bench_skills",
    "bench_task_skills",
    "load_records",
    "plan_trials",
    "render_csv",
    "render_markdown",
    "run_bench",
    "run_sweep",
    "summarise",
    "write_report",
]


__getattr__ = lazy_getattr(__name__, _HOME_OF)
