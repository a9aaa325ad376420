"""The concrete evaluator: skill calls of a compiled task, run on an executor and counted.

Planners decide *what* to try as :class:`~mosaic_spec.planners.base.SkillCall`
values; a :class:`TaskEvaluator` runs them through :func:`run_call` on an
:class:`~mosaic_spec.runtime.executors.Executor` and keeps the statistics. A call
that raises inside a worker comes back as a ``Reason.INTERNAL`` result with the
traceback, so that one bug cannot end a sweep. What a planner calls on a skill
directly (``sample_theta``, ``precheck``, ``theta_space``) goes through
:class:`GuardedProblem`: an exception there stops the solve the same way,
naming the skill, instead of escaping the planner as a raw traceback.
"""

from __future__ import annotations

import logging
import time
from collections import Counter, deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from mosaic_spec.errors import SolveStopped, StopReport
from mosaic_spec.planners.base import PlannerSkill, PlanStep, SkillCall
from mosaic_spec.planners.stats import Stats
from mosaic_spec.reasons import Reason
from mosaic_spec.results import (
    Role,
    SkillCrash,
    SkillId,
    SkillResult,
    Target,
    Theta,
    ThetaSpace,
)
from mosaic_spec.runtime.executors import Executor, InlineExecutor, Pending
from mosaic_spec.runtime.task import CompiledTask, TaskRef, open_task
from mosaic_spec.sdk import Connector, Generator
from mosaic_spec.spec._ranges import theta_problem
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.spec.skill_refs import skill_key_path
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory
from mosaic_spec.verification import Verification

__all__ = ["GuardedProblem", "TaskEvaluator", "run_call", "verify_chain_of", "verify_steps"]

_log = logging.getLogger(__name__)
R = TypeVar("R")


def run_call(ref: TaskRef, call: SkillCall) -> SkillResult:
    """Run one call in this process's compiled task; never raises."""
    task = open_task(ref)
    rng = np.random.default_rng(call.seed)
    start = call.start if call.start is not None else task.start
    try:
        skill = task.skills[call.skill]
        if call.role == "generator" and isinstance(skill, Generator):
            return skill.generate(call.start, call.theta, rng)
        if call.role == "connector" and isinstance(skill, Connector):
            target = task.goal if call.target is None else call.target
            return skill.connect(start, target, call.theta, rng)
        return SkillResult.failure(str(call.skill), Reason.INTERNAL,
                                   f"skill '{call.skill}' has no {call.role} role", start,
                                   call.theta)
    except Exception as exc:  # a bug must come back as data, so that its solve can report it
        result = SkillResult.failure(str(call.skill), Reason.INTERNAL,
                                     f"{type(exc).__name__}: {exc}", start, call.theta)
        result.crash = SkillCrash.of(exc)
        return result


def verify_chain_of(task: CompiledTask,
                    chain: Sequence[tuple[JointTrajectory | None, WorldState | None]]
                    ) -> Verification:
    """Replay plain (trajectory, expected end) legs open loop in a fresh simulation of the
    task and judge them against its goal (a plan file's legs, or a planner's steps;
    :func:`~mosaic_spec.sim.verify.verify_chain`)."""
    from mosaic_spec.sim.rollout import Simulation
    from mosaic_spec.sim.verify import verify_chain

    return verify_chain(Simulation(task.scene), task.start, task.goal, list(chain))


def verify_steps(task: CompiledTask, steps: Sequence[PlanStep]) -> Verification:
    """Replay a planner's chain of steps: their trajectories and ends."""
    return verify_chain_of(task, [(s.result.trajectory, s.result.end) for s in steps])


class TaskEvaluator:
    """Runs skill calls of one task for a planner and counts them.

    A skill that raises is a bug report, not a failed exploration: a ``MosaicError``
    (a configuration mistake) stops the solve at once, and any other exception stops it
    when it repeats ``max_same_crash`` times (same type, raised at the same place). A
    search cannot get around either, and going on would spend the whole budget on calls
    that fail the same way.

    Args:
        ref: The task.
        executor: Where calls run; in this process when omitted.
        max_same_crash: Repeats of one crash that stop the solve.
    """

    def __init__(self, ref: TaskRef, executor: Executor | None = None,
                 max_same_crash: int = 3) -> None:
        self.ref = ref
        self.executor = executor or InlineExecutor()
        self.stats = Stats()
        self.max_same_crash = max_same_crash
        self.crashes: Counter[tuple[str, str, str]] = Counter()
        """Crashes so far, by (skill, exception type, where raised)."""
        self._window: deque[tuple[SkillCall, Pending[SkillResult]]] = deque()

    @property
    def workers(self) -> int:
        """How many calls run at once."""
        return self.executor.workers

    def task(self) -> CompiledTask:
        """This process's compiled task (the planner's problem)."""
        return open_task(self.ref)

    def verify(self, steps: Sequence[PlanStep]) -> Verification:
        """Re-simulate a chain of steps end to end in a fresh simulation."""
        self.stats.verifications += 1
        return verify_steps(self.task(), steps)

    def evaluate(self, calls: Sequence[SkillCall]) -> list[SkillResult]:
        """Run a known list of calls, a new one starting as soon as any worker is free, and
        count the results (in call order)."""
        t0 = time.perf_counter()
        results: list[SkillResult | None] = [None] * len(calls)
        for index, result in self.executor.as_completed(_CallRunner(self.ref), list(calls)):
            results[index] = result
        self.stats.evaluation_wall_s += time.perf_counter() - t0
        ran = [(call, r) for call, r in zip(calls, results, strict=True) if r is not None]
        self._count([call for call, _ in ran], [r for _, r in ran])
        return [r for _, r in ran]

    # -- the sliding window -----------------------------------------------------------------

    @property
    def in_flight(self) -> int:
        """Calls submitted whose results have not been taken yet."""
        return len(self._window)

    def submit(self, call: SkillCall) -> None:
        """Start a call; at most ``workers`` may be in flight.

        Raises:
            ValueError: If ``workers`` calls are in flight already (a planner bug).
        """
        if len(self._window) >= self.workers:
            raise ValueError(f"{self.workers} calls are in flight already")
        self._window.append((call, self.executor.start(_CallRunner(self.ref), call)))

    def next_result(self, deadline: float | None = None
                    ) -> tuple[SkillCall, SkillResult] | None:
        """The oldest call in flight and its result, counted; None if it is not done by
        ``deadline`` (``time.perf_counter`` seconds). Taking results oldest first is what
        makes a solve with N workers fold them in proposal order, whatever the timing."""
        call, pending = self._window[0]
        t0 = time.perf_counter()
        timeout = None if deadline is None else max(0.0, deadline - t0)
        try:
            result = pending.result(timeout)
        except TimeoutError:
            return None
        finally:
            self.stats.evaluation_wall_s += time.perf_counter() - t0
        self._window.popleft()
        self._count([call], [result])
        return call, result

    def abandon(self) -> None:
        """Give up every call in flight (the solve is over); running ones are stopped."""
        running = any(not pending.done() for _, pending in self._window)
        for _, pending in self._window:
            pending.abandon()
        self._window.clear()
        if running:
            self.executor.stop_running()

    def _count(self, calls: Sequence[SkillCall], results: Sequence[SkillResult]) -> None:
        """Count results, each of the call at its position (the calls run in order)."""
        for result in results:
            self.stats.record(result)
        for call, result in zip(calls, results, strict=True):
            if result.crash is not None:
                self._check_crash(call.skill, result.crash)

    def _check_crash(self, skill: SkillId, crash: SkillCrash) -> None:
        """Log a skill's crash the first time; stop the solve when it must not go on."""
        key = (str(skill), *crash.signature)
        self.crashes[key] += 1
        count = self.crashes[key]
        if count == 1:
            _log_crash(str(skill), crash, "a call")
        if not crash.mistake and count < self.max_same_crash:
            return
        params = self.task().loaded.task.library().skills[skill.skill].params
        raise _stopped(str(skill), crash, params, count)


def _log_crash(skill: str, crash: SkillCrash, during: str) -> None:
    """One warning line; the traceback only at debug level (it is in the plan file), so that
    none reaches the terminal of a user who did not ask for it."""
    _log.warning("skill '%s' raised %s in %s at %s", skill, crash.error_type, during,
                 crash.where)
    _log.debug("skill '%s' raised:\n%s", skill, crash.traceback)


def _stopped(skill: str, crash: SkillCrash, params: Mapping[str, Any], count: int,
             during: str = "") -> SolveStopped:
    """The stop of a solve by a skill that raised, naming the skill, its params and where."""
    what = ("is misconfigured" if crash.mistake else
            f"raised in {during}" if during else f"raised the same exception {count} times")
    message = (f"skill '{skill}' {what}: {crash.error_type}: {crash.message} (at "
               f"{crash.where}; params {dict(params)})")
    return SolveStopped(message, StopReport(skill, dict(params),
                                            f"{crash.error_type}: {crash.message}",
                                            crash.where, count, crash.traceback))


class _GuardedSkill:
    """A skill as a planner sees it, whose direct calls stop the solve when they raise."""

    def __init__(self, skill: PlannerSkill, params: Mapping[str, Any], where: str = "") -> None:
        self._skill = skill
        self._params = params
        self._where = where  # the skill's place in its library, file:line:col

    @property
    def name(self) -> str:
        return self._skill.name

    @property
    def roles(self) -> tuple[Role, ...]:
        return self._skill.roles

    def _guarded(self, during: str, call: Callable[[], R]) -> R:
        try:
            return call()
        except SolveStopped:  # a skill it called stopped the solve already
            raise
        except Exception as exc:  # a bug in a skill: the solve stops and says whose
            crash = SkillCrash.of(exc)
            _log_crash(self.name, crash, during)
            raise _stopped(self.name, crash, self._params, 1, during) from exc

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        theta = self._guarded("sample_theta", lambda: self._skill.sample_theta(rng))
        problem = theta_problem(theta, self.theta_space())
        if problem is not None:  # a planner searching the declared space would miss it
            where = f"{self._where}: " if self._where else ""
            message = (f"{where}skill '{self.name}' drew a theta outside its declared "
                       f"theta_space: {problem}; make sample_theta draw inside theta_space")
            raise SolveStopped(message, StopReport(self.name, dict(self._params), message,
                                                   self._where))
        return theta

    def theta_space(self) -> ThetaSpace:
        return self._guarded("theta_space", self._skill.theta_space)

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        return self._guarded("precheck", lambda: self._skill.precheck(start, target))


@dataclass(frozen=True)
class GuardedProblem:
    """A compiled task as a planner's ``Problem``, its skills behind :class:`_GuardedSkill`.

    Attributes:
        start: The task's start state.
        goal: The compiled goal.
        skills: The skills, by name; what they raise stops the solve, naming them.
    """

    start: WorldState
    goal: CompiledCondition
    skills: Mapping[SkillId, PlannerSkill]

    @classmethod
    def of(cls, task: CompiledTask) -> GuardedProblem:
        """The problem of a compiled task."""
        library = task.loaded.task.library().skills
        return cls(task.start, task.goal,
                   {key: _GuardedSkill(skill, library[key.skill].params,
                                       str(task.loaded.locate(skill_key_path(key.skill)) or ""))
                    for key, skill in task.skills.items()})


@dataclass(frozen=True)
class _CallRunner:
    """A picklable ``run_call`` bound to its task."""

    ref: TaskRef

    def __call__(self, call: SkillCall) -> SkillResult:
        return run_call(self.ref, call)
