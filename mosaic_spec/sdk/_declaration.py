"""A skill type's declaration: everything a spec needs to know of it, said once, without Drake.

A declaration names where the class lives, its params model, its roles, a summary, its
parameter space and the files it loads. It is generic over its params, so that its
``theta_space`` and ``checkpoints`` functions are typed by the model::

    SLIDE = SkillDeclaration(implementation="my_pkg.slide:Slide", params=SlideParams,
                             roles=("connector",), summary="Slide a box.",
                             theta_space=slide_theta_space)

The registry (``mosaic_spec.registry``) holds declarations only: listing skill types and
``mosaic validate --no-scene`` read them without importing the class.

A params field the library may leave out, because the skill reads it from the task (a
``SceneRef`` with a ``resolve`` rule) or from the robot model (a :class:`RobotDefault`),
is typed as the value it resolves to and defaults to :func:`from_task`::

    object: Annotated[str, SceneRef("object", resolve="goal_object")] = from_task()
    jaw_open_m: Annotated[float, RobotDefault("approach_opening_m")] = from_task(gt=0)

The base class fills every such field in before the skill sees its params, so the
skill's code reads ``self.p.object`` as a ``str``, never ``None``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Generic, TypeVar

from pydantic import BaseModel, Field

from mosaic_spec.errors import PluginError
from mosaic_spec.results import ThetaSpace

if TYPE_CHECKING:
    from mosaic_spec.sdk._base import Skill

__all__ = ["DeclaredParamsT", "SkillDeclaration", "declaration_of", "from_task"]

DeclaredParamsT = TypeVar("DeclaredParamsT", bound=BaseModel)
"""The params model a declaration is about."""


@dataclass(frozen=True)
class SkillDeclaration(Generic[DeclaredParamsT]):
    """What a spec needs to know of a skill type, importable without Drake or torch.

    Attributes:
        implementation: ``"module:Class"`` of the skill class, imported when a skill is built.
        params: The ``Params`` model (the library's ``params:`` block).
        roles: The roles it supports (``generator``, ``connector``); the class must subclass
            the matching base classes.
        summary: One line on what it does, for ``mosaic skills list``.
        theta_space: Its parameter space for given params: what ``sample_theta`` draws from
            (the evaluator refuses a draw outside it) and what a planner such as CEM
            searches. It is the default of :meth:`Skill.theta_space`, so a skill whose
            space the params alone fix states it here only; None when the space depends
            on the scene (the class then overrides ``theta_space``).
        checkpoints: The files the skill loads for given params, as ``{params key: name}``
            with names relative to the library file (``mosaic validate`` checks them).
        check_checkpoint: ``"module:function"`` that reads one such file and raises
            ``CheckpointError`` when it is not one the skill can load (may import torch).
        checkpoint_help: How to make a good checkpoint, added to "not found" messages.
        learning: ``"module:attr"`` of the skill's learning pipeline (a
            ``mosaic_spec.learning.Trainable``), for ``mosaic train`` and ``mosaic eval``;
            None for a skill that does not learn.
    """

    implementation: str
    params: type[DeclaredParamsT]
    roles: tuple[str, ...]
    summary: str = ""
    theta_space: Callable[[DeclaredParamsT], ThetaSpace] | None = None
    checkpoints: Callable[[DeclaredParamsT], Mapping[str, str]] | None = None
    check_checkpoint: str | None = None
    checkpoint_help: str = ""
    learning: str | None = None


def from_task(**constraints: Any) -> Any:
    """The default of a params field the library may leave out: the base class fills it in
    from the task (the field's ``SceneRef`` rule) or the robot model (its
    :class:`RobotDefault`) before the skill sees its params.

    Args:
        constraints: pydantic ``Field`` constraints on a value the library gives (``gt=0``).
    """
    return Field(None, **constraints)


def declaration_of(skill: type[Skill[Any]], params: type[BaseModel]) -> SkillDeclaration[Any]:
    """The registered declaration of a skill class with a params model: the one whose
    params model is ``params`` and whose implementation is the class or one it subclasses.

    Raises:
        PluginError: No registered declaration names that class and model.
    """
    from mosaic_spec.registry import SKILLS

    classes = {f"{k.__module__}:{k.__qualname__}" for k in skill.__mro__}
    for name in SKILLS.names():
        declared = SKILLS.declaration(name)
        if declared.params is params and declared.implementation in classes:
            return declared  # type: ignore[return-value]
    raise PluginError(f"no registered skill type declares {skill.__qualname__} with params "
                      f"{params.__name__}; register a SkillDeclaration for it",
                      code="bad_plugin")
