"""The one budget clock every planner runs under, and the result it stamps at the end.

:class:`Clock` holds a solve's deadline and evaluation budget. It says why the
budget is spent, and it runs skill calls in chunks of ``evaluator.workers``,
stopping between chunks, so that no planner overshoots its limit by more than one
chunk of calls. :func:`finish` stamps the wall time and builds the
:class:`~mosaic_spec.planners.base.PlanResult`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from mosaic_spec.planners.base import (
    Budget,
    Evaluator,
    GraphSummary,
    PlanResult,
    PlanStep,
    SkillCall,
    SolveStopped,
)
from mosaic_spec.skills.base import SkillResult
from mosaic_spec.verification import Verification

__all__ = ["Clock", "finish", "finish_stopped"]


class Clock:
    """A solve's deadline and evaluation budget, and chunked evaluation under them.

    Args:
        evaluator: Where calls run (its statistics count the evaluations).
        budget: The solve's budget; the clock starts when it is built.
    """

    def __init__(self, evaluator: Evaluator, budget: Budget) -> None:
        self.evaluator = evaluator
        self.budget = budget
        self.t_start = time.perf_counter()
        self.deadline = self.t_start + budget.time_limit_s

    def elapsed(self) -> float:
        """Seconds since the clock started."""
        return time.perf_counter() - self.t_start

    def spent(self) -> str | None:
        """Why the budget is spent ("time limit reached", ...), or None if it is not."""
        if time.perf_counter() > self.deadline:
            return "time limit reached"
        limit = self.budget.max_evaluations
        if limit is not None and self.evaluator.stats.evaluations >= limit:
            return "evaluation budget spent"
        return None

    def can_submit(self) -> bool:
        """Whether one more call may start: a worker is free, the deadline has not passed,
        and the calls made and in flight leave room in the evaluation budget."""
        evaluator = self.evaluator
        limit = self.budget.max_evaluations
        room = limit is None or evaluator.stats.evaluations + evaluator.in_flight < limit
        return (evaluator.in_flight < max(1, evaluator.workers) and room
                and time.perf_counter() <= self.deadline)

    def next_result(self) -> tuple[SkillCall, SkillResult] | None:
        """The oldest call in flight and its result; None when the deadline passes first,
        and then every call in flight is abandoned, so that the solve ends on time."""
        got = self.evaluator.next_result(self.deadline)
        if got is None:
            self.evaluator.abandon()
        return got

    def run(self, calls: Sequence[SkillCall]) -> list[SkillResult]:
        """Evaluate calls in order, ``workers`` in flight, while the budget lasts.

        Returns:
            The results of a prefix of ``calls``: all of them, or fewer when the budget ran
            out. A caller treats calls past the prefix as never made.
        """
        results: list[SkillResult] = []
        queue = list(calls)
        while queue or self.evaluator.in_flight:
            while queue and self.can_submit():
                self.evaluator.submit(queue.pop(0))
            if not self.evaluator.in_flight:
                break
            got = self.next_result()
            if got is None:
                break
            results.append(got[1])
        return results


def finish(evaluator: Evaluator, clock: Clock, *, solved: bool, message: str,
           steps: list[PlanStep] | None = None, verification: Verification | None = None,
           graph: GraphSummary | None = None, interrupted: bool = False) -> PlanResult:
    """Stamp the solve's wall time into the evaluator's statistics and build the result."""
    evaluator.stats.wall_time_s = time.perf_counter() - clock.t_start
    return PlanResult(solved, list(steps or []) if solved else [], evaluator.stats, message,
                      verification, graph, interrupted)


def finish_stopped(evaluator: Evaluator, clock: Clock, stop: KeyboardInterrupt | SolveStopped,
                   graph: GraphSummary | None = None) -> PlanResult:
    """The partial result of a solve that an interrupt or a :class:`SolveStopped` ended."""
    if isinstance(stop, SolveStopped):
        result = finish(evaluator, clock, solved=False, message=stop.message, graph=graph)
        result.error = stop.details
        return result
    return finish(evaluator, clock, solved=False, message="interrupted", graph=graph,
                  interrupted=True)
