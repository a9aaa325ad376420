"""A task compiled in this process: its Drake scene, its skills bound to it, its goal.

A :class:`TaskRef` is the picklable name of a task (its path and template
variables); :func:`open_task` turns it into a :class:`CompiledTask`, cached per
process, so that a worker builds its Drake scene exactly once. A compiled task
is what planners see as their :class:`~mosaic_spec.planners.base.Problem`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mosaic_spec.errors import Issue, MosaicError, PluginError, SpecError
from mosaic_spec.results import SkillId
from mosaic_spec.sdk._base import check_skill_class
from mosaic_spec.spec.compile_conditions import CompiledCondition, compile_condition
from mosaic_spec.spec.loader import LoadedTask, load_task
from mosaic_spec.spec.skill_refs import skill_key_path
from mosaic_spec.spec.skill_use import skill_use
from mosaic_spec.state import WorldState

if TYPE_CHECKING:
    from mosaic_spec.results import Role
    from mosaic_spec.scene.compiler import CompiledScene
    from mosaic_spec.sdk import Skill, SkillContext

_log = logging.getLogger(__name__)

__all__ = ["CompiledTask", "TaskRef", "build_skills", "check_skill_class", "check_task",
           "forget_compiled_tasks", "open_task"]


@dataclass(frozen=True)
class TaskRef:
    """A task by reference, cheap to send to another process.

    Attributes:
        path: The task file.
        variables: Template variables (``--set``), as sorted pairs.
        allow_outside: Whether files outside the library root are allowed.
    """

    path: str
    variables: tuple[tuple[str, str], ...] = ()
    allow_outside: bool = False

    @classmethod
    def of(cls, path: Path | str, variables: dict[str, str] | None = None,
           allow_outside: bool = False) -> TaskRef:
        """A reference with an absolute path."""
        return cls(str(Path(path).resolve()), tuple(sorted((variables or {}).items())),
                   allow_outside)

    def load(self) -> LoadedTask:
        """Load the task (raises ``SpecError`` if it is invalid)."""
        return load_task(self.path, variables=dict(self.variables),
                         allow_outside=self.allow_outside)


@dataclass(frozen=True)
class CompiledTask:
    """A task compiled in this process, with its skills; a planner's ``Problem``.

    Attributes:
        ref: The task it was built from.
        loaded: The loaded task.
        scene: The compiled Drake scene.
        context: The skill services (simulation, motion) on that scene.
        skills: The library's enabled skills, bound to this scene, by the id the planner
            knows each by: the library's name, or the name and an object (``name[object]``)
            for each object of a skill whose calls choose their object
            (:func:`build_skills`).
        goal: The compiled goal condition.
        start: The start state.
    """

    ref: TaskRef
    loaded: LoadedTask
    scene: CompiledScene
    context: SkillContext
    skills: dict[SkillId, Skill]
    goal: CompiledCondition
    start: WorldState


def build_skills(loaded: LoadedTask, context: SkillContext) -> dict[SkillId, Skill]:
    """Instantiate every enabled skill of a task's library on a skill context.

    The declaration says what a type is: its params are validated against the declared
    model, and its roles are the declared ones the library asks for. The class must
    agree (:func:`check_skill_class`).

    Raises:
        PluginError: If a skill type is not registered, or its class disagrees with its
            declaration.
        SpecError: If a skill's params do not validate (``mosaic validate`` says where).
    """
    from pydantic import ValidationError

    from mosaic_spec.registry import SKILLS
    from mosaic_spec.results import SkillCrash

    skills: dict[SkillId, Skill] = {}
    for name, spec in loaded.task.library().skills.items():
        if not spec.enabled:
            continue
        declared = SKILLS.declaration(spec.type)
        cls = SKILLS.get(spec.type)
        check_skill_class(spec.type, cls, declared)
        try:
            params = declared.params.model_validate(spec.params)
        except ValidationError as exc:
            raise SpecError.single("invalid_params",
                                   f"skill '{name}': {exc.errors()[0]['msg']} (run mosaic "
                                   "validate for every problem and its location)",
                                   loaded.locate(skill_key_path(name, "params"))) from exc
        use = skill_use(name, params, context.geometry, spec.enabled)
        if use.left_out is not None:
            # Nothing to do in this task: never built, never called (mosaic show says why).
            _log.info("skill '%s' is left out of this task: %s", name, use.left_out)
            continue
        roles = tuple(r for r in spec.roles if r in declared.roles)
        if not roles:
            raise PluginError(f"skill '{name}' ({spec.type}) supports none of the roles "
                              f"{spec.roles}")
        try:
            skills.update(_instances(name, cls, context, params, roles))
        except MosaicError:
            raise
        except Exception as exc:  # a bug in the skill: name it, not a traceback
            crash = SkillCrash.of(exc)
            raise PluginError(f"skill '{name}' ({spec.type}) raised {crash.error_type} when "
                              f"it was built: {crash.message} (at {crash.where}; params "
                              f"{dict(spec.params)})", code="skill_crashed",
                              location=loaded.locate(skill_key_path(name))) from exc
    return skills


def _instances(name: str, cls: type[Skill], context: SkillContext, params: Any,
               roles: tuple[Role, ...]) -> dict[SkillId, Skill]:
    """The instances of one library skill, by the id the planner knows each by: the skill
    itself, or, when its params leave the object to each call (the goal puts several
    objects in regions that it fits), one per object, ``SkillId(name, object)``, each with
    its object named and the rest of its params resolved for it. This is where every
    :class:`~mosaic_spec.results.SkillId` of a solve is made."""
    from mosaic_spec.spec.skill_refs import object_choices

    choices = object_choices(params, context.geometry)
    if not choices:
        return {SkillId(name): cls(SkillId(name), context, params, roles)}
    (field, objects), *_ = choices.items()  # the shipped models have one object field
    return {SkillId(name, obj): cls(SkillId(name, obj), context,
                                    params.model_copy(update={field: obj}), roles)
            for obj in objects}


@lru_cache(maxsize=4)
def _compiled_scene(ref: TaskRef) -> CompiledScene:
    """The task's scene, compiled once per process (its directives' bodies lifted into it)."""
    from mosaic_spec.scene.compiler import compile_scene

    return compile_scene(ref.load())


@lru_cache(maxsize=4)
def _task_issues(ref: TaskRef) -> tuple[Issue, ...]:
    """What ``mosaic validate`` reports of a task, found once per process (the start checks
    simulate, and a sweep's worker solves the same task many times)."""
    from mosaic_spec.validation import compiled_task_issues

    return tuple(compiled_task_issues(_compiled_scene(ref)))


def check_task(ref: TaskRef) -> None:
    """Refuse a task that ``mosaic validate`` refuses, before any skill is built or called.

    Raises:
        SpecError: Every issue ``mosaic validate`` reports (each located, with its
            did-you-mean), in one raise.
        MosaicError: If the task does not load or its scene does not compile.
    """
    issues = _task_issues(ref)
    if issues:
        raise SpecError(issues=issues)


@lru_cache(maxsize=4)
def open_task(ref: TaskRef) -> CompiledTask:
    """The compiled task in this process, built on first use and then reused.

    It is not checked (workers open tasks that their solve checked already); call
    :func:`check_task` first where a task comes from a user.
    """
    from mosaic_spec.sdk import SkillContext

    scene = _compiled_scene(ref)
    loaded = scene.loaded
    context = SkillContext.for_scene(loaded, scene)
    skills = build_skills(loaded, context)
    goal = compile_condition(loaded.task.goal, scene.geometry)
    return CompiledTask(ref, loaded, scene, context, skills, goal, scene.start_state())


def forget_compiled_tasks() -> None:
    """Drop every task this process compiled and checked, so that the next use reads its
    files again: a notebook edits a task file between two solves, and :func:`open_task`
    would otherwise hand back the scene compiled from the old text."""
    open_task.cache_clear()
    _task_issues.cache_clear()
    _compiled_scene.cache_clear()
