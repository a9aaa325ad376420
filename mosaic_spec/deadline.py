"""The deadline of the skill call running in this process, and the points where it stops.

A solve's calls run in this process when it has one worker. Such a call cannot be killed
from outside, and one call of the optimiser can take 15 s (two release configurations,
each with up to two SNOPT runs), so without a deadline inside it a solve would end as late
as its last call, and Ctrl-C would wait for it. The in-process executor runs each call
under :func:`running_until` (the time its solve waits for the result), and the services
check it where the time goes: every :func:`~mosaic_spec.profiling.phase` mark (planning
plants, IK, the optimiser, clearance checks, each simulation step). Past the deadline, or
once :func:`stop_calls` was called (the solve's Ctrl-C handler does), the check raises
:class:`CallStopped`, which ends the call without a result; the solve then treats the call
as a worker pool treats one it abandons at its deadline.

Outside :func:`running_until` (a replay, a benchmark of one skill) nothing stops. A call in
a worker process runs without a deadline here: the pool ends the process.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["CallStopped", "allow_calls", "check", "remaining_s", "running_until",
           "stop_calls"]

_NONE = float("inf")
"""The deadline of a call that has none (it still stops for :func:`stop_calls`)."""

_deadline: ContextVar[float | None] = ContextVar("mosaic_call_deadline", default=None)
"""The running call's deadline (``time.perf_counter`` seconds); None outside a call."""

_stopping = threading.Event()


class CallStopped(BaseException):
    """The running call passed its deadline, or was interrupted, and stopped where it was.

    A ``BaseException``, so that a skill's own ``except Exception`` cannot turn the stop
    into a crash report or a failed result.
    """

    def __init__(self, where: str, late_s: float | None) -> None:
        why = ("was interrupted" if late_s is None
               else f"passed its deadline by {late_s:.2f} s")
        super().__init__(f"the call {why} in {where}")
        self.where = where
        self.late_s = late_s


@contextmanager
def running_until(deadline: float | None) -> Iterator[None]:
    """Run the body as a call that stops at ``deadline`` (``time.perf_counter`` seconds;
    None: at none, only when interrupted). Nested deadlines keep the earlier one."""
    outer = _deadline.get()
    mine = _NONE if deadline is None else deadline
    token = _deadline.set(mine if outer is None else min(mine, outer))
    try:
        yield
    finally:
        _deadline.reset(token)


def stop_calls() -> None:
    """Stop every call running in this process at its next check, and any started later,
    until :func:`allow_calls` (an interrupt: safe to call from a signal handler)."""
    _stopping.set()


def allow_calls() -> None:
    """Let calls run again after :func:`stop_calls` (the interrupted solve has ended)."""
    _stopping.clear()


def check(where: str) -> None:
    """Raise :class:`CallStopped` if a call is running and is past its deadline or was
    interrupted.

    Args:
        where: What was about to run, for the message (a profiling phase's name).
    """
    deadline = _deadline.get()
    if deadline is None:
        return
    if _stopping.is_set():
        raise CallStopped(where, None)
    late = time.perf_counter() - deadline
    if late > 0.0:
        raise CallStopped(where, late)


def remaining_s() -> float | None:
    """Seconds left before the running call's deadline (negative once past); None without
    one. For work that cannot be stopped midway, to take on only what fits."""
    deadline = _deadline.get()
    if deadline is None or deadline == _NONE:
        return None
    return deadline - time.perf_counter()
