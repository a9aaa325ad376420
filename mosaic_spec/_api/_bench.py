"""``bench``: every (task, planner, seed) solved once, as a list of typed rows (what
``mosaic bench`` runs, without its report unless asked)."""

from __future__ import annotations

import csv
import io
import tempfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mosaic_spec._api._task import Task, as_task

if TYPE_CHECKING:
    from mosaic_spec.bench.sweep import SweepSettings, TrialSpec

__all__ = ["BenchRow", "BenchTable", "bench"]


@dataclass(frozen=True)
class BenchRow:
    """One trial: a task solved by a planner with a seed.

    Attributes:
        task: The task's name, with its template variables (``family[n=3]``).
        planner: The planner algorithm.
        seed: The planner's seed.
        time_limit_s: The solve's wall-time limit, seconds.
        success: Solved, verified, and within the time limit.
        solved: Solved and verified, whenever it finished.
        planning_time_s: The solve's wall time, seconds (None if the trial crashed).
        evaluations: Skill calls made (None if the trial crashed).
        plan_length: Steps of the plan, if solved.
        plan: The skills of the plan in order, if solved.
        cost: The plan's cost, if solved.
        message: Why the solve ended.
        error: The traceback of a trial that crashed, else None.
        task_path: The task file.
        max_evaluations: The solve's evaluation budget, if any.
    """

    task: str
    planner: str
    seed: int
    time_limit_s: float
    success: bool
    solved: bool
    planning_time_s: float | None
    evaluations: int | None
    plan_length: int | None
    plan: tuple[str, ...] | None
    cost: float | None
    message: str
    error: str | None
    task_path: str
    max_evaluations: int | None = None

    @classmethod
    def of_record(cls, record: dict[str, Any]) -> BenchRow:
        """The row of one ``raw.jsonl`` record."""
        plan = record.get("plan")
        return cls(task=record["task"], planner=record["planner"], seed=int(record["seed"]),
                   time_limit_s=float(record["time_limit_s"]),
                   success=bool(record["success"]), solved=bool(record["solved"]),
                   planning_time_s=record.get("planning_time_s"),
                   evaluations=record.get("evaluations"),
                   plan_length=record.get("plan_length"),
                   plan=tuple(plan) if plan is not None else None, cost=record.get("cost"),
                   message=str(record.get("message", "")), error=record.get("error"),
                   task_path=str(record.get("task_path", "")),
                   max_evaluations=record.get("max_evaluations"))


class BenchTable(list[BenchRow]):
    """The rows of a benchmark, in (task, planner, seed) order; a plain list otherwise."""

    def to_csv(self, path: str | Path | None = None) -> str:
        """The rows as CSV, one column per :class:`BenchRow` field (a plan as its skills
        joined by ``->``); written to ``path`` too when given.

        Returns:
            The CSV text.
        """
        names = [f.name for f in fields(BenchRow)]
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=names, lineterminator="\n")
        writer.writeheader()
        for row in self:
            values = asdict(row)
            values["plan"] = "->".join(row.plan) if row.plan is not None else ""
            writer.writerow({k: "" if v is None else v for k, v in values.items()})
        text = buffer.getvalue()
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text

    def success_rate(self, *, planner: str | None = None, task: str | None = None,
                     within_s: float | None = None) -> float:
        """The fraction of trials that succeeded, over the rows of a planner and task (all
        when None), counting only successes within ``within_s`` seconds when given.

        Raises:
            ValueError: If no row matches.
        """
        rows = [r for r in self if (planner is None or r.planner == planner)
                and (task is None or r.task == task)]
        if not rows:
            raise ValueError(f"no trial of planner {planner!r} on task {task!r}")
        ok = [r for r in rows if r.success and (
            within_s is None or (r.planning_time_s is not None
                                 and r.planning_time_s <= within_s))]
        return len(ok) / len(rows)


def bench(tasks: Task | str | Path | Iterable[Task | str | Path],
          planners: str | Sequence[str] = ("mosaic",), seeds: int | Sequence[int] = 1, *,
          time_limit: float = 120.0, max_evaluations: int | None = None,
          out: str | Path | None = None, workers: int = 1, executor: str = "local",
          address: str | None = None,
          on_row: Callable[[BenchRow], None] | None = None) -> BenchTable:
    """Solve every (task, planner, seed) once, as ``mosaic bench`` does.

    Args:
        tasks: Tasks from :func:`load_task` (a family's members each with their own
            variables) or task files.
        planners: Registered planner names.
        seeds: How many seeds (0 to n-1), or the seeds themselves, consecutive
            (``range(3, 6)``).
        time_limit: Wall-time limit of each solve, seconds.
        max_evaluations: Also stop each solve after this many skill calls.
        out: A folder to keep the trials in (``raw.jsonl``, resumable: a rerun skips
            what it holds) with the Table-1 report; none is kept when None.
        workers: Trials at once. One runs them in this process, reusing the tasks it
            compiled; more run in a spawned process pool (or on Ray actors).
        executor: ``local`` or ``ray``.
        address: With ``ray``, the cluster; a local Ray is started without it.
        on_row: Called with each trial's row as it finishes.

    Returns:
        One row per trial, in (task, planner, seed) order.

    Raises:
        SpecError: If a task fails a check of ``mosaic validate``: nothing runs then.
        PluginError: If a planner is not registered.
        ValueError: If the seeds are not consecutive, or the executor is unknown.
    """
    from mosaic_spec.bench.sweep import SweepSettings

    chosen = [as_task(t) for t in _many(tasks)]
    names = [planners] if isinstance(planners, str) else list(planners)
    seed_list = list(range(seeds)) if isinstance(seeds, int) else [int(s) for s in seeds]
    if not seed_list or seed_list != list(range(seed_list[0], seed_list[0] + len(seed_list))):
        raise ValueError(f"seeds must be a count or consecutive seeds; got {seeds!r}")
    if executor not in ("local", "ray"):
        raise ValueError(f"executor '{executor}' is not an executor; valid: local, ray")
    for task in chosen:
        task._sync()
    with tempfile.TemporaryDirectory(prefix="mosaic-bench-") as scratch:
        folder = Path(out) if out is not None else Path(scratch)
        settings = SweepSettings([t.ref for t in chosen], folder, names, len(seed_list),
                                 float(time_limit), seed_list[0], max_evaluations)

        def record_row(record: dict[str, Any]) -> None:
            if on_row is not None:
                on_row(BenchRow.of_record(record))

        planned, records = _run(settings, executor, workers, address,
                                report=out is not None, on_record=record_row)
    from mosaic_spec.bench.sweep import record_key

    order = {trial.key: index for index, trial in enumerate(planned)}
    records.sort(key=lambda r: order.get(record_key(r), len(order)))
    return BenchTable(BenchRow.of_record(r) for r in records)


def _many(tasks: Task | str | Path | Iterable[Task | str | Path]) -> list[Task | str | Path]:
    if isinstance(tasks, Task | str | Path):
        return [tasks]
    return list(tasks)


def _run(settings: SweepSettings, executor: str, workers: int, address: str | None, *,
         report: bool, on_record: Callable[[dict[str, Any]], None]
         ) -> tuple[list[TrialSpec], list[dict[str, Any]]]:
    """The sweep's trials and their records, running those its folder does not hold."""
    from mosaic_spec.bench.run import run_bench

    if executor == "ray" or workers > 1:
        outcome = run_bench(settings, executor=executor, workers=workers, address=address,
                            on_record=on_record)
        return outcome.planned, outcome.records
    from mosaic_spec.bench.report import write_report
    from mosaic_spec.bench.sweep import pending_trials, plan_trials, run_sweep, select_records
    from mosaic_spec.runtime.executors import InlineExecutor
    from mosaic_spec.runtime.task import check_task

    # One worker: the trials run here, on the tasks this process has compiled already (a
    # notebook that solved a task does not pay for a worker process and a second compile).
    planned = plan_trials(settings)
    for ref in dict.fromkeys(t.task for t in pending_trials(settings.out, planned)):
        check_task(ref)
    run_sweep(settings, InlineExecutor(), trials=planned, on_record=on_record,
              executor_name="inline")
    records = select_records(settings.out, planned)
    if report and records:
        write_report(settings.out, records, settings.planners)
    return planned, records
