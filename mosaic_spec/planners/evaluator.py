"""Running skill calls: one executor interface, in-process or in a pool of worker processes.

Planners decide *what* to try as :class:`SkillCall` values; an
:class:`Evaluator` runs them on an :class:`Executor` and keeps the
statistics. Each worker process compiles its scene once (``open_world`` is
cached per process). A call that raises inside a worker comes back as a
``Reason.INTERNAL`` result with the traceback, so one bug cannot end a solve.
"""

from __future__ import annotations

import abc
import itertools
import multiprocessing
import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Literal, TypeVar

import numpy as np

from mosaic_spec.planners.problem import TaskRef, open_world
from mosaic_spec.reasons import Reason
from mosaic_spec.skills.base import SkillResult, Theta
from mosaic_spec.state import WorldState

__all__ = [
    "Evaluator",
    "Executor",
    "InlineExecutor",
    "ProcessExecutor",
    "SkillCall",
    "SkillStats",
    "Stats",
    "run_call",
]

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class SkillCall:
    """One skill invocation, as data.

    Attributes:
        skill: Name of the skill in the library.
        role: "generator" or "connector".
        start: The state to start from (None: a generator chooses).
        target: A connector's target state; None means the task's goal.
        theta: The parameters.
        seed: Seed of the call's own random generator.
    """

    skill: str
    role: Literal["generator", "connector"]
    start: WorldState | None
    target: WorldState | None
    theta: Theta
    seed: int


def run_call(ref: TaskRef, call: SkillCall) -> SkillResult:
    """Run one call in this process's world of the task; never raises."""
    world = open_world(ref)
    rng = np.random.default_rng(call.seed)
    start = call.start if call.start is not None else world.start
    try:
        skill = world.skills[call.skill]
        if call.role == "generator":
            result: SkillResult = skill.generate(call.start, call.theta, rng)
            return result
        target = world.goal if call.target is None else call.target
        connected: SkillResult = skill.connect(start, target, call.theta, rng)
        return connected
    except Exception:  # the sweep must survive a skill bug; the tests expect none
        return SkillResult.failure(call.skill, Reason.INTERNAL, traceback.format_exc(), start,
                                   call.theta)


class Executor(abc.ABC):
    """Runs a function over items, possibly in parallel, returning results in item order."""

    workers: int = 1

    @abc.abstractmethod
    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """``[fn(item) for item in items]``, in that order."""

    def as_completed(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[tuple[int, R]]:
        """``(index, fn(item))`` pairs as each finishes, so that a caller can save results
        one by one (a sweep that is interrupted keeps what finished). The default runs
        :meth:`map` item by item, in order."""
        for index, item in enumerate(items):
            yield index, self.map(fn, [item])[0]

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release workers."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class InlineExecutor(Executor):
    """Runs everything in this process, one item at a time."""

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """Sequential map."""
        return [fn(item) for item in items]


def _warm(ref: TaskRef) -> bool:
    open_world(ref)
    return True


class ProcessExecutor(Executor):
    """A pool of worker processes (spawned, since Drake is not fork-safe with threads).

    Args:
        workers: Number of processes.
        warm: Tasks to compile in every worker when it starts.
        initializer: Called in every worker process when it starts (a picklable
            module-level function), e.g. to install a signal handler.
    """

    def __init__(self, workers: int, warm: Iterable[TaskRef] = (),
                 initializer: Callable[[], None] | None = None) -> None:
        self.workers = workers
        context = multiprocessing.get_context("spawn")
        self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                         initializer=initializer)
        refs = list(warm)
        if refs:
            # One warm-up per worker, so that no solve pays for compiling.
            list(self._pool.map(_warm, [r for r in refs for _ in range(workers)]))

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """Parallel map; results come back in item order."""
        return list(self._pool.map(fn, items))

    def as_completed(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[tuple[int, R]]:
        """``(index, result)`` in order of completion, with at most ``workers`` items
        submitted at a time: the pool queues submitted items where they can no longer be
        cancelled, so a caller that stops (an interrupt) would otherwise wait for them."""
        running: dict[Future[R], int] = {}
        pending = iter(enumerate(items))
        try:
            for index, item in itertools.islice(pending, self.workers):
                running[self._pool.submit(fn, item)] = index
            while running:
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    index = running.pop(future)
                    for next_index, item in itertools.islice(pending, 1):
                        running[self._pool.submit(fn, item)] = next_index
                    yield index, future.result()
        finally:
            for future in running:
                future.cancel()

    def close(self) -> None:
        """Shut the pool down."""
        self._pool.shutdown(wait=True, cancel_futures=True)


@dataclass
class SkillStats:
    """Per-skill counters."""

    calls: int = 0
    successes: int = 0
    reasons: Counter[str] = field(default_factory=Counter)
    solve_time_s: float = 0.0
    sim_time_s: float = 0.0
    simulated_s: float = 0.0

    @property
    def success_rate(self) -> float:
        """Successes per call (0 before the first call)."""
        return self.successes / self.calls if self.calls else 0.0

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {"calls": self.calls, "successes": self.successes,
                "failure_reasons": dict(self.reasons),
                "solve_time_s": round(self.solve_time_s, 3),
                "sim_time_s": round(self.sim_time_s, 3),
                "simulated_s": round(self.simulated_s, 3)}


@dataclass
class Stats:
    """What a solve spent, per skill, and the wall time split."""

    per_skill: dict[str, SkillStats] = field(default_factory=dict)
    wall_time_s: float = 0.0
    evaluation_wall_s: float = 0.0
    verifications: int = 0
    verification_failures: list[str] = field(default_factory=list)

    @property
    def evaluations(self) -> int:
        """Skill calls made."""
        return sum(s.calls for s in self.per_skill.values())

    @property
    def search_time_s(self) -> float:
        """Wall time outside skill evaluation (oracle, graph search, bookkeeping)."""
        return max(0.0, self.wall_time_s - self.evaluation_wall_s)

    def record(self, result: SkillResult) -> None:
        """Count one result."""
        stats = self.per_skill.setdefault(result.skill, SkillStats())
        stats.calls += 1
        stats.successes += int(result.ok)
        if not result.ok:
            stats.reasons[str(result.reason)] += 1
        stats.solve_time_s += result.solve_time_s
        stats.sim_time_s += result.sim_time_s
        stats.simulated_s += result.simulated_s

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict, as written into plan files."""
        solve = sum(s.solve_time_s for s in self.per_skill.values())
        sim = sum(s.sim_time_s for s in self.per_skill.values())
        return {
            "evaluations": self.evaluations,
            "per_skill": {k: v.to_json() for k, v in self.per_skill.items()},
            "wall_time_s": round(self.wall_time_s, 3),
            "time_split_s": {"skills_solve": round(solve, 3), "simulation": round(sim, 3),
                             "evaluation_wall": round(self.evaluation_wall_s, 3),
                             "search": round(self.search_time_s, 3)},
            "verifications": self.verifications,
            "verification_failures": self.verification_failures,
        }


class Evaluator:
    """Runs skill calls for a planner and counts them.

    Args:
        ref: The task.
        executor: Where calls run; in this process when omitted.
    """

    def __init__(self, ref: TaskRef, executor: Executor | None = None) -> None:
        self.ref = ref
        self.executor = executor or InlineExecutor()
        self.stats = Stats()

    @property
    def workers(self) -> int:
        """How many calls run at once."""
        return self.executor.workers

    def world(self) -> Any:
        """This process's compiled world of the task (for the goal, start and skill roles)."""
        return open_world(self.ref)

    def verify(self, steps: Sequence[Any]) -> Any:
        """Re-simulate a chain of steps end to end in a fresh simulation (``verify_steps``)."""
        from mosaic_spec.planners.base import verify_steps

        self.stats.verifications += 1
        return verify_steps(self.world(), steps)

    def evaluate(self, calls: Sequence[SkillCall]) -> list[SkillResult]:
        """Run calls (in parallel where the executor allows) and count the results."""
        t0 = time.perf_counter()
        results = self.executor.map(_CallRunner(self.ref), list(calls))
        self.stats.evaluation_wall_s += time.perf_counter() - t0
        for result in results:
            self.stats.record(result)
        return results


@dataclass(frozen=True)
class _CallRunner:
    """A picklable ``run_call`` bound to its task."""

    ref: TaskRef

    def __call__(self, call: SkillCall) -> SkillResult:
        return run_call(self.ref, call)
