"""The planner boundary: what a planner may see of a task, and how it asks for skill calls.

A planner decides what to try; it never runs a skill or a simulation itself.
Everything it may use is typed here:

* a :class:`Problem`: the start state, the goal condition (``holds`` and ``distance``)
  and the skills, each with its roles, a cheap ``precheck`` and its declared
  parameter space (:class:`PlannerSkill`);
* an :class:`Evaluator`: runs a batch of :class:`SkillCall` values and counts them,
  and re-simulates a chain of steps end to end (``verify``).

The concrete evaluator, which compiles the task and runs the calls on an executor,
lives in :mod:`mosaic_spec.runtime`; planner tests use a fake one. Whatever the
algorithm, a path is only reported as solved after ``verify`` has replayed it, open
loop, in a fresh simulation from the start state, and the goal holds at the end.
"""

from __future__ import annotations

import abc
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import ClassVar, Generic, Literal, Protocol, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from mosaic_spec.errors import SolveStopped, StopReport
from mosaic_spec.planners.stats import Stats
from mosaic_spec.planners.trace import TracedCall
from mosaic_spec.reasons import Reason
from mosaic_spec.results import Role, SkillId, SkillResult, Target, Theta, ThetaSpace
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState
from mosaic_spec.verification import Verification

__all__ = [
    "Budget",
    "Evaluator",
    "PlanResult",
    "PlanStep",
    "Planner",
    "PlannerOptions",
    "PlannerSkill",
    "Problem",
    "Progress",
    "ProgressCallback",
    "SkillCall",
    "SolveStopped",
    "StopReport",
    "StopToken",
    "Verification",
]


class PlannerOptions(BaseModel):
    """Base of every planner's ``Options`` (the task's ``planner.options`` block)."""

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


OptionsT = TypeVar("OptionsT", bound=PlannerOptions)


class PlannerSkill(Protocol):
    """What a planner knows of one skill of the library."""

    @property
    def name(self) -> str:
        """The skill's name in the library."""
        ...

    @property
    def roles(self) -> tuple[Role, ...]:
        """The roles the library offers it in."""
        ...

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Draw parameters from the skill's ranges."""
        ...

    def theta_space(self) -> ThetaSpace:
        """The declared range of every entry of theta."""
        ...

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """Why a call from ``start`` towards ``target`` cannot work, or None if it might."""
        ...


class Problem(Protocol):
    """A task as a planner sees it."""

    @property
    def start(self) -> WorldState:
        """The task's start state."""
        ...

    @property
    def goal(self) -> CompiledCondition:
        """The goal condition, with ``holds(state)`` and ``distance(state)``."""
        ...

    @property
    def skills(self) -> Mapping[SkillId, PlannerSkill]:
        """The library's enabled skills, by id (a skill, or one instance of it per object),
        in library order."""
        ...


@dataclass(frozen=True)
class SkillCall:
    """One skill invocation, as data.

    Attributes:
        skill: The skill called (``transport[can]``: the instance acting on ``can``).
        role: "generator" or "connector".
        start: The state to start from (None: a generator chooses).
        target: A connector's target state; None means the task's goal.
        theta: The parameters.
        seed: Seed of the call's own random generator.
    """

    skill: SkillId
    role: Literal["generator", "connector"]
    start: WorldState | None
    target: WorldState | None
    theta: Theta
    seed: int


@dataclass
class PlanStep:
    """One skill trajectory of a plan.

    Attributes:
        skill: The skill as the planner knows it (``transport[can]``).
        role: "generator" or "connector".
        result: The call's result: its trajectory, start and end.
        target: A connector's target world state; None when it was aimed at the goal (or
            for a generator). A shortcut re-aims a re-run connector from it.
    """

    skill: SkillId
    role: str
    result: SkillResult
    target: WorldState | None = None


class Evaluator(Protocol):
    """Runs skill calls for a planner and counts them.

    ``evaluate``, ``next_result`` and the problem's skills may raise
    :class:`~mosaic_spec.errors.SolveStopped` (a skill raised); every planner ends its search
    then, and returns what it found with the stop's report.
    """

    @property
    def workers(self) -> int:
        """How many calls run at once; planners propose that many at a time."""
        ...

    @property
    def stats(self) -> Stats:
        """What the calls so far have spent."""
        ...

    def evaluate(self, calls: Sequence[SkillCall]) -> list[SkillResult]:
        """Run a known list of calls (in parallel where possible) and count the results,
        in call order."""
        ...

    @property
    def in_flight(self) -> int:
        """Calls submitted whose results have not been taken yet."""
        ...

    def submit(self, call: SkillCall) -> None:
        """Start one call; at most ``workers`` are in flight at once."""
        ...

    def next_result(self, deadline: float | None = None
                    ) -> tuple[SkillCall, SkillResult] | None:
        """The oldest call in flight with its result, counted; None if it is not done by
        ``deadline`` (``time.perf_counter`` seconds)."""
        ...

    def abandon(self) -> None:
        """Give up every call in flight."""
        ...

    def verify(self, steps: Sequence[PlanStep]) -> Verification:
        """Re-simulate a chain of steps end to end in a fresh simulation from the start."""
        ...


class StopToken:
    """Asks a running solve to stop: set from anywhere (a signal handler, another thread, a
    test's fake after its N-th call), seen by the solve's clock between skill calls, so the
    planner returns what it has (``interrupted``).

    It is the one way to interrupt a solve; planners do not catch ``KeyboardInterrupt``.
    Ctrl-C sets it (``mosaic_spec.solve`` installs the handler): raised inside a Drake
    simulation, an interrupt came back as a diverged rollout, and the solve went on."""

    def __init__(self) -> None:
        self._event = threading.Event()

    def stop(self) -> None:
        """Ask the solve to stop after the skill calls in flight."""
        self._event.set()

    def clear(self) -> None:
        """Make the token usable for another solve."""
        self._event.clear()

    @property
    def stopped(self) -> bool:
        """Whether a stop was asked for."""
        return self._event.is_set()


@dataclass(frozen=True)
class Budget:
    """How long a solve may run.

    Attributes:
        time_limit_s: Wall-time limit, seconds.
        max_evaluations: Stop after this many skill calls, if set.
        stop: A token that ends the solve early when set (Ctrl-C), if any.
    """

    time_limit_s: float
    max_evaluations: int | None = None
    stop: StopToken | None = None

    def started(self) -> float:
        """The deadline for a solve starting now (``time.perf_counter`` seconds)."""
        return time.perf_counter() + self.time_limit_s


@dataclass
class Progress:
    """A snapshot for live displays."""

    elapsed_s: float
    nodes: int
    edges: int
    evaluations: int
    success_rates: dict[str, float]
    best_path: list[str] | None
    parts_met: tuple[int, int] | None = None
    """Of a goal's parts, how many hold where the search has got furthest (a node the start
    reaches), and how many there are; None where the planner does not say."""


class GraphSummary(Protocol):
    """A planner's search structure, as much of it as plan files and drawings need."""

    def to_json(self) -> dict[str, object]:
        """A JSON summary."""
        ...


@dataclass
class PlanResult:
    """The outcome of a solve: a verified plan, or why there is none, with statistics."""

    solved: bool
    steps: list[PlanStep]
    stats: Stats
    message: str
    verification: Verification | None = None
    graph: GraphSummary | None = None
    interrupted: bool = False
    error: StopReport | None = None
    """Why a skill stopped the solve (:class:`~mosaic_spec.errors.SolveStopped`), if one
    did."""
    trace: list[TracedCall] = field(default_factory=list)
    """Every skill call whose result the planner used, in order (see
    :mod:`~mosaic_spec.planners.trace`)."""
    shortened: list[dict[str, object]] = field(default_factory=list)
    """What the shortcut after the search removed or merged
    (:class:`~mosaic_spec.planners.shortcut.Shortening` as JSON), in order."""
    steps_found: int | None = None
    """How many steps the plan had when the search found it, before the shortcut."""
    shortcut_calls: int = 0
    """Skill calls the shortcut made (counted in ``stats`` too; not in ``trace``)."""

    @property
    def cost(self) -> float:
        """Sum of the steps' costs (inf when unsolved)."""
        return sum(s.result.cost for s in self.steps) if self.solved else float("inf")


ProgressCallback = Callable[[Progress], None]


class Planner(abc.ABC, Generic[OptionsT]):
    """A planning algorithm over a skill library.

    Subclasses set ``Options`` and implement :meth:`solve`. They are built from
    their options and nothing global.
    """

    Options: ClassVar[type[PlannerOptions]] = PlannerOptions

    def __init__(self, options: OptionsT) -> None:
        self.options: OptionsT = options

    @abc.abstractmethod
    def solve(self, problem: Problem, evaluator: Evaluator, budget: Budget,
              rng: np.random.Generator,
              progress: ProgressCallback | None = None) -> PlanResult:
        """Search until a verified path exists or the budget is spent.

        Args:
            problem: The start, the goal and the skills.
            evaluator: Runs the calls the planner proposes, and the final replay.
            budget: Wall time and evaluations.
            rng: The only source of randomness.
            progress: Called with a snapshot as the search goes.

        An interrupt is the budget's stop token: the search ends between skill calls and
        returns the partial result with ``interrupted=True``. A skill that raises
        (:class:`~mosaic_spec.errors.SolveStopped`) ends it too, with ``error`` set.
        """
