"""The one budget clock every planner runs under, and the result it stamps at the end.

:class:`Clock` holds a solve's deadline and evaluation budget. It says why the
budget is spent, and it runs skill calls in chunks of ``evaluator.workers``, stopping
at the deadline: the calls running then are stopped or abandoned. Every result it
hands over is recorded in its :class:`~mosaic_spec.planners.trace.CallTrace`.
:func:`finish` stamps the wall time, marks the plan's calls in the trace and builds the
:class:`~mosaic_spec.planners.base.PlanResult`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from mosaic_spec.errors import SolveStopped
from mosaic_spec.planners.base import (
    Budget,
    Evaluator,
    GraphSummary,
    PlanResult,
    PlanStep,
    SkillCall,
)
from mosaic_spec.planners.trace import CallPurpose, CallTrace
from mosaic_spec.results import SkillResult
from mosaic_spec.state import WorldState
from mosaic_spec.verification import Verification

__all__ = ["Clock", "finish", "finish_stopped"]


class Clock:
    """A solve's deadline and evaluation budget, and chunked evaluation under them.

    Args:
        evaluator: Where calls run (its statistics count the evaluations).
        budget: The solve's budget; the clock starts when it is built.
        origin: The task's start state, for the trace (see :class:`CallTrace`).
    """

    def __init__(self, evaluator: Evaluator, budget: Budget,
                 origin: WorldState | None = None) -> None:
        self.evaluator = evaluator
        self.budget = budget
        self.trace = CallTrace(origin)
        """Every call whose result the clock handed over, in order."""
        self.t_start = time.perf_counter()
        self.deadline = self.t_start + budget.time_limit_s

    def elapsed(self) -> float:
        """Seconds since the clock started."""
        return time.perf_counter() - self.t_start

    @property
    def stopped(self) -> bool:
        """Whether the budget's stop token asks the solve to end."""
        return self.budget.stop is not None and self.budget.stop.stopped

    def spent(self) -> str | None:
        """Why the budget is spent ("interrupted", "time limit reached", ...), or None if
        it is not."""
        if self.stopped:
            return "interrupted"
        if time.perf_counter() > self.deadline:
            return "time limit reached"
        limit = self.budget.max_evaluations
        if limit is not None and self.evaluator.stats.evaluations >= limit:
            return "evaluation budget spent"
        return None

    def can_submit(self) -> bool:
        """Whether one more call may start: a worker is free, the calls made and in flight
        leave room in the evaluation budget, and the deadline has not passed.

        A call started close to the deadline may still finish; one that does not is stopped
        there (in this process, by :mod:`mosaic_spec.deadline`) or abandoned (in a worker),
        so no call carries the solve past its limit."""
        evaluator = self.evaluator
        limit = self.budget.max_evaluations
        room = limit is None or evaluator.stats.evaluations + evaluator.in_flight < limit
        return (evaluator.in_flight < max(1, evaluator.workers) and room
                and time.perf_counter() <= self.deadline and not self.stopped)

    def submit(self, call: SkillCall, purpose: CallPurpose | None = None) -> None:
        """Start one call (see :meth:`can_submit`), noting what it is for in the trace."""
        self.evaluator.submit(call)
        self.trace.submitted(purpose)

    def next_result(self) -> tuple[SkillCall, SkillResult] | None:
        """The oldest call in flight and its result, traced; None when the deadline passes
        first, and then every call in flight is abandoned (a call running in this process
        stops at its next check), so that the solve ends on time."""
        got = self.evaluator.next_result(self.deadline)
        if got is None:
            self.evaluator.abandon()
            self.trace.abandoned()
            return None
        self.trace.taken(*got)
        return got

    def run(self, calls: Sequence[SkillCall],
            purposes: Sequence[CallPurpose | None] | None = None) -> list[SkillResult]:
        """Evaluate calls in order, ``workers`` in flight, while the budget lasts.

        Args:
            calls: The calls.
            purposes: What each call is for, for the trace (graph planners).

        Returns:
            The results of a prefix of ``calls``: all of them, or fewer when the budget ran
            out. A caller treats calls past the prefix as never made.
        """
        results: list[SkillResult] = []
        queue = list(zip(calls, purposes or [None] * len(calls), strict=True))
        while queue or self.evaluator.in_flight:
            while queue and self.can_submit():
                self.submit(*queue.pop(0))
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
    """Stamp the solve's wall time into the evaluator's statistics, mark the plan's calls in
    the clock's trace and build the result; a solve its stop token ended is ``interrupted``."""
    interrupted = interrupted or (clock.stopped and not solved)
    evaluator.stats.wall_time_s = time.perf_counter() - clock.t_start
    plan = list(steps or []) if solved else []
    clock.trace.mark_path(plan)
    return PlanResult(solved, plan, evaluator.stats, message, verification, graph,
                      interrupted, trace=clock.trace.calls)


def finish_stopped(evaluator: Evaluator, clock: Clock, stop: SolveStopped,
                   graph: GraphSummary | None = None) -> PlanResult:
    """The partial result of a solve that a skill's raise ended
    (:class:`~mosaic_spec.errors.SolveStopped`), with the stop's message and report."""
    result = finish(evaluator, clock, solved=False, message=stop.message, graph=graph)
    result.error = stop.report
    return result
