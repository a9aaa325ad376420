"""Where skill calls (and sweep trials) run: in this process or in a pool of worker processes.

Both executors share one interface, as does the Ray executor of
:mod:`mosaic_spec.bench.ray_executor`. Each worker process compiles a task once
(:func:`~mosaic_spec.runtime.task.open_task` is cached per process).
"""

from __future__ import annotations

import abc
import itertools
import multiprocessing
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import TypeVar

from mosaic_spec.runtime.task import TaskRef, open_task

__all__ = ["Executor", "InlineExecutor", "ProcessExecutor"]

T = TypeVar("T")
R = TypeVar("R")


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
    open_task(ref)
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
