"""``mosaic bench``: a resumable sweep of (task, planner, seed) and its Table-1 report."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from mosaic_spec.cli._common import (
    AllowOutside,
    SetOption,
    err,
    fail,
    installed_files,
    say,
    variables,
)
from mosaic_spec.errors import MosaicError

__all__ = ["ExecutorKind", "bench"]


class ExecutorKind(StrEnum):
    """Where ``mosaic bench`` runs its trials."""

    local = "local"
    ray = "ray"


def bench(
    tasks: Annotated[list[Path], typer.Argument(help="Task files to benchmark.",
                                                      callback=installed_files)],
    planners: Annotated[str, typer.Option(
        "--planners", help="Comma-separated planner algorithms.")] = (
        "mosaic,roadmap,incremental_roadmap,options,cem"),
    trials: Annotated[int, typer.Option(help="Seeds per (task, planner).", min=1)] = 10,
    time_limit: Annotated[float, typer.Option(
        "--time-limit", help="Wall-time limit of each solve, seconds.", min=0.001)] = 120.0,
    out: Annotated[Path, typer.Option(
        "--out", help="Folder of raw.jsonl (resumable), runs.jsonl and the report.")] = Path(
        "out/bench"),
    workers: Annotated[int | None, typer.Option(
        help="Trials at once (local: 1 by default; ray: the cluster's CPUs).", min=1)] = None,
    executor: Annotated[ExecutorKind, typer.Option(
        help="local: a process pool on this machine; ray: actors on a Ray cluster.")] = (
        ExecutorKind.local),
    address: Annotated[str | None, typer.Option(
        help="Ray cluster address (e.g. auto); without it a local Ray is started.")] = None,
    seed_start: Annotated[int, typer.Option("--seed-start", help="First seed.", min=0)] = 0,
    max_evaluations: Annotated[int | None, typer.Option(
        "--max-evaluations", help="Also stop each solve after this many skill calls.",
        min=1)] = None,
    report_only: Annotated[bool, typer.Option(
        "--report-only", help="Rebuild the table and plots from raw.jsonl; run nothing.")] = (
        False),
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
) -> None:
    """Run every (task, planner, seed), resumably, and write a Table-1 report with plots."""
    from contextlib import nullcontext

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TaskID,
        TextColumn,
        TimeElapsedColumn,
    )

    from mosaic_spec.bench.run import run_bench
    from mosaic_spec.bench.sweep import RAW_FILE, SweepSettings
    from mosaic_spec.runtime.task import TaskRef

    names = [p.strip() for p in planners.split(",") if p.strip()]
    try:
        values = variables(set_)
    except MosaicError as exc:
        raise fail(exc, 2) from None
    missing = [str(t) for t in tasks if not t.exists()]
    if missing:
        say(f"no such task file: {', '.join(missing)}", error=True)
        raise typer.Exit(2)
    settings = SweepSettings([TaskRef.of(t, values, allow_outside) for t in tasks], out,
                             names, trials, time_limit, seed_start, max_evaluations)
    bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn(), console=err, transient=False)
    jobs: list[TaskID] = []

    def on_start(todo: int, done: int) -> None:
        jobs.append(bar.add_task(f"trials ({done} already done)", total=todo))

    def on_record(record: dict[str, Any]) -> None:
        outcome = ("solved" if record["success"] else
                   "crashed" if record.get("error") else "not solved")
        bar.update(jobs[0], advance=1, description=(
            f"{record['task']} {record['planner']} seed {record['seed']}: {outcome}"))

    try:
        with nullcontext() if report_only else bar:
            result = run_bench(settings, executor=executor.value, workers=workers,
                               address=address, report_only=report_only,
                               on_start=on_start, on_record=on_record)
    except MosaicError as exc:
        raise fail(exc) from None
    summary = result.summary
    if summary is not None:
        say(f"ran {summary.run} trials ({summary.skipped} already done, "
            f"{summary.errors} crashed) in {summary.wall_s:.0f} s")
    elif not report_only:
        say(f"nothing to run: all {len(result.planned)} trials are in {out / RAW_FILE}")
    if result.records:
        say(result.table)
        say("wrote " + ", ".join(str(p) for p in result.written))
    if summary is not None and summary.interrupted:
        say(f"{summary.stopped or 'interrupted'}; run the same command again to resume",
            error=True)
        raise typer.Exit(130)
    if not result.records:
        say(f"none of these trials is in {out / RAW_FILE}", error=True)
        raise typer.Exit(1)
