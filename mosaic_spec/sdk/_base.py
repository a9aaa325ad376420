"""The skill interface: generators and connectors that return physics-validated results.

A *generator* proposes a trajectory together with the world it starts from
(an "island of competence"); a *connector* solves a boundary value problem
from a start state to a target state or condition. Both return a
:class:`SkillResult`, successful or not; failures carry a :class:`Reason`.

Every skill begins with its own collision-free approach from whatever arm
configuration it is handed and ends by retreating, so two results join when
their object poses and grasp agree (docs/architecture.md).
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, Generic, Literal, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from mosaic_spec.reasons import Reason
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from mosaic_spec.motion.planner import MotionPlanner
    from mosaic_spec.scene.compiler import CompiledScene
    from mosaic_spec.sim.rollout import Rollout, Simulation
    from mosaic_spec.spec.loader import LoadedTask

__all__ = [
    "Connector",
    "Generator",
    "ParamsT",
    "Role",
    "Skill",
    "SkillContext",
    "SkillCrash",
    "SkillParams",
    "SkillResult",
    "Target",
    "Theta",
    "ThetaRange",
    "ThetaSpace",
]

Role = Literal["generator", "connector"]
Theta = dict[str, float]
"""Sampled skill parameters, by name (SI units)."""


@dataclass(frozen=True)
class ThetaRange:
    """The range one entry of theta is drawn from.

    Attributes:
        low: Smallest value (SI units, as the entry itself).
        high: Largest value.
        integer: Whether the entry takes whole numbers only (an index, e.g. a table edge).
    """

    low: float
    high: float
    integer: bool = False


ThetaSpace = dict[str, ThetaRange]
"""A skill's declared parameter space: the range of every entry of theta, by name."""
Target = WorldState | CompiledCondition
"""What a connector must reach: a state (matched on objects and grasp) or a condition."""


class SkillParams(BaseModel):
    """Base of every skill's ``Params`` model (the library's ``params:`` block)."""

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


ParamsT = TypeVar("ParamsT", bound=SkillParams)
"""A skill type's ``Params`` model, so that ``self.p`` is typed as it."""


@dataclass(frozen=True)
class SkillCrash:
    """What a skill call raised instead of returning a result: a bug or a configuration
    mistake, never an outcome of the physics.

    Attributes:
        error_type: The exception's class name, e.g. ``KeyError``.
        message: The exception's message.
        where: ``file:line`` of the innermost frame that raised it.
        traceback: The whole formatted traceback.
        mistake: Whether it is a ``MosaicError`` (a configuration mistake the user can
            fix); anything else is a bug.
    """

    error_type: str
    message: str
    where: str
    traceback: str
    mistake: bool = False

    @property
    def signature(self) -> tuple[str, str]:
        """What makes two crashes "the same": the exception type and where it was raised
        (the message may carry numbers that change from call to call)."""
        return self.error_type, self.where


@dataclass
class SkillResult:
    """The outcome of one skill call, successful or not.

    Attributes:
        skill: Name of the skill in the library.
        ok: Whether the simulated outcome is what the skill promised.
        reason: Why not, when not ok.
        message: Detail with the numbers behind the reason.
        start: The world the trajectory starts from.
        end: The simulated world at the end (None when nothing was simulated).
        trajectory: The commanded robot trajectory (None when planning failed).
        states: Simulated world states along the trajectory.
        times: Their times, seconds from the trajectory start.
        cost: Duration of the trajectory in seconds plus the skill's own penalty terms.
        theta: The parameters used.
        solve_time_s: Wall time spent in IK and trajectory optimisation.
        sim_time_s: Wall time spent simulating.
        simulated_s: Simulated seconds.
        crash: What the call raised, when ``reason`` is ``internal``.
    """

    skill: str
    ok: bool
    reason: Reason | None
    message: str
    start: WorldState
    end: WorldState | None = None
    trajectory: JointTrajectory | None = None
    states: list[WorldState] = field(default_factory=list)
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    cost: float = float("inf")
    theta: Theta = field(default_factory=dict)
    solve_time_s: float = 0.0
    sim_time_s: float = 0.0
    simulated_s: float = 0.0
    crash: SkillCrash | None = None

    @classmethod
    def failure(cls, skill: str, reason: Reason, message: str, start: WorldState,
                theta: Theta | None = None, solve_time_s: float = 0.0,
                rollout: Rollout | None = None,
                trajectory: JointTrajectory | None = None) -> SkillResult:
        """A failed result, keeping what was simulated for diagnosis."""
        result = cls(skill, False, reason, message, start, theta=dict(theta or {}),
                     solve_time_s=solve_time_s, trajectory=trajectory)
        if rollout is not None:
            result.states, result.times = rollout.states, rollout.times
            result.end = rollout.end
            result.sim_time_s, result.simulated_s = rollout.wall_time_s, rollout.sim_time_s
        return result

    @classmethod
    def rollout_failed(cls, skill: str, start: WorldState, theta: Theta, solve_time_s: float,
                       rollout: Rollout, trajectory: JointTrajectory | None) -> SkillResult:
        """A failed result carrying a failed rollout's reason and message (``rollout.ok`` is
        False, so it has a reason)."""
        assert rollout.reason is not None
        return cls.failure(skill, rollout.reason, rollout.message, start, theta, solve_time_s,
                           rollout, trajectory)

    @classmethod
    def success(cls, skill: str, start: WorldState, trajectory: JointTrajectory,
                rollout: Rollout, theta: Theta, solve_time_s: float,
                penalty: float = 0.0) -> SkillResult:
        """A successful result from its rollout."""
        return cls(skill, True, None, "", start, rollout.end, trajectory, rollout.states,
                   rollout.times, trajectory.duration + penalty, dict(theta), solve_time_s,
                   rollout.wall_time_s, rollout.sim_time_s)


@dataclass
class SkillContext:
    """The services a skill is built with: nothing global.

    Attributes:
        scene: The compiled scene.
        sim: The rollout service on that scene.
        motion: IK and trajectory optimisation on that scene.
    """

    scene: CompiledScene
    sim: Simulation
    motion: MotionPlanner

    @classmethod
    def for_scene(cls, loaded: LoadedTask, scene: CompiledScene) -> SkillContext:
        """The services on a compiled scene of a task: a simulation and a motion planner."""
        from mosaic_spec.motion.planner import MotionPlanner
        from mosaic_spec.sim.rollout import Simulation

        return cls(scene, Simulation(scene), MotionPlanner(loaded, scene.geometry))

    @classmethod
    def for_task(cls, loaded: LoadedTask) -> SkillContext:
        """Compile a task's scene and build the services on it (demonstrations, tests)."""
        from mosaic_spec.scene.compiler import compile_scene

        return cls.for_scene(loaded, compile_scene(loaded))


class Skill(abc.ABC, Generic[ParamsT]):
    """What generators and connectors share: a name, roles, parameters and a context.

    Subclass with the type of the ``Params`` model, ``class MySkill(Connector[MyParams])``,
    and ``self.p`` is typed as it.
    """

    Params: ClassVar[type[SkillParams]] = SkillParams
    """The model of the library's ``params:`` block for this type."""
    supported_roles: ClassVar[tuple[Role, ...]] = ()

    def __init__(self, name: str, context: SkillContext, params: ParamsT,
                 roles: tuple[Role, ...]) -> None:
        self.name = name
        self.context = context
        self.params = params
        self.roles = roles

    @property
    def p(self) -> ParamsT:
        """The parameters, typed as this skill type's ``Params`` model."""
        return self.params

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

    supported_roles: ClassVar[tuple[Role, ...]] = ("generator",)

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

    supported_roles: ClassVar[tuple[Role, ...]] = ("connector",)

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
