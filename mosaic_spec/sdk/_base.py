"""The skill interface: generators and connectors that return physics-validated results.

A *generator* proposes a trajectory together with the world it starts from
(an "island of competence"); a *connector* solves a boundary value problem
from a start state to a target state or condition. Both return a
:class:`~mosaic_spec.results.SkillResult`, successful or not; failures carry a
:class:`~mosaic_spec.reasons.Reason`.

What a skill type *is* is said once, in its declaration
(:class:`~mosaic_spec.sdk.SkillDeclaration`): its params model, its roles and its
parameter space.
The class says how it works. Its roles follow from the classes it subclasses
(:func:`roles_of`), its params are validated against the declared model and then
resolved against the scene (names the library leaves out) by :class:`Skill` before
the subclass sees them, and a file a params key names is found by
:meth:`Skill.params_file`.

Every call runs the same stages, in the template methods :meth:`Generator.generate`
and :meth:`Connector.connect`:

1. ``precheck(start, target)`` (connectors): a cheap refusal with its reason, before
   anything is planned;
2. ``motion(start, target, theta, rng)``: the call's motion, a table of keyframes
   composed into one command (:func:`~mosaic_spec.sdk.compose`), or a typed
   :class:`~mosaic_spec.sdk.Failure` saying which step could not be planned;
3. the rollout of that command (``context.rollout``, with the motion's contact rules);
4. ``judge(start, target, motion, end)``: whether the simulated end is what the skill
   promised, or the reason and the numbers why not;

ending in a keyword-only :class:`~mosaic_spec.results.SkillResult`. A skill whose call
simulates more than one rollout (legs planned one after another, a closed loop)
overrides :meth:`Skill.run`, stages 2-4, and joins its rollouts with
``SkillResult.from_rollouts``.

Every skill begins with its own collision-free approach from whatever arm
configuration it is handed and ends by retreating, so two results join when
their object poses and grasp agree (docs/architecture.md).
"""

from __future__ import annotations

import abc
import time
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Generic, Self, TypeVar, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationInfo, field_validator

from mosaic_spec.errors import PluginError
from mosaic_spec.reasons import Reason
from mosaic_spec.results import Role, SkillId, SkillResult, Target, Theta, ThetaSpace
from mosaic_spec.sdk._declaration import declaration_of
from mosaic_spec.sdk._motions import Failure, Motion
from mosaic_spec.spec.scene_markers import robot_defaults
from mosaic_spec.spec.skill_refs import resolve_params, skill_key_path
from mosaic_spec.state import WorldState

if TYPE_CHECKING:
    from mosaic_spec.registry import Declaration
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

    def with_scene_defaults(self, geometry: TaskGeometry) -> Self:
        """The params with what they leave out that depends on where things stand, beyond
        the names a ``SceneRef`` rule fills in (the edges of a table beside the robot): the
        base class calls it once those names are resolved, before the skill sees its
        params. The default leaves the params as they are.

        Args:
            geometry: The task's geometry (no Drake).
        """
        return self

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
            ``SceneRef`` with a ``resolve`` rule) is filled in from the task here, and
            what depends on where things stand (:meth:`SkillParams.with_scene_defaults`)
            from the geometry, and every value of the robot's hand it leaves out (a
            ``RobotDefault``) from the robot model, so the subclass sees a complete model.
        roles: The roles the library offers it in (a subset of :func:`roles_of`).
    """

    def __init__(self, name: str | SkillId, context: SkillContext, params: ParamsT,
                 roles: tuple[Role, ...]) -> None:
        self.skill_id = name if isinstance(name, SkillId) else SkillId(name)
        self.name = str(self.skill_id)
        self.context = context
        resolved = resolve_params(params, context.geometry, self.name)[0]
        resolved = resolved.with_scene_defaults(context.geometry)
        self.params: ParamsT = _with_robot_defaults(resolved, context)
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
        return self.context.resolve_file(str(getattr(self.p, key)),
                                         key_path=skill_key_path(self.library_name, "params",
                                                                 key), what=what)

    @property
    def is_generator(self) -> bool:
        """Whether the library offers this skill as a generator."""
        return "generator" in self.roles

    @property
    def is_connector(self) -> bool:
        """Whether the library offers this skill as a connector."""
        return "connector" in self.roles

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Draw parameters inside :meth:`theta_space`: by default each entry uniformly, in
        the order the space lists them (whole numbers for an ``integer`` entry). Override
        to weight the draws; the evaluator refuses a draw outside the space."""
        theta: Theta = {}
        for key, span in self.theta_space().items():
            theta[key] = (float(rng.integers(int(span.low), int(span.high) + 1))
                          if span.integer else float(rng.uniform(span.low, span.high)))
        return theta

    def theta_space(self) -> ThetaSpace:
        """The range of every entry :meth:`sample_theta` draws (planners that search over
        theta, such as CEM, stay inside it): the declaration's ``theta_space`` for these
        params. A skill whose space depends on the scene declares none and overrides this.

        Raises:
            PluginError: The declaration states no space and the class does not override
                this method.
        """
        space = self.declaration.theta_space
        if space is None:
            raise PluginError(f"skill '{self.name}': its declaration states no theta_space "
                              f"and {type(self).__qualname__} does not override "
                              "theta_space(); state the space in the declaration",
                              code="bad_plugin")
        return dict(space(self.p))

    @property
    def declaration(self) -> Declaration:
        """The registered declaration of this skill's type (its class and params model)."""
        found = self.__dict__.get("_declaration")
        if found is None:
            found = self.__dict__["_declaration"] = declaration_of(type(self), type(self.p))
        return found

    # -- the stages of a call (the template methods run them) -------------------------------

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """Stage 1: a cheap test that a call cannot work, with the reason; None if it might.
        ``connect`` runs it before anything is planned, and planners ask it before they
        spend a call.

        Generators are asked with ``target`` the state they would start from; connectors
        with their target state or condition.
        """
        return None

    def motion(self, start: WorldState | None, target: Target | None, theta: Theta,
               rng: np.random.Generator) -> Motion | Failure:
        """Stage 2: the call's motion from ``start``, planned and not yet simulated: a
        :class:`Motion` (a table of keyframes composed with :meth:`Motion.compose`, the
        contact rules of its rollout), or a :class:`Failure` (a refusal, or the step that
        could not be planned, with its reason).

        Args:
            start: Where the call starts; None for a generator's call without a state, which
                proposes its own start (the task's start, or an island changed from it) and
                returns it as ``Motion.start`` (``Failure.start`` when refused there).
            target: A connector's target; None for a generator's call.
            theta: The parameters.
            rng: The only source of randomness.
        """
        raise NotImplementedError(f"{type(self).__qualname__} defines neither motion() nor "
                                  "run(); a skill fills in one of them")

    def judge(self, start: WorldState, target: Target | None, motion: Motion,
              end: WorldState) -> tuple[Reason, str] | None:
        """Stage 4: why the simulated ``end`` is not what the skill promised (the reason and
        the numbers), or None when it is. The default accepts every rollout that ran
        through (no collision, nothing disturbed)."""
        return None

    def run(self, start: WorldState | None, target: Target | None, theta: Theta,
            rng: np.random.Generator) -> SkillResult:
        """Stages 2-4: plan the motion, simulate it, judge the end. Override this instead of
        :meth:`motion` and :meth:`judge` when a call simulates more than one rollout, and
        build the result with ``SkillResult.from_rollouts``."""
        t0 = time.perf_counter()
        planned = self.motion(start, target, theta, rng)
        if start is None:
            start = self.context.start_state()
        if isinstance(planned, Failure):
            return SkillResult.failure(self.name, planned.reason, planned.message,
                                       planned.start or start,
                                       theta if planned.theta is None else planned.theta,
                                       planned.solve_time_s)
        solve_time = time.perf_counter() - t0
        begin = planned.start or start
        theta = theta if planned.theta is None else planned.theta
        rollout = self.context.rollout(begin, planned.command, touching=planned.touching,
                                       still=planned.still)
        if not rollout.ok:
            return SkillResult.rollout_failed(self.name, begin, theta, solve_time, rollout,
                                              planned.command)
        verdict = self.judge(begin, target, planned, rollout.end)
        if verdict is not None:
            return SkillResult.failure(self.name, verdict[0], verdict[1], begin, theta,
                                       solve_time, rollout, planned.command)
        return SkillResult.success(self.name, begin, planned.command, rollout, theta,
                                   solve_time)

    def refuse(self, start: WorldState, theta: Theta, refused: tuple[Reason, str]
               ) -> SkillResult:
        """The result of a call refused before anything was planned."""
        return SkillResult.failure(self.name, refused[0], refused[1], start, theta)

    def describe(self) -> Mapping[str, Any]:
        """Parameters for reports."""
        return self.params.model_dump()


class Generator(Skill[ParamsT]):
    """A skill that proposes trajectories from states of its own choosing."""

    def generate(self, state: WorldState | None, theta: Theta,
                 rng: np.random.Generator) -> SkillResult:
        """Propose and simulate a trajectory: the template of a generator's call, the stages
        of :meth:`Skill.run`. Without a state the motion stage is asked with ``start=None``
        and proposes its own start (an island), which it returns as ``Motion.start``.

        Args:
            state: A world to start from, or None to let the skill choose (from the task's
                start, changing only what the skill is about).
            theta: Parameters from :meth:`sample_theta`.
            rng: The only source of randomness.
        """
        return self.run(state, None, theta, rng)


class Connector(Skill[ParamsT]):
    """A skill that solves a boundary value problem between a state and a target."""

    def connect(self, start: WorldState, target: Target, theta: Theta,
                rng: np.random.Generator) -> SkillResult:
        """Move the world from ``start`` to a state that matches ``target``: the template of
        a connector's call, :meth:`Skill.precheck` and then the stages of :meth:`Skill.run`.

        Args:
            start: The world to start from.
            target: A world state to match (objects and grasp) or a condition to satisfy.
            theta: Parameters from :meth:`sample_theta`.
            rng: The only source of randomness.
        """
        refused = self.precheck(start, target)
        if refused is not None:
            return self.refuse(start, theta, refused)
        return self.run(start, target, theta, rng)


def _with_robot_defaults(params: ParamsT, context: SkillContext) -> ParamsT:
    """``params`` with every value of the robot's hand it leaves out (a ``RobotDefault``
    field that is None) read from the compiled robot model."""
    hand = context.robot.hand
    update = {name: getattr(hand, marker.attribute)
              for name, marker in robot_defaults(type(params)).items()
              if getattr(params, name) is None}
    return params.model_copy(update=update) if update else params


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


def check_skill_class(type_name: str, cls: type[Any], declared: Declaration) -> None:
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
