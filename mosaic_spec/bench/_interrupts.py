"""How a sweep holds Ctrl-C back where an interrupt would leave its files inconsistent."""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["interrupt_after", "interrupts_held"]


@contextmanager
def interrupts_held() -> Iterator[None]:
    """Hold SIGINT in this thread (and in the processes it spawns, which inherit the mask);
    one held arrives at the end, as KeyboardInterrupt. Around starting the workers: a worker
    that took it before its initializer was in place died and broke the pool."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


@contextmanager
def interrupt_after() -> Iterator[None]:
    """Let a Ctrl-C that comes inside raise KeyboardInterrupt only at the end. Around saving
    a trial: one between its line and its count left a saved trial that the run's log did not
    count. The handler is swapped, not the signal mask: the mask is per thread, and the
    kernel may hand the signal to one of the executor's threads, whose C handler still has
    Python raise it in the main thread at once. Outside the main thread nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    came: list[int] = []

    def note(signum: int, frame: Any) -> None:
        came.append(signum)

    previous = signal.signal(signal.SIGINT, note)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if came and callable(previous):
        previous(signal.SIGINT, None)  # Python's default raises KeyboardInterrupt
    elif came and previous != signal.SIG_IGN:
        raise KeyboardInterrupt
