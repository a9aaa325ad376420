"""Library entry points behind ``mosaic solve``, ``verify`` and ``replay``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from mosaic_spec.errors import PlanFileError, SpecError
from mosaic_spec.plan import PlanFile, load_plan
from mosaic_spec.planners.base import Budget, PlanResult, PlanStep, ProgressCallback, Verification
from mosaic_spec.planners.evaluator import Evaluator, Executor, InlineExecutor, ProcessExecutor
from mosaic_spec.planners.problem import TaskRef, open_world
from mosaic_spec.registry import PLANNERS
from mosaic_spec.skills.base import SkillResult
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["SolveSettings", "make_executor", "plan_steps", "solve", "verify_plan"]


@dataclass(frozen=True)
class SolveSettings:
    """Overrides of the task's planner settings (None keeps the task's value)."""

    planner: str | None = None
    seed: int | None = None
    time_limit_s: float | None = None
    max_evaluations: int | None = None
    workers: int = 1


def make_executor(ref: TaskRef, workers: int) -> Executor:
    """In-process for one worker, a spawned process pool (each compiling once) for more."""
    return InlineExecutor() if workers <= 1 else ProcessExecutor(workers, warm=[ref])


def solve(ref: TaskRef, settings: SolveSettings = SolveSettings(),
          progress: ProgressCallback | None = None,
          executor: Executor | None = None) -> tuple[PlanResult, dict[str, Any]]:
    """Plan a task.

    Returns:
        The result and what was actually used (planner, seed, time limit).

    Raises:
        SpecError: If the task or the planner options are invalid.
        PluginError: If the planner is not registered.
    """
    world = open_world(ref)
    config = world.loaded.task.planner
    name = settings.planner or config.algorithm
    cls: Any = PLANNERS.get(name)
    # The task's options belong to its own algorithm; another planner picked with
    # --planner (or by a sweep) runs with its defaults rather than failing on them.
    raw_options = config.options if name == config.algorithm else {}
    try:
        options = cls.Options.model_validate(raw_options)
    except ValidationError as exc:
        raise SpecError.single("invalid_options", f"planner.options: {exc.errors()[0]['msg']}",
                               world.loaded.locate(("planner", "options"))) from exc
    planner = cls(options, config.oracle)
    seed = config.seed if settings.seed is None else settings.seed
    budget = Budget(settings.time_limit_s or config.time_limit_s, settings.max_evaluations)
    own = executor is None
    executor = executor or make_executor(ref, settings.workers)
    try:
        evaluator = Evaluator(ref, executor)
        result = planner.solve(evaluator, budget, np.random.default_rng(seed), progress)
    finally:
        if own:
            executor.close()
    return result, {"planner": name, "seed": seed, "time_limit_s": budget.time_limit_s}


def plan_steps(plan: PlanFile) -> list[PlanStep]:
    """The steps of a plan file as planner steps (for replay and verification)."""
    steps = []
    for record in plan.steps:
        result = SkillResult(
            record.skill, True, None, "", WorldState.from_json(record.start.model_dump()),
            WorldState.from_json(record.expected_end.model_dump()),
            JointTrajectory.from_json(record.trajectory.model_dump()), cost=record.cost,
            theta=dict(record.theta))
        steps.append(PlanStep(record.skill, record.role, result))
    return steps


def task_of_plan(plan_path: Path, plan: PlanFile) -> TaskRef:
    """The task a plan belongs to (its path is relative to the plan file when relative)."""
    task = Path(plan.task)
    if not task.is_absolute():
        task = (plan_path.parent / task).resolve()
    if not task.exists():
        raise PlanFileError(f"{plan_path}: its task {plan.task} does not exist (looked for "
                            f"{task})")
    return TaskRef.of(task, plan.variables)


def verify_plan(plan_path: Path) -> tuple[PlanFile, Verification]:
    """Replay a plan open loop in a fresh simulation of its task and test the goal.

    Raises:
        PlanFileError: If the plan or its task cannot be read.
    """
    from mosaic_spec.planners.base import verify_steps

    plan = load_plan(plan_path)
    world = open_world(task_of_plan(plan_path, plan))
    if plan.task_name != world.loaded.task.name:
        raise PlanFileError(f"{plan_path}: the plan is for task '{plan.task_name}', but "
                            f"{plan.task} is task '{world.loaded.task.name}'")
    return plan, verify_steps(world, plan_steps(plan))
