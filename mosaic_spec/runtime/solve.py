"""Library entry points behind ``mosaic solve``, ``verify`` and ``replay``: the wiring.

This is the one place where a task, its compiled scene and skills, a planner and
an evaluator meet: :func:`solve` compiles the task (once per process), builds
the planner from the task's options, and hands it the compiled task as its
``Problem`` and a :class:`~mosaic_spec.runtime.evaluator.TaskEvaluator`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import ValidationError

from mosaic_spec.errors import PlanFileError, SpecError
from mosaic_spec.planners.base import (
    Budget,
    Planner,
    PlanResult,
    Problem,
    ProgressCallback,
    SolveStopped,
    StopToken,
)
from mosaic_spec.planners.budget import Clock, finish_stopped
from mosaic_spec.registry import PLANNERS
from mosaic_spec.runtime.evaluator import GuardedProblem, TaskEvaluator, verify_chain_of
from mosaic_spec.runtime.executors import Executor, InlineExecutor, ProcessExecutor
from mosaic_spec.runtime.plan_file import PlanFile, load_plan, plan_chain
from mosaic_spec.runtime.task import CompiledTask, TaskRef, check_task, open_task
from mosaic_spec.verification import Verification

__all__ = ["SolveSettings", "make_executor", "make_planner", "solve", "task_of_plan",
           "verify_plan"]


@dataclass(frozen=True)
class SolveSettings:
    """Overrides of the task's planner settings (None keeps the task's value)."""

    planner: str | None = None
    seed: int | None = None
    time_limit_s: float | None = None
    max_evaluations: int | None = None
    workers: int = 1
    executor: Literal["local", "ray"] = "local"
    """Where skill calls run: this machine (in-process, or a process pool for several
    workers), or Ray actors, each holding the compiled task."""
    address: str | None = None
    """With ``executor="ray"``: the cluster to join; a local Ray is started without it."""
    shortcut: bool = True
    """After a plan verifies, drop and merge its needless steps while the time limit lasts,
    keeping each change that still verifies end to end (:mod:`mosaic_spec.planners.shortcut`);
    the same for every planner."""


def make_executor(ref: TaskRef, workers: int, kind: Literal["local", "ray"] = "local",
                  address: str | None = None) -> Executor:
    """The executor of a solve, with every worker's task compiled before the clock starts.

    ``local`` runs in this process for one worker and in a spawned process pool for more;
    ``ray`` runs on ``workers`` Ray actors.

    Raises:
        PluginError: If Ray is asked for and not installed.
    """
    if kind == "ray":
        from mosaic_spec.runtime.ray_executor import RayExecutor

        return RayExecutor(workers, address=address, warm=[ref])
    return InlineExecutor() if workers <= 1 else ProcessExecutor(workers, warm=[ref])


def make_planner(task: CompiledTask, name: str) -> Planner[Any]:
    """The registered planner ``name``, built from the task's options for it.

    The task's options belong to its own algorithm; another planner picked with
    ``--planner`` (or by a sweep) runs with its defaults rather than failing on them.

    Raises:
        PluginError: If the planner is not registered.
        SpecError: If the task's options do not fit the planner.
    """
    config = task.loaded.task.planner
    cls = PLANNERS.get(name)
    raw_options = config.options if name == config.algorithm else {}
    try:
        options = cls.Options.model_validate(raw_options)
    except ValidationError as exc:
        raise SpecError.single("invalid_options", f"planner.options: {exc.errors()[0]['msg']}",
                               task.loaded.locate(("planner", "options"))) from exc
    planner: Planner[Any] = cls(options)
    return planner


def solve(ref: TaskRef, settings: SolveSettings = SolveSettings(),
          progress: ProgressCallback | None = None,
          executor: Executor | None = None,
          stop: StopToken | None = None) -> tuple[PlanResult, dict[str, Any]]:
    """Plan a task.

    Args:
        ref: The task.
        settings: Planner, seed, limits, workers.
        progress: Called with snapshots for a live display.
        executor: Where skill calls run (one is made from ``settings`` when omitted).
        stop: Set it to end the solve early; the planner returns what it has, marked
            ``interrupted``.

    Returns:
        The result and what was actually used (planner, seed, time limit).

    Raises:
        SpecError: If the task fails a check of ``mosaic validate`` (every issue, located:
            a misspelt object in a skill's params, a bad checkpoint, an object not at rest),
            or the planner options are invalid.
        PluginError: If the planner is not registered.
    """
    # Everything validate refuses is refused here, before the first skill call: a name
    # that a skill's params misspell would otherwise surface as a KeyError deep in a skill.
    check_task(ref)
    task = open_task(ref)
    config = task.loaded.task.planner
    name = settings.planner or config.algorithm
    planner = make_planner(task, name)
    seed = config.seed if settings.seed is None else settings.seed
    budget = Budget(settings.time_limit_s or config.time_limit_s, settings.max_evaluations,
                    stop)
    own = executor is None
    executor = executor or make_executor(ref, settings.workers, settings.executor,
                                         settings.address)
    try:
        evaluator = TaskEvaluator(ref, executor)
        t_start = time.perf_counter()
        problem = GuardedProblem.of(task)
        try:
            result = planner.solve(problem, evaluator, budget, np.random.default_rng(seed),
                                   progress)
            if settings.shortcut and result.solved and not stopped(stop):
                shorten(result, evaluator, problem, deadline=t_start + budget.time_limit_s,
                        t_start=t_start)
        except SolveStopped as stop_:  # raised before the planner's search loop took over
            result = finish_stopped(evaluator, Clock(evaluator, budget), stop_)
    finally:
        if own:
            executor.close()
    return result, {"planner": name, "seed": seed, "time_limit_s": budget.time_limit_s}


def stopped(stop: StopToken | None) -> bool:
    """Whether a stop was asked for."""
    return stop is not None and stop.stopped


def shorten(result: PlanResult, evaluator: TaskEvaluator, problem: Problem, *,
            deadline: float, t_start: float) -> None:
    """Shorten a solved result's plan in place (:func:`~mosaic_spec.planners.shortcut.shortcut`)
    with what is left of the time limit, at most three calls per step; the solve's wall time
    then includes the shortcut's."""
    from mosaic_spec.planners.shortcut import prechecked, shortcut

    if result.verification is None:
        return
    result.steps_found = len(result.steps)
    calls_before = evaluator.stats.evaluations
    steps, verification, changes = shortcut(
        evaluator, result.steps, result.verification, problem.goal, deadline=deadline,
        max_calls=3 * len(result.steps), admits=prechecked(problem))
    result.steps, result.verification = steps, verification
    result.shortened = [change.to_json() for change in changes]
    result.shortcut_calls = evaluator.stats.evaluations - calls_before
    result.stats.wall_time_s = time.perf_counter() - t_start


def task_of_plan(plan_path: Path, plan: PlanFile, allow_outside: bool = False) -> TaskRef:
    """The task a plan belongs to (its path is relative to the plan file when relative);
    ``allow_outside`` as the solve was given it.

    Raises:
        PlanFileError: If the task file does not exist.
    """
    task = Path(plan.task)
    if not task.is_absolute():
        task = (plan_path.parent / task).resolve()
    if not task.exists():
        raise PlanFileError(f"{plan_path}: its task {plan.task} does not exist (looked for "
                            f"{task})")
    return TaskRef.of(task, plan.variables, allow_outside)


def verify_plan(plan_path: Path, *, allow_outside: bool = False
                ) -> tuple[PlanFile, Verification]:
    """Replay a plan open loop in a fresh simulation of its task and test the goal.

    Raises:
        PlanFileError: If the plan or its task cannot be read, or (``task_changed``) a file
            the task was read from has changed since the plan was made: said before
            anything is simulated.
    """
    from mosaic_spec.spec.task_files import changed_files

    plan = load_plan(plan_path)
    changed = changed_files(plan.task_files)
    if changed:
        more = f" (and {len(changed) - 1} more)" if len(changed) > 1 else ""
        raise PlanFileError(f"{plan_path}: the task has changed since the plan was made: "
                            f"{changed[0]}{more} differs from the file the plan was solved "
                            "on; solve the task again, or restore the file",
                            code="task_changed")
    task = open_task(task_of_plan(plan_path, plan, allow_outside))
    if plan.task_name != task.loaded.task.name:
        raise PlanFileError(f"{plan_path}: the plan is for task '{plan.task_name}', but "
                            f"{plan.task} is task '{task.loaded.task.name}'")
    return plan, verify_chain_of(task, plan_chain(plan))
