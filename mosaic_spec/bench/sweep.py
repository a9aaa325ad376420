"""``mosaic bench``: every (task, planner, seed) solved once, saved one line at a time.

A *trial* is one ``solve`` of a task by a planner with a seed and a time limit,
run with an in-process executor inside whichever worker takes it; parallelism is
across trials (``--workers N`` runs N at once). Each finished trial is appended
to ``raw.jsonl`` as one JSON line and flushed, keyed by
``(task, planner, seed, time_limit_s, max_evaluations)``; a rerun skips the keys
already there, so an interrupted sweep resumes where it stopped. A trial that
was interrupted is not written (it is redone), and every invocation appends its
wall time to ``runs.jsonl``, so the sweep's total wall time survives running it
in parts.

A trial is a *success* when the planner returned a verified plan within the time
limit (a call still running at the deadline is stopped or abandoned there).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import signal
import socket
import time
import traceback
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import BrokenExecutor
from dataclasses import dataclass, field
from datetime import UTC, datetime
from functools import partial
from multiprocessing import resource_tracker
from pathlib import Path
from typing import Any

from mosaic_spec import deadline
from mosaic_spec.bench._interrupts import interrupt_after, interrupts_held
from mosaic_spec.bench.provenance import code_commit, task_location
from mosaic_spec.errors import MosaicError
from mosaic_spec.planners.base import PlanResult, StopToken
from mosaic_spec.runtime.executors import Executor, InlineExecutor
from mosaic_spec.runtime.task import TaskRef

__all__ = [
    "DEFAULT_PLANNERS",
    "RAW_FILE",
    "RUNS_FILE",
    "SweepSettings",
    "SweepSummary",
    "TrialSpec",
    "load_records",
    "log_run",
    "make_sweep_executor",
    "pending_trials",
    "plan_hash",
    "plan_trials",
    "record_key",
    "run_sweep",
    "run_trial",
    "select_records",
    "trial_record",
]

_log = logging.getLogger(__name__)

RAW_FILE = "raw.jsonl"
"""Name of the per-trial results file in a sweep's folder."""
RUNS_FILE = "runs.jsonl"
"""Name of the per-invocation log (wall time, trials run) in a sweep's folder."""
DEFAULT_PLANNERS = ("mosaic", "roadmap", "incremental_roadmap", "options", "cem")
"""MOSAIC and the four baselines of the paper's Table 1, in its order."""


@dataclass(frozen=True)
class TrialSpec:
    """One trial: which task, planner, seed and budget.

    Attributes:
        task: The task, by reference (picklable, for workers).
        task_name: The task's name (with its template variables), the key's first part.
        planner: Registered planner name.
        seed: The planner's seed.
        time_limit_s: Wall-time limit of the solve, seconds.
        max_evaluations: Evaluation budget, if any (for sweeps that must not depend on
            timing, such as the tests).
    """

    task: TaskRef
    task_name: str
    planner: str
    seed: int
    time_limit_s: float
    max_evaluations: int | None = None

    @property
    def key(self) -> tuple[Any, ...]:
        """The trial's identity in ``raw.jsonl``."""
        return (self.task_name, self.planner, self.seed, float(self.time_limit_s),
                self.max_evaluations)


def record_key(record: dict[str, Any]) -> tuple[Any, ...]:
    """The key of a ``raw.jsonl`` record (the same tuple as :attr:`TrialSpec.key`)."""
    return (record["task"], record["planner"], int(record["seed"]),
            float(record["time_limit_s"]), record.get("max_evaluations"))


def plan_hash(result: PlanResult) -> str | None:
    """A short hash of a solved plan's skills, roles and parameters (None when unsolved)."""
    if not result.solved:
        return None
    items = [[str(s.skill), s.role,
              sorted((k, round(float(v), 9)) for k, v in s.result.theta.items())]
             for s in result.steps]
    return hashlib.sha256(json.dumps(items).encode()).hexdigest()[:16]


def trial_record(spec: TrialSpec, result: PlanResult, trial_wall_s: float) -> dict[str, Any]:
    """The ``raw.jsonl`` line of a finished trial."""
    stats = result.stats
    planning = float(stats.wall_time_s)
    return {
        "task": spec.task_name,
        "task_path": task_location(spec.task.path),
        "commit": code_commit(),
        "planner": spec.planner,
        "seed": spec.seed,
        "time_limit_s": float(spec.time_limit_s),
        "max_evaluations": spec.max_evaluations,
        "solved": bool(result.solved),
        "success": bool(result.solved and planning <= spec.time_limit_s),
        "planning_time_s": round(planning, 3),
        "evaluations": stats.evaluations,
        "plan_length": len(result.steps) if result.solved else None,
        # Before the shortcut (None: the shortcut did not run).
        "plan_length_found": result.steps_found if result.solved else None,
        "shortcut_calls": result.shortcut_calls,
        "plan": [str(s.skill) for s in result.steps] if result.solved else None,
        "plan_hash": plan_hash(result),
        "cost": round(float(result.cost), 6) if result.solved else None,
        "message": result.message,
        "interrupted": bool(result.interrupted),
        "verifications": stats.verifications,
        "verification_failures": len(stats.verification_failures),
        "stats": stats.to_json(),
        "trace": [call.model_dump(mode="json") for call in result.trace],
        "trial_wall_s": round(trial_wall_s, 3),
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "finished_at": datetime.now(UTC).isoformat(timespec="seconds"),
        "error": None,
    }


def run_trial(spec: TrialSpec) -> dict[str, Any]:
    """Solve one trial in this process (its task compiled once per process); never raises
    but for an interrupt: a crash comes back as a record with ``error`` set."""
    from mosaic_spec.runtime.solve import SolveSettings, solve

    t0 = time.perf_counter()
    settings = SolveSettings(planner=spec.planner, seed=spec.seed,
                             time_limit_s=spec.time_limit_s,
                             max_evaluations=spec.max_evaluations)
    try:
        _TRIAL_STOP.clear()
        deadline.allow_calls()
        result, _ = solve(spec.task, settings, executor=InlineExecutor(), stop=_TRIAL_STOP)
    except Exception:  # one broken trial must not end a sweep of hundreds
        return error_record(spec, traceback.format_exc(), time.perf_counter() - t0)
    return trial_record(spec, result, time.perf_counter() - t0)


def error_record(spec: TrialSpec, message: str, trial_wall_s: float) -> dict[str, Any]:
    """The record of a trial that crashed: unsolved, with the traceback as ``error``."""
    return {"task": spec.task_name, "task_path": task_location(spec.task.path),
            "commit": code_commit(), "planner": spec.planner,
            "seed": spec.seed, "time_limit_s": float(spec.time_limit_s),
            "max_evaluations": spec.max_evaluations, "solved": False, "success": False,
            "planning_time_s": None, "evaluations": None, "plan_length": None, "plan": None,
            "plan_hash": None, "cost": None, "message": "the trial crashed",
            "interrupted": False, "trial_wall_s": round(trial_wall_s, 3),
            "host": socket.gethostname(), "pid": os.getpid(),
            "finished_at": datetime.now(UTC).isoformat(timespec="seconds"), "error": message}


@dataclass(frozen=True)
class SweepSettings:
    """What a sweep runs.

    Attributes:
        tasks: Task files, by reference.
        out: The sweep's folder (``raw.jsonl``, ``runs.jsonl``, the report).
        planners: Registered planner names; by default MOSAIC and the paper's baselines.
        trials: Seeds per (task, planner): ``seed_start`` to ``seed_start + trials - 1``.
            Ten, the least the results in docs/results.md are allowed.
        time_limit_s: Wall-time limit of each solve, seconds; 120 s as in docs/results.md.
        seed_start: First seed.
        max_evaluations: Evaluation budget of each solve, if any.
    """

    tasks: Sequence[TaskRef]
    out: Path
    planners: Sequence[str] = DEFAULT_PLANNERS
    trials: int = 10
    time_limit_s: float = 120.0
    seed_start: int = 0
    max_evaluations: int | None = None


def task_name(ref: TaskRef) -> str:
    """A task's name as sweeps key it: its ``name``, plus template variables if any.

    Raises:
        SpecError: If the task does not load.
    """
    loaded = ref.load()
    name = loaded.task.name
    if ref.variables:
        name += "[" + ",".join(f"{k}={v}" for k, v in ref.variables) + "]"
    return name


def plan_trials(settings: SweepSettings,
                names: Callable[[TaskRef], str] = task_name) -> list[TrialSpec]:
    """Every (task, planner, seed) of a sweep, tasks outermost, checked before anything runs.

    Raises:
        PluginError: If a planner is not registered (naming the valid ones).
        SpecError: If a task does not load.
    """
    from mosaic_spec.registry import PLANNERS

    for planner in settings.planners:
        PLANNERS.get(planner)
    trials = []
    for ref in settings.tasks:
        name = names(ref)
        for planner in settings.planners:
            for seed in range(settings.seed_start, settings.seed_start + settings.trials):
                trials.append(TrialSpec(ref, name, planner, seed, float(settings.time_limit_s),
                                        settings.max_evaluations))
    return trials


def load_records(path: Path) -> list[dict[str, Any]]:
    """The records of a ``raw.jsonl``; a torn last line (a killed sweep) is skipped.

    Raises:
        MosaicError: If a line other than the last is not JSON.
    """
    if not path.exists():
        return []
    lines = path.read_text(encoding="utf-8").splitlines()
    records = []
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError as exc:
            if number == len(lines):
                _log.warning("%s:%d: skipping a torn last line", path, number)
                continue
            raise MosaicError(f"{path}:{number}: not a JSON record ({exc.msg})") from exc
    return records


def select_records(out: Path, trials: Sequence[TrialSpec]) -> list[dict[str, Any]]:
    """The records of ``out/raw.jsonl`` that belong to ``trials``, whatever else it holds (a
    report covers exactly the trials its command names)."""
    keys = {t.key for t in trials}
    return [r for r in load_records(out / RAW_FILE) if record_key(r) in keys]


def pending_trials(out: Path, trials: Sequence[TrialSpec]) -> list[TrialSpec]:
    """The trials whose key ``out/raw.jsonl`` does not hold yet."""
    done = {record_key(r) for r in load_records(out / RAW_FILE)}
    return [t for t in trials if t.key not in done]


def make_sweep_executor(kind: str, workers: int | None, address: str | None,
                        warm: Sequence[TaskRef]) -> Executor:
    """The executor of a sweep: ``local``, a spawned process pool of ``workers`` (1 by
    default), or ``ray``, a pool of Ray actors (by default one per CPU of the cluster).
    Each worker compiles the ``warm`` tasks once, before any trial.

    Raises:
        PluginError: For ``ray`` when Ray is not installed.
    """
    if kind == "ray":
        from mosaic_spec.runtime.ray_executor import RayExecutor

        return RayExecutor(workers, address, warm)
    from mosaic_spec.runtime.executors import ProcessExecutor

    pool = None
    try:
        resource_tracker.ensure_running()  # it lets SIGINT through again once it has started
        with interrupts_held():
            pool = ProcessExecutor(workers or 1, warm=warm, initializer=_interrupt_only_trials)
    except KeyboardInterrupt:  # held while the workers started, raised when let through
        if pool is not None:
            pool.close()
        raise
    return pool


_running_trial = False
"""Whether this worker process is inside a trial (see :func:`_interrupt_only_trials`)."""

_TRIAL_STOP = StopToken()
"""The stop token of the trial this process runs (Ctrl-C sets it)."""


def _interrupt_only_trials() -> None:
    """Worker initializer: Ctrl-C reaches every process of the terminal's group. A worker
    inside a trial sets the trial's stop token and stops its running call at the call's
    next check (its planner returns early, marked interrupted, and the trial is not saved);
    an idle one ignores it, since dying there would break the pool."""

    def on_interrupt(signum: int, frame: Any) -> None:
        if _running_trial:
            _TRIAL_STOP.stop()
            deadline.stop_calls()

    signal.signal(signal.SIGINT, on_interrupt)
    if hasattr(signal, "pthread_sigmask"):  # held while this worker started (see above)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@dataclass(frozen=True)
class _Trial:
    """A trial function that marks its process as running a trial (picklable)."""

    fn: Callable[[TrialSpec], dict[str, Any]]

    def __call__(self, spec: TrialSpec) -> dict[str, Any]:
        global _running_trial
        _running_trial = True
        try:
            return self.fn(spec)
        finally:
            _running_trial = False


def _lost_record(spec: TrialSpec, why: str, *, started_at: float) -> dict[str, Any]:
    """The record of a trial whose worker died twice: crashed, and the sweep goes on."""
    return error_record(spec, f"crashed: {why}", time.perf_counter() - started_at)


@dataclass
class SweepSummary:
    """What one invocation of a sweep did (``stopped`` says why it ended early, if not
    by an interrupt)."""

    planned: int
    skipped: int
    run: int = 0
    errors: int = 0
    interrupted: bool = False
    stopped: str | None = None
    wall_s: float = 0.0
    records: list[dict[str, Any]] = field(default_factory=list)


def run_sweep(settings: SweepSettings, executor: Executor, *,
              trial_fn: Callable[[TrialSpec], dict[str, Any]] = run_trial,
              trials: Iterable[TrialSpec] | None = None,
              on_record: Callable[[dict[str, Any]], None] | None = None,
              executor_name: str = "local",
              t_start: float | None = None) -> SweepSummary:
    """Run the trials of a sweep that ``raw.jsonl`` does not hold yet, saving each as it ends.

    Args:
        settings: The sweep.
        executor: Where trials run (one trial per item; ``as_completed`` order).
        trial_fn: Runs one trial and returns its record (the tests pass a fake-world one).
        trials: The trials, if already planned (default: :func:`plan_trials`).
        on_record: Called with each new record (progress bars).
        executor_name: For ``runs.jsonl``.
        t_start: When the invocation started (``time.perf_counter``), if before this call,
            so that the wall time in ``runs.jsonl`` includes setting up the executor.

    Returns:
        What ran. An interrupt (Ctrl-C) ends the sweep early with ``interrupted`` set; the
        trials that finished are saved.
    """
    t0 = time.perf_counter() if t_start is None else t_start
    planned = list(trials) if trials is not None else plan_trials(settings)
    settings.out.mkdir(parents=True, exist_ok=True)
    raw = settings.out / RAW_FILE
    todo = pending_trials(settings.out, planned)
    summary = SweepSummary(len(planned), len(planned) - len(todo))
    try:
        with raw.open("a", encoding="utf-8") as sink:
            lost = partial(_lost_record, started_at=time.perf_counter())
            for _, record in executor.as_completed(_Trial(trial_fn), todo, on_lost=lost):
                if record.get("interrupted"):
                    # Ctrl-C reached the worker too; the trial is redone on resume.
                    summary.interrupted = True
                    break
                with interrupt_after():
                    sink.write(json.dumps(record, sort_keys=True) + "\n")
                    sink.flush()
                    os.fsync(sink.fileno())
                    summary.run += 1
                summary.errors += int(record.get("error") is not None)
                summary.records.append(record)
                if on_record is not None:
                    on_record(record)
    except KeyboardInterrupt:
        summary.interrupted = True
    except BrokenExecutor as exc:
        # Only an executor that cannot replace its workers gets here.
        summary.interrupted = True
        summary.stopped = f"a worker process died ({exc})"
    return log_run(settings.out, summary, t0, executor_name, executor.workers)


def log_run(out: Path, summary: SweepSummary, t0: float, executor_name: str,
            workers: int | None) -> SweepSummary:
    """Append the invocation's line to ``runs.jsonl``, its wall time counted from ``t0``."""
    summary.wall_s = time.perf_counter() - t0
    started = datetime.fromtimestamp(time.time() - summary.wall_s, UTC)
    out.mkdir(parents=True, exist_ok=True)
    with (out / RUNS_FILE).open("a", encoding="utf-8") as log:
        log.write(json.dumps({"started_at": started.isoformat(timespec="seconds"),
                              "wall_s": round(summary.wall_s, 1),
                              "trials_run": summary.run, "trials_skipped": summary.skipped,
                              "interrupted": summary.interrupted, "stopped": summary.stopped,
                              "executor": executor_name,
                              "workers": workers, "host": socket.gethostname()})
                  + "\n")
    return summary
