"""The skill interface: generators and connectors that return physics-validated results.

A *generator* proposes a trajectory together with the world it starts from
(an "island of competence"); a *connector* solves a boundary value problem
from a start state to a target state or condition. Both return a
:class:`~mosaic_spec.results.SkillResult`, successful or not; failures carry a
:class:`~mosaic_spec.reasons.Reason`.

What a skill type *is* is said once, in its declaration
(:class:`~mosaic_spec.registry.SkillDeclaration`): its params model and its roles.
The class says how it works. Its roles follow from the classes it subclasses
(:func:`roles_of`), its params are validated against the declared model and then
resolved against the scene (names the library leaves out) by :class:`Skill` before
the subclass sees them, and a file a params key names is found by
:meth:`Skill.params_file`.

Every skill begins with its own collision-free approach from whatever arm
configuration it is handed and ends by retreating, so two results join when
their object poses and grasp agree (docs/architecture.md).
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Generic, TypeVar, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationInfo, field_validator

from mosaic_spec.errors import PluginError
from mosaic_spec.reasons import Reason
from mosaic_spec.results import Role, SkillId, Target, Theta, ThetaSpace
from mosaic_spec.spec.skill_refs import resolve_params, skill_key_path
from mosaic_spec.state import WorldState

if TYPE_CHECKING:
    from mosaic_spec.registry import SkillDeclaration
    from mosaic_spec.results import SkillResult
    from mosaic_spec.sdk._services import SkillContext
    from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = ["Connector", "Generator", "ParamsT", "Skill", "SkillParams", "params_type_of",
           "roles_of"]


class SkillParams(BaseModel):
    """Base of every skill's ``Params`` model (the library's ``params:`` block)."""

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)

    needs_held: ClassVar[bool] = False
    """Whether the skill starts only where its object is already held (a carry): it serves
    a part of the goal only beside a skill that can take the object from where it lies,
    so ``mosaic validate`` does not count it alone."""

    @field_validator("*", mode="before")
    @classmethod
    def _no_truth_values_for_numbers(cls, value: Any, info: ValidationInfo) -> Any:
        """pydantic takes ``true`` for the number 1: a numeric param refuses a truth value
        (``min_overhang_m: true`` is a slip, not a metre)."""
        flags = [value] if isinstance(value, bool) else (
            [v for v in value if isinstance(v, bool)] if isinstance(value, list | tuple) else [])
        name = info.field_name
        if flags and name is not None and _numeric_only(cls.model_fields[name].annotation):
            raise ValueError(f"expected a number, not the truth value {str(flags[0]).lower()}")
        return value

    def object_fits(self, geometry: TaskGeometry, obj: str) -> str | None:
        """The skill's fit test: why it cannot act on ``obj`` (too wide, not flat, not
        ``movable``), or None when it can. When the library leaves ``object`` out and the
        goal puts several objects in regions, the skill acts on each of them that it fits,
        the planner choosing per call. Without Drake: it reads the spec's shapes only.
        The default fits every object.

        Args:
            geometry: The task's geometry (shapes, poses, regions).
            obj: An object of the scene.
        """
        return None


def _leaf_types(annotation: Any) -> set[Any]:
    """The types a type annotation ends in, through unions, lists, tuples and Annotated."""
    args = get_args(annotation)
    if not args:
        return {annotation}
    return set().union(*(_leaf_types(arg) for arg in args))


def _numeric_only(annotation: Any) -> bool:
    """Whether a param's values are numbers (int or float) and never a flag, a name or
    anything at all."""
    leaves = _leaf_types(annotation)
    return bool(leaves & {int, float}) and not leaves & {bool, Any, str, object}


ParamsT = TypeVar("ParamsT", bound=SkillParams)
"""A skill type's ``Params`` model, so that ``self.p`` is typed as it."""


class Skill(abc.ABC, Generic[ParamsT]):
    """What generators and connectors share: a name, roles, parameters and a context.

    Subclass with the type of the declared ``Params`` model,
    ``class MySkill(Connector[MyParams])``, and ``self.p`` is typed as it.

    Args:
        name: The skill's name in the library, or the id of the instance acting on one
            object (``SkillId("transport", "can")``, named ``transport[can]``).
        context: The scene services.
        params: The validated ``params:`` block. Every scene name it leaves out (a
            ``SceneRef`` with a ``resolve`` rule) is filled in from the task here, so the
            subclass sees a complete model.
        roles: The roles the library offers it in (a subset of :func:`roles_of`).
    """

    def __init__(self, name: str | SkillId, context: SkillContext, params: ParamsT,
                 roles: tuple[Role, ...]) -> None:
        self.skill_id = name if isinstance(name, SkillId) else SkillId(name)
        self.name = str(self.skill_id)
        self.context = context
        self.params: ParamsT = resolve_params(params, context.scene.geometry, self.name)[0]
        self.roles = roles

    @property
    def p(self) -> ParamsT:
        """The parameters, typed as this skill type's ``Params`` model."""
        return self.params

    @property
    def library_name(self) -> str:
        """The skill's name in the library (``transport`` for ``transport[can]``, the
        instance acting on ``can``)."""
        return self.skill_id.skill

    def params_file(self, key: str, what: str = "file") -> Path:
        """The file a params key names (e.g. a checkpoint), resolved as the library names
        it: relative to the library file, confined to its root, ``pkg:`` names allowed.

        Raises:
            SpecError: Located at the key in the library: the file is missing or outside
                the root.
        """
        return self.context.scene.loaded.resolve(str(getattr(self.p, key)),
                                                 key_path=skill_key_path(self.library_name,
                                                                         "params", key),
                                                 what=what)

    @property
    def is_generator(self) -> bool:
        """Whether the library offers this skill as a generator."""
        return "generator" in self.roles

    @property
    def is_connector(self) -> bool:
        """Whether the library offers this skill as a connector."""
        return "connector" in self.roles

    @abc.abstractmethod
    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Draw parameters from the skill's ranges."""

    @abc.abstractmethod
    def theta_space(self) -> ThetaSpace:
        """The declared range of every entry :meth:`sample_theta` draws (planners that
        search over theta, such as CEM, stay inside it)."""

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """A cheap test that a call cannot work, with the reason; None if it might.

        Generators are asked with ``target`` the state they would start from; connectors
        with their target state or condition.
        """
        return None

    def describe(self) -> Mapping[str, Any]:
        """Parameters for reports."""
        return self.params.model_dump()


class Generator(Skill[ParamsT]):
    """A skill that proposes trajectories from states of its own choosing."""

    @abc.abstractmethod
    def generate(self, state: WorldState | None, theta: Theta,
                 rng: np.random.Generator) -> SkillResult:
        """Propose and simulate a trajectory.

        Args:
            state: A world to start from, or None to let the skill choose (from the task's
                start, changing only what the skill is about).
            theta: Parameters from :meth:`sample_theta`.
            rng: The only source of randomness.
        """


class Connector(Skill[ParamsT]):
    """A skill that solves a boundary value problem between a state and a target."""

    @abc.abstractmethod
    def connect(self, start: WorldState, target: Target, theta: Theta,
                rng: np.random.Generator) -> SkillResult:
        """Move the world from ``start`` to a state that matches ``target``.

        Args:
            start: The world to start from.
            target: A world state to match (objects and grasp) or a condition to satisfy.
            theta: Parameters from :meth:`sample_theta`.
            rng: The only source of randomness.
        """


def roles_of(cls: type[Skill[Any]]) -> tuple[Role, ...]:
    """The roles a skill class can play: what it subclasses, Generator and/or Connector."""
    roles: list[Role] = []
    if issubclass(cls, Generator):
        roles.append("generator")
    if issubclass(cls, Connector):
        roles.append("connector")
    return tuple(roles)


def params_type_of(cls: type[Skill[Any]]) -> type[SkillParams] | None:
    """The params model a skill class is written for (``Connector[MyParams]``), or None
    when it names none."""
    for klass in cls.__mro__:
        for base in getattr(klass, "__orig_bases__", ()):
            for arg in get_args(base):
                if isinstance(arg, type) and issubclass(arg, SkillParams):
                    return arg
    return None


def check_skill_class(type_name: str, cls: type[Any], declared: SkillDeclaration) -> None:
    """A skill class agrees with its declaration: it is a Skill, it plays every declared
    role (it subclasses Generator and/or Connector) and, if it names a params model in
    its generic, that model is the declared one.

    Raises:
        PluginError: Naming what disagrees.
    """
    where = f"skill type '{type_name}' ({declared.implementation})"
    if not (isinstance(cls, type) and issubclass(cls, Skill)):
        raise PluginError(f"{where} is {cls!r}, not a Generator or Connector subclass",
                          code="bad_plugin")
    missing = [r for r in declared.roles if r not in roles_of(cls)]
    if missing:
        raise PluginError(f"{where} is declared as a {' and '.join(missing)} but does not "
                          f"subclass {' or '.join(r.capitalize() for r in missing)}",
                          code="bad_plugin")
    written_for = params_type_of(cls)
    if written_for is not None and not issubclass(declared.params, written_for):
        raise PluginError(f"{where} is written for params {written_for.__name__}, but its "
                          f"declaration names {declared.params.__name__}; use one model",
                          code="bad_plugin")
