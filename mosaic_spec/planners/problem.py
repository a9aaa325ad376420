"""What a planner works on: a task compiled once per process, with its skills bound to it.

A :class:`TaskRef` is the picklable name of a task (its path and template
variables); :func:`open_world` turns it into a :class:`SkillWorld` (scene,
simulation, motion planner, skills, compiled goal), cached per process, so a
worker builds its Drake scene exactly once.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from mosaic_spec.errors import PluginError, SpecError
from mosaic_spec.spec.loader import LoadedTask, load_task
from mosaic_spec.spec.world import CompiledCondition, compile_condition
from mosaic_spec.state import WorldState

__all__ = ["SkillWorld", "TaskRef", "build_skills", "open_world"]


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


@dataclass
class SkillWorld:
    """A task compiled in this process, with its services and skills.

    Attributes:
        ref: The task it was built from.
        loaded: The loaded task.
        scene: The compiled Drake scene.
        skills: The library's enabled skills, by name, bound to this scene.
        goal: The compiled goal condition.
        start: The start state.
    """

    ref: TaskRef
    loaded: LoadedTask
    scene: Any
    skills: dict[str, Any]
    goal: CompiledCondition
    start: WorldState


def build_skills(loaded: LoadedTask, context: Any) -> dict[str, Any]:
    """Instantiate every enabled skill of a task's library on a skill context.

    Raises:
        PluginError: If a skill type is not registered.
        SpecError: If a skill's params do not validate (``mosaic validate`` says where).
    """
    from pydantic import ValidationError

    from mosaic_spec.registry import SKILLS

    skills: dict[str, Any] = {}
    for name, spec in loaded.task.library().skills.items():
        if not spec.enabled:
            continue
        cls: Any = SKILLS.get(spec.type)
        try:
            params = cls.Params.model_validate(spec.params)
        except ValidationError as exc:
            raise SpecError.single("invalid_params",
                                   f"skill '{name}': {exc.errors()[0]['msg']} (run mosaic "
                                   "validate for every problem and its location)",
                                   loaded.locate(("skills", "skills", name, "params"))) from exc
        roles = tuple(r for r in spec.roles if r in cls.supported_roles)
        if not roles:
            raise PluginError(f"skill '{name}' ({spec.type}) supports none of the roles "
                              f"{spec.roles}")
        skills[name] = cls(name, context, params, roles)
    return skills


@lru_cache(maxsize=4)
def open_world(ref: TaskRef) -> SkillWorld:
    """The compiled world of a task in this process, built on first use and then reused."""
    from mosaic_spec.motion.planner import MotionPlanner
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.sim.rollout import Simulation
    from mosaic_spec.skills.base import SkillContext

    loaded = ref.load()
    scene = compile_scene(loaded)
    context = SkillContext(scene, Simulation(scene), MotionPlanner(loaded, scene.geometry))
    skills = build_skills(loaded, context)
    goal = compile_condition(loaded.task.goal, scene.geometry)
    return SkillWorld(ref, loaded, scene, skills, goal, scene.start_state())
