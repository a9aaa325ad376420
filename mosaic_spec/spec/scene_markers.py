"""The markers of skill params that name scene things, and the walk over a library's params.

A skill's ``Params`` field that names an object, a fixture or a region carries a
:class:`SceneRef` in its annotation; :func:`scene_refs` finds them. Both
:mod:`mosaic_spec.spec.skill_refs` (checking and resolving the names) and
:mod:`mosaic_spec.spec.skill_use` (what a skill does for a task) read them, so they live
here, below both. Nothing here imports Drake.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ValidationError

from mosaic_spec.errors import MosaicError
from mosaic_spec.spec.loader import LoadedTask

__all__ = ["Kind", "RobotDefault", "Rule", "SceneRef", "library_params", "robot_defaults",
           "scene_refs"]

Kind = Literal["object", "fixture", "region"]
Rule = Literal["goal_object", "support", "goal_region", "goal_objects", "unfit_goal_objects"]


@dataclass(frozen=True)
class SceneRef:
    """Marks a ``Params`` field whose value names scene things (one name or a list).

    Attributes:
        kind: What the names must be: an object, a fixture or a region of the scene.
        resolve: How a value left out (None) is filled from the task, if it may be left out.
        shape: The shape the named objects must have (``cylinder``), if any.
        movable: Whether the named objects must be ``movable: true``.
        of: The field naming the object that ``support`` and ``goal_region`` are about.
    """

    kind: Kind
    resolve: Rule | None = None
    shape: str | None = None
    movable: bool = False
    of: str = "object"


@dataclass(frozen=True)
class RobotDefault:
    """Marks a ``Params`` field that the robot model fills in when the library leaves it out
    (a jaw opening, a clearance of the gripper): the skill is built on the compiled robot,
    which knows its own hand.

    Attributes:
        attribute: The ``RobotModel.hand`` attribute that gives the value
            (``approach_opening_m``).
    """

    attribute: str


def robot_defaults(model: type[BaseModel]) -> dict[str, RobotDefault]:
    """The fields of a ``Params`` model that the robot model fills in, with their markers."""
    return {name: meta for name, info in model.model_fields.items() for meta in info.metadata
            if isinstance(meta, RobotDefault)}


def scene_refs(model: type[BaseModel]) -> dict[str, SceneRef]:
    """The fields of a ``Params`` model that name scene things, with their markers."""
    out = {}
    for name, info in model.model_fields.items():
        for meta in info.metadata:
            if isinstance(meta, SceneRef):
                out[name] = meta
    return out


def library_params(loaded: LoadedTask) -> Iterator[tuple[str, Any, BaseModel]]:
    """Every skill of a task's library whose type is registered and whose params validate:
    its name, its library entry and its params (``mosaic validate`` reports the others)."""
    from mosaic_spec.registry import SKILLS

    for name, spec in loaded.task.library().skills.items():
        try:
            model: Any = SKILLS.declaration(spec.type).params
            params = model.model_validate(spec.params)
        except (MosaicError, ValidationError):
            continue
        yield name, spec, params
