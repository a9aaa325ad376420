"""``mosaic bench`` end to end: plan the trials, run the missing ones, write the report.

:func:`run_bench` is the one call behind the command. It checks every task and
planner before anything runs, runs only the trials ``raw.jsonl`` does not hold
yet (see :mod:`mosaic_spec.bench.sweep`), then rebuilds the report from exactly
the trials the invocation names, whatever else the folder holds.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mosaic_spec.bench.report import render_markdown, summarise, write_report
from mosaic_spec.bench.sweep import (
    SweepSettings,
    SweepSummary,
    TrialSpec,
    log_run,
    make_sweep_executor,
    pending_trials,
    plan_trials,
    run_sweep,
    select_records,
)
from mosaic_spec.runtime.task import check_task

__all__ = ["BenchOutcome", "run_bench"]


@dataclass
class BenchOutcome:
    """What one ``mosaic bench`` invocation did.

    Attributes:
        planned: Every trial the invocation names.
        summary: What ran, or None when nothing ran (report only, or nothing pending).
        records: The ``raw.jsonl`` records of the planned trials.
        written: The report files written (none when there are no records).
        table: The Markdown table of the records ("" when there are none).
    """

    planned: list[TrialSpec]
    summary: SweepSummary | None = None
    records: list[dict[str, Any]] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)
    table: str = ""


def run_bench(settings: SweepSettings, *, executor: str = "local",
              workers: int | None = None, address: str | None = None,
              report_only: bool = False,
              on_start: Callable[[int, int], None] | None = None,
              on_record: Callable[[dict[str, Any]], None] | None = None) -> BenchOutcome:
    """Run the pending trials of a sweep (unless ``report_only``) and write its report.

    Args:
        settings: The sweep.
        executor: ``local`` (a process pool of ``workers``, 1 by default) or ``ray``
            (Ray actors at ``address``, by default one per CPU of the cluster).
        workers: Trials at once.
        address: Ray cluster address; without it a local Ray is started.
        report_only: Rebuild the report from ``raw.jsonl``; run nothing.
        on_start: Called before running with the number of pending trials and of those
            already done (progress bars); not called when ``report_only``.
        on_record: Called with each new record.

    Returns:
        What ran, the records of the planned trials and the report written.

    Raises:
        PluginError: If a planner is not registered, or Ray is asked for and missing.
        SpecError: If a task does not load, or fails a check of ``mosaic validate`` (a
            misspelt name in a skill's params, a bad checkpoint): nothing runs then.
        MosaicError: If ``raw.jsonl`` is corrupt.
    """
    t_start = time.perf_counter()
    outcome = BenchOutcome(plan_trials(settings))
    planned = outcome.planned
    if not report_only:
        todo = pending_trials(settings.out, planned)
        refs = list(dict.fromkeys(t.task for t in todo))
        for ref in refs:  # what validate refuses would fail every trial of it
            check_task(ref)
        try:
            pool = make_sweep_executor(executor, workers, address, refs) if todo else None
        except KeyboardInterrupt:  # Ctrl-C while the workers started: nothing ran
            pool = None
            stopped = SweepSummary(len(planned), len(planned) - len(todo), interrupted=True)
            outcome.summary = log_run(settings.out, stopped, t_start, executor, workers)
        if on_start is not None:
            on_start(len(todo), len(planned) - len(todo))
        if pool is not None:
            with pool:
                outcome.summary = run_sweep(settings, pool, trials=planned,
                                            on_record=on_record, executor_name=executor,
                                            t_start=t_start)
    outcome.records = select_records(settings.out, planned)
    if outcome.records:
        outcome.written = write_report(settings.out, outcome.records, settings.planners)
        outcome.table = render_markdown(summarise(outcome.records, settings.planners))
    return outcome
