"""The deadline of the skill call running in this process, and the points where it stops.

A solve's calls run in this process when it has one worker. Such a call cannot be killed
from outside, and one call of the optimiser can take 15 s (two release configurations,
each with up to two SNOPT runs), so without a deadline inside it a solve would end as late
as its last call. The in-process executor runs each call under :func:`running_until` (the
time its solve waits for the result), and the services check it where the time goes:
every :func:`~mosaic_spec.profiling.phase` mark (planning plants, IK, the optimiser,
clearance checks, each simulation step). Past the deadline the check raises
:class:`CallStopped`, which ends the call without a result; the solve then treats the call
as a worker pool treats one it abandons at its deadline.

A call in a worker process runs without a deadline here: the pool ends the process.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["CallStopped", "check", "remaining_s", "running_until"]

_deadline: ContextVar[float | None] = ContextVar("mosaic_call_deadline", default=None)


class CallStopped(BaseException):
    """The running call passed its deadline and stopped where it was.

    A ``BaseException``, so that a skill's own ``except Exception`` cannot turn the stop
    into a crash report or a failed result.
    """

    def __init__(self, where: str, late_s: float) -> None:
        super().__init__(f"the call passed its deadline by {late_s:.2f} s in {where}")
        self.where = where
        self.late_s = late_s


@contextmanager
def running_until(deadline: float | None) -> Iterator[None]:
    """Run the body as a call that stops at ``deadline`` (``time.perf_counter`` seconds;
    None: no deadline). Nested deadlines keep the earlier one."""
    outer = _deadline.get()
    if deadline is not None and outer is not None:
        deadline = min(deadline, outer)
    token = _deadline.set(deadline if deadline is not None else outer)
    try:
        yield
    finally:
        _deadline.reset(token)


def check(where: str) -> None:
    """Raise :class:`CallStopped` if the running call is past its deadline.

    Args:
        where: What was about to run, for the message (a profiling phase's name).
    """
    deadline = _deadline.get()
    if deadline is None:
        return
    late = time.perf_counter() - deadline
    if late > 0.0:
        raise CallStopped(where, late)


def remaining_s() -> float | None:
    """Seconds left before the running call's deadline (negative once past); None without
    one. For work that cannot be stopped midway, to take on only what fits."""
    deadline = _deadline.get()
    return None if deadline is None else deadline - time.perf_counter()
