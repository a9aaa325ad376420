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

    def run(self, calls: Sequence[SkillCall]) -> list[SkillResult]:
        """Evaluate calls in order, ``workers`` at a time, while the budget lasts.

        Returns:
            The results of a prefix of ``calls``: all of them, or fewer when the budget ran
            out. A caller treats calls past the prefix as never made.
        """
        results: list[SkillResult] = []
        chunk = max(1, self.evaluator.workers)
        while len(results) < len(calls) and self.spent() is None:
            size = chunk
            limit = self.budget.max_evaluations
            if limit is not None:
                size = min(size, limit - self.evaluator.stats.evaluations)
            part = calls[len(results):len(results) + size]
            results.extend(self.evaluator.evaluate(list(part)))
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
