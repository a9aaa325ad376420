"""The planner interface every algorithm implements, and the shared final verification.

A planner decides what to try; the :class:`~mosaic_spec.planners.evaluator.Evaluator`
runs the tries. Whatever the algorithm, a path is only reported as solved
after :func:`verify_steps` re-simulates it end to end, open loop, in a fresh
simulation from the start state, and the goal holds at the end.
"""

from __future__ import annotations

import abc
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from mosaic_spec.planners.evaluator import Evaluator, Stats
from mosaic_spec.skills.base import SkillResult
from mosaic_spec.state import WorldState, state_distance

__all__ = [
    "Budget",
    "PlanResult",
    "PlanStep",
    "Planner",
    "PlannerOptions",
    "Progress",
    "Verification",
    "verify_steps",
]


class PlannerOptions(BaseModel):
    """Base of every planner's ``Options`` (the task's ``planner.options`` block)."""

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


@dataclass(frozen=True)
class Budget:
    """How long a solve may run.

    Attributes:
        time_limit_s: Wall-time limit, seconds.
        max_evaluations: Stop after this many skill calls, if set.
    """

    time_limit_s: float
    max_evaluations: int | None = None

    def started(self) -> float:
        """The deadline for a solve starting now (``time.perf_counter`` seconds)."""
        return time.perf_counter() + self.time_limit_s


@dataclass
class PlanStep:
    """One skill trajectory of a plan."""

    skill: str
    role: str
    result: SkillResult


@dataclass
class Verification:
    """The end-to-end re-simulation of a path."""

    ok: bool
    message: str
    end: WorldState | None
    goal_distance: float
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    states: list[WorldState] = field(default_factory=list)
    weak_link: int | None = None


@dataclass
class Progress:
    """A snapshot for live displays."""

    elapsed_s: float
    nodes: int
    edges: int
    evaluations: int
    success_rates: dict[str, float]
    best_path: list[str] | None


@dataclass
class PlanResult:
    """The outcome of a solve: a verified plan, or why there is none, with statistics."""

    solved: bool
    steps: list[PlanStep]
    stats: Stats
    message: str
    verification: Verification | None = None
    graph: Any = None
    interrupted: bool = False

    @property
    def cost(self) -> float:
        """Sum of the steps' costs (inf when unsolved)."""
        return sum(s.result.cost for s in self.steps) if self.solved else float("inf")


ProgressCallback = Callable[[Progress], None]


class Planner(abc.ABC):
    """A planning algorithm over a skill library.

    Subclasses set ``Options`` and implement :meth:`solve`. They are built from
    their options and nothing global.
    """

    Options: ClassVar[type[PlannerOptions]] = PlannerOptions

    def __init__(self, options: PlannerOptions, oracle: Any = None) -> None:
        self.options = options
        self.oracle_config = oracle

    @abc.abstractmethod
    def solve(self, evaluator: Evaluator, budget: Budget, rng: np.random.Generator,
              progress: ProgressCallback | None = None) -> PlanResult:
        """Search until a verified path exists or the budget is spent.

        Raises:
            KeyboardInterrupt: Never; an interrupt ends the search and returns the partial
                result with ``interrupted=True``.
        """


def verify_steps(world: Any, steps: Sequence[PlanStep], *,
                 tolerance: float = 0.05) -> Verification:
    """Re-simulate a chain of skill results from the start state, open loop, in a fresh
    simulation of the task, and test the goal on the outcome.

    Args:
        world: The task's compiled world (``SkillWorld``); a fresh ``Simulation`` is built.
        steps: The chain, first to last.
        tolerance: If the goal fails, the first step whose simulated end differs from its
            expected end by more than this (``state_distance``) is named the weak link.
    """
    from mosaic_spec.sim.replay import replay_chain
    from mosaic_spec.sim.rollout import Simulation

    parts = [s.result.trajectory for s in steps if s.result.trajectory is not None]
    if not parts:
        holds = world.goal.holds(world.start)
        return Verification(holds, "" if holds else "empty plan", world.start,
                            world.goal.distance(world.start))
    sim = Simulation(world.scene)
    rollout = replay_chain(sim, world.start, parts)
    end = rollout.end
    distance = world.goal.distance(end)
    ok = rollout.ok and world.goal.holds(end)
    message = "" if ok else (rollout.message or f"the goal does not hold after the replay "
                                                  f"(distance {distance:.3f})")
    weak = None
    if not ok:
        weak = _weak_link(rollout.times, rollout.states, steps, parts, tolerance)
    return Verification(ok, message, end, distance, rollout.times, rollout.states, weak)


def _weak_link(times: np.ndarray, states: list[WorldState], steps: Sequence[PlanStep],
               parts: Sequence[Any], tolerance: float) -> int:
    """The first step whose replayed end is farther than ``tolerance`` from its expected end."""
    boundary = 0.0
    for i, (step, part) in enumerate(zip(steps, parts, strict=False)):
        boundary += part.duration
        expected = step.result.end
        k = int(np.searchsorted(times, boundary))
        if expected is None or k >= len(states):
            return i
        if state_distance(states[k], expected) > tolerance:
            return i
    return len(steps) - 1
