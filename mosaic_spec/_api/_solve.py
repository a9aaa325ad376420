"""``solve``: plan a task and get a :class:`~mosaic_spec._api._plan.Plan` (what ``mosaic
solve`` runs)."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal

from mosaic_spec import deadline
from mosaic_spec._api._live import LiveRollouts, WatchedExecutor
from mosaic_spec._api._plan import Plan
from mosaic_spec._api._task import Task, as_task
from mosaic_spec.planners.base import Progress, StopToken
from mosaic_spec.runtime.executors import Executor
from mosaic_spec.runtime.plan_file import plan_file_from
from mosaic_spec.runtime.solve import SolveSettings, make_executor
from mosaic_spec.runtime.solve import solve as run_solve
from mosaic_spec.spec.task_files import task_file_hashes

__all__ = ["solve"]


def solve(task: Task | str | Path, *, seed: int | None = None,
          time_limit: float | None = None, max_evaluations: int | None = None,
          workers: int = 1, executor: Literal["local", "ray"] = "local",
          address: str | None = None, planner: str | None = None,
          progress: Callable[[Progress], None] | None = None,
          stop: StopToken | None = None, meshcat: Any | None = None) -> Plan:
    """Plan a task with MOSAIC (or another planner), and verify the plan end to end.

    The task is checked as ``mosaic validate`` checks it before the first skill call. An
    interrupt (Ctrl-C, or a notebook's stop button) ends the search between skill calls and
    returns what was found, marked ``interrupted``; a second one stops at once.

    Args:
        task: A :class:`Task` from :func:`load_task`, or a task file.
        seed: The planner's seed; the task's ``planner.seed`` when None.
        time_limit: Wall-time limit, seconds; the task's ``planner.time_limit_s`` when None.
        max_evaluations: Also stop after this many skill calls.
        workers: Skill calls evaluated at once (more than one runs a process pool, or Ray
            actors).
        executor: Where skill calls run: ``local`` (this process for one worker, a spawned
            process pool for more) or ``ray``.
        address: With ``executor="ray"``, the cluster to join; a local Ray is started
            without it.
        planner: A registered planner (``mosaic``, ``roadmap``, ``incremental_roadmap``,
            ``options``, ``cem``); the task's ``planner.algorithm`` when None.
        progress: Called with a :class:`~mosaic_spec.planners.base.Progress` snapshot (the
            graph's size, calls made, success rates, the best path) as the search goes.
        stop: Set it (``stop.stop()``, from another thread) to end the solve early.
        meshcat: A live Meshcat (pydrake's ``StartMeshcat()``): each skill call's rollout
            is animated in it as the solve takes its result, and a plan that is found
            replaces them at the end.

    Returns:
        The plan, solved or not: ``plan.solved``, ``plan.message`` and ``plan.stats`` say
        which and why.

    Raises:
        SpecError: Every issue of the task (``error.issues``), each located, or invalid
            planner options.
        PluginError: If the planner is not registered, or Ray is asked for and missing.
        ValueError: If ``executor`` is neither ``local`` nor ``ray``.
    """
    if executor not in ("local", "ray"):
        raise ValueError(f"executor '{executor}' is not an executor; valid: local, ray")
    task = as_task(task)
    loaded = task.loaded
    task._sync()
    settings = SolveSettings(planner=planner, seed=seed, time_limit_s=time_limit,
                             max_evaluations=max_evaluations, workers=workers,
                             executor=executor, address=address)
    stop = stop or StopToken()
    live = None
    pool: Executor | None = None
    if meshcat is not None:
        live = LiveRollouts(meshcat, loaded)
        pool = WatchedExecutor(make_executor(task.ref, workers, executor, address), live)
    try:
        with _interrupts_stop(stop):
            result, used = run_solve(task.ref, settings, progress=progress, executor=pool,
                                     stop=stop)
    finally:
        if pool is not None:
            pool.close()
    if live is not None and result.solved and result.verification is not None:
        live.animator.play(result.verification.times, result.verification.states)
    described = loaded.robot.description if loaded.robot is not None else None
    record = plan_file_from(result, task_path=task.path, task_name=loaded.task.name,
                            planner=used["planner"], seed=used["seed"],
                            variables=dict(task.variables),
                            robot=described.name if described else None,
                            joints=[*described.arm_joints, *described.gripper.joints]
                            if described else None, task_files=task_file_hashes(loaded))
    return Plan(record, task.path, allow_outside=task.allow_outside, stats=result.stats,
                verification=result.verification)


@contextmanager
def _interrupts_stop(stop: StopToken) -> Iterator[None]:
    """While inside, the first interrupt sets ``stop`` and stops the call running in this
    process at its next check (:func:`mosaic_spec.deadline.stop_calls`), so that the solve
    ends within a simulation step and writes what it found; the second raises
    ``KeyboardInterrupt``. Raised inside a Drake simulation, an interrupt came back as a
    RuntimeError, which the rollout reports as a diverged simulation, and the solve went on.
    Signals can be caught on the main thread only; elsewhere nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_interrupt(signum: int, frame: Any) -> None:
        if stop.stopped:
            raise KeyboardInterrupt
        stop.stop()
        deadline.stop_calls()

    previous = signal.signal(signal.SIGINT, on_interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        deadline.allow_calls()
