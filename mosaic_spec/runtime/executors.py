"""Where skill calls (and sweep trials) run: in this process or in a pool of worker processes.

Both executors share one interface, as does the Ray executor of
:mod:`mosaic_spec.runtime.ray_executor`. Each worker process compiles a task once
(:func:`~mosaic_spec.runtime.task.open_task` is cached per process).

Besides ``map`` and ``as_completed`` over a known list, :meth:`Executor.start` runs one
item and hands back a :class:`Pending` result, so that a planner can keep ``workers``
calls in flight and decide the next one from what came back (a sliding window).
"""

from __future__ import annotations

import abc
import concurrent.futures
import logging
import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any, Generic, Protocol, TypeVar

from mosaic_spec import deadline
from mosaic_spec.runtime.task import TaskRef, open_task

__all__ = ["Executor", "InlineExecutor", "Pending", "ProcessExecutor", "retry_or_give_up"]

_log = logging.getLogger(__name__)

T = TypeVar("T")
R = TypeVar("R")
R_co = TypeVar("R_co", covariant=True)


class Pending(Protocol[R_co]):
    """A started item whose result may not be there yet."""

    def result(self, timeout: float | None = None) -> R_co:
        """The result, waiting at most ``timeout`` seconds (forever when None).

        Raises:
            TimeoutError: If it is not there in time; the item keeps running.
        """
        ...

    def done(self) -> bool:
        """Whether the result is there."""
        ...

    def abandon(self) -> None:
        """Give the item up: cancel it if it has not started, and never wait for it."""
        ...


@dataclass
class _Deferred(Generic[R]):
    """An item of the in-process executor: it runs when its result is first asked for.

    Asked with a timeout, it runs until then at most: past it, the item stops at its next
    check (:mod:`mosaic_spec.deadline`) and the wait raises ``TimeoutError``, as a pool's
    would. A stopped item is not resumed; asked again, it times out again.
    """

    fn: Callable[[Any], R]
    item: Any
    _value: list[R] = field(default_factory=list)
    _stopped: bool = False

    def result(self, timeout: float | None = None) -> R:
        if self._stopped:
            raise TimeoutError("the item was stopped at its deadline")
        if not self._value:
            until = None if timeout is None else time.perf_counter() + timeout
            try:
                with deadline.running_until(until):
                    self._value.append(self.fn(self.item))
            except deadline.CallStopped as stop:
                self._stopped = True
                raise TimeoutError(str(stop)) from None
        return self._value[0]

    def done(self) -> bool:
        return bool(self._value)

    def abandon(self) -> None:
        self._value.clear()


@dataclass
class _FutureResult(Generic[R]):
    """An item of a process pool."""

    future: Future[R]

    def result(self, timeout: float | None = None) -> R:
        try:
            return self.future.result(timeout)
        except concurrent.futures.TimeoutError as exc:
            raise TimeoutError from exc

    def done(self) -> bool:
        return self.future.done()

    def abandon(self) -> None:
        self.future.cancel()


class Executor(abc.ABC):
    """Runs a function over items, possibly in parallel, returning results in item order."""

    workers: int = 1

    @abc.abstractmethod
    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """``[fn(item) for item in items]``, in that order."""

    def as_completed(self, fn: Callable[[T], R], items: Sequence[T], *,
                     on_lost: Callable[[T, str], R] | None = None,
                     retries: int = 1) -> Iterator[tuple[int, R]]:
        """``(index, fn(item))`` pairs as each finishes, so that a caller can save results
        one by one (a sweep that is interrupted keeps what finished). The default runs
        :meth:`map` item by item, in order.

        Args:
            fn: The function.
            items: Its arguments.
            on_lost: For executors whose workers can die: what to yield for an item whose
                worker died more than ``retries`` times (the worker is replaced).
            retries: Reruns of an item whose worker died.
        """
        for index, item in enumerate(items):
            yield index, self.map(fn, [item])[0]

    @abc.abstractmethod
    def start(self, fn: Callable[[T], R], item: T) -> Pending[R]:
        """Start ``fn(item)``. A caller keeps at most ``workers`` items pending, so that
        every started item has a worker."""

    def stop_running(self) -> None:  # noqa: B027 - optional hook
        """End items that are running now, if the executor can; it may not be usable after.
        In-process items cannot be stopped: they run in the caller."""

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release workers."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def retry_or_give_up(index: int, item: T, lost: int, retries: int,
                     queue: list[tuple[int, T]], on_lost: Callable[[T, str], R],
                     why: str) -> tuple[int, R] | None:
    """After an item's worker died: put it back in the queue while it has retries left
    (``lost`` counts its losses), else the ``(index, on_lost(...))`` pair to yield for it."""
    if lost > retries:
        return index, on_lost(item, f"{why}; lost {lost} times")
    queue.append((index, item))
    return None


class InlineExecutor(Executor):
    """Runs everything in this process, one item at a time."""

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """Sequential map."""
        return [fn(item) for item in items]

    def start(self, fn: Callable[[T], R], item: T) -> Pending[R]:
        """Defer ``fn(item)`` until its result is asked for: with one worker in this
        process, nothing can run alongside the caller anyway."""
        return _Deferred(fn, item)


def _warm(ref: TaskRef) -> bool:
    open_task(ref)
    return True


def _exit_with_parent(parent: int) -> None:
    """End this worker once its parent is gone: a parent killed with SIGKILL cannot shut
    its pool down, and the workers (about 420 MB each with a compiled scene) would
    otherwise live on as orphans. An orphan is re-parented, so its parent pid changes."""
    while True:
        time.sleep(1.0)
        if os.getppid() != parent:
            os._exit(1)


def _start_worker(parent: int, initializer: Callable[[], None] | None) -> None:
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True,
                     name="exit-with-parent").start()
    if initializer is not None:
        initializer()


class ProcessExecutor(Executor):
    """A pool of worker processes (spawned, since Drake is not fork-safe with threads).

    Workers end themselves when this process dies. In :meth:`as_completed` a worker that
    dies (killed, or a crash in native code) is replaced and its items are retried.

    Args:
        workers: Number of processes.
        warm: Tasks to compile in every worker when it starts.
        initializer: Called in every worker process when it starts (a picklable
            module-level function), e.g. to install a signal handler.
    """

    def __init__(self, workers: int, warm: Iterable[TaskRef] = (),
                 initializer: Callable[[], None] | None = None) -> None:
        self.workers = workers
        self._initializer = initializer
        self._warm = list(warm)
        self._pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        context = multiprocessing.get_context("spawn")
        pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=context,
                                   initializer=_start_worker,
                                   initargs=(os.getpid(), self._initializer))
        if self._warm:
            # One warm-up per worker, so that no solve pays for compiling.
            list(pool.map(_warm, [r for r in self._warm for _ in range(self.workers)]))
        return pool

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """Parallel map; results come back in item order."""
        return list(self._pool.map(fn, items))

    def as_completed(self, fn: Callable[[T], R], items: Sequence[T], *,
                     on_lost: Callable[[T, str], R] | None = None,
                     retries: int = 1) -> Iterator[tuple[int, R]]:
        """``(index, result)`` in order of completion, with at most ``workers`` items
        submitted at a time: the pool queues submitted items where they can no longer be
        cancelled, so a caller that stops (an interrupt) would otherwise wait for them.

        Args:
            fn: The function, picklable.
            items: Its arguments.
            on_lost: What to yield for an item whose worker died more than ``retries``
                times. When a worker dies the pool is rebuilt and every item that was in
                flight runs again, alone, so that the one that kills its worker is known.
                Without ``on_lost`` a dead worker raises ``BrokenProcessPool``.
            retries: Reruns of an item whose worker died.
        """
        queue = list(enumerate(items))[::-1]  # popped from the end: item order
        # Items that were in flight when a worker died. The pool does not say which worker
        # held which item, so each suspect then runs alone: an item whose worker dies while
        # it runs alone is the one that kills it, and only that is charged as lost.
        suspects: set[int] = set()
        lost: dict[int, int] = {}
        running: dict[Future[R], tuple[int, T]] = {}
        try:
            while queue or running:
                limit = 1 if suspects else self.workers
                while queue and len(running) < limit:
                    index, item = queue.pop()
                    try:
                        running[self._pool.submit(fn, item)] = (index, item)
                    except BrokenProcessPool:
                        # The pool broke after the last result came back.
                        if on_lost is None:
                            raise
                        queue.append((index, item))
                        suspects.update(i for i, _ in running.values())
                        self._replace_pool(running, queue)
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                alone = len(running) == 1
                broken = False
                for future in done:
                    index, item = running.pop(future)
                    try:
                        result = future.result()
                    except BrokenProcessPool as exc:
                        if on_lost is None:
                            raise
                        broken = True
                        suspects.add(index)
                        lost[index] = lost.get(index, 0) + int(alone)
                        given_up = retry_or_give_up(index, item, lost[index], retries, queue,
                                                    on_lost, f"its worker process died ({exc})")
                        if given_up is not None:
                            suspects.discard(index)
                            yield given_up
                        continue
                    suspects.discard(index)
                    yield index, result
                if broken:
                    suspects.update(i for i, _ in running.values())
                    self._replace_pool(running, queue)
        finally:
            for future in running:
                future.cancel()

    def _replace_pool(self, running: dict[Future[R], tuple[int, T]],
                      queue: list[tuple[int, T]]) -> None:
        """Requeue what is still in flight in a broken pool, then start a new pool."""
        _log.warning("a worker process died; starting a new pool and retrying its items")
        queue.extend(running.values())
        running.clear()
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool()

    def start(self, fn: Callable[[T], R], item: T) -> Pending[R]:
        """Submit ``fn(item)`` to the pool."""
        return _FutureResult(self._pool.submit(fn, item))

    def stop_running(self) -> None:
        """End the worker processes now, with whatever they are running.

        A call still running when its solve ends (the deadline passed) is of no use, and
        waiting for it would overrun the time limit by as long as one skill call takes. The
        pool cannot cancel a running item, so its processes are ended; the executor is
        closed and cannot be used again.
        """
        # ProcessPoolExecutor has no public way to end its workers before Python 3.14.
        processes = list(getattr(self._pool, "_processes", {}).values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5)

    def close(self) -> None:
        """Shut the pool down."""
        self._pool.shutdown(wait=True, cancel_futures=True)
