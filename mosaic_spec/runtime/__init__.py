"""The wiring: where a task, its compiled scene and skills, a planner and an evaluator meet.

Everything upstream (``spec``, ``scene``, ``sim``, ``motion``, ``skills``,
``planners``) knows nothing of the others' assembly; ``bench`` and ``cli`` call in
here. Planners see a compiled task only through the typed ``Problem`` and
``Evaluator`` of :mod:`mosaic_spec.planners.base`.
"""

from mosaic_spec.runtime.evaluator import TaskEvaluator, run_call, verify_chain_of, verify_steps
from mosaic_spec.runtime.executors import Executor, InlineExecutor, ProcessExecutor
from mosaic_spec.runtime.plan_file import PlanFile, load_plan, plan_chain, plan_file_from
from mosaic_spec.runtime.solve import (
    SolveSettings,
    make_executor,
    make_planner,
    solve,
    task_of_plan,
    verify_plan,
)
from mosaic_spec.runtime.task import CompiledTask, TaskRef, build_skills, open_task

__all__ = [
    "CompiledTask",
    "Executor",
    "InlineExecutor",
    "PlanFile",
    "ProcessExecutor",
    "SolveSettings",
    "TaskEvaluator",
    "TaskRef",
    "build_skills",
    "load_plan",
    "make_executor",
    "make_planner",
    "open_task",
    "plan_chain",
    "plan_file_from",
    "run_call",
    "solve",
    "task_of_plan",
    "verify_chain_of",
    "verify_plan",
    "verify_steps",
]
