"""Watching a solve: each skill call's rollout, animated in a live Meshcat as it comes back.

The planner and its evaluator know nothing of this. The solve's executor is wrapped in
a :class:`WatchedExecutor`, which hands each result to a callback in this process as the
evaluator takes it (whichever worker ran the call), and a :class:`LiveRollouts` callback
replaces Meshcat's animation with that call's simulated states.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

from mosaic_spec.results import SkillResult
from mosaic_spec.runtime.executors import Executor, Pending
from mosaic_spec.spec.loader import LoadedTask

__all__ = ["LiveRollouts", "WatchedExecutor"]

_log = logging.getLogger(__name__)

T = TypeVar("T")
R = TypeVar("R")


@dataclass
class _Watched(Pending[R]):
    """A started item whose result is shown to the watcher once, when first taken."""

    pending: Pending[R]
    see: Callable[[Any], None]
    _seen: list[bool] = field(default_factory=list)

    def result(self, timeout: float | None = None) -> R:
        value = self.pending.result(timeout)
        if not self._seen:
            self._seen.append(True)
            self.see(value)
        return value

    def done(self) -> bool:
        return self.pending.done()

    def abandon(self) -> None:
        self.pending.abandon()


class WatchedExecutor(Executor):
    """Another executor's runs, each result also handed to ``on_result`` in this process.

    A watcher that raises is logged and forgotten for that result: what is shown must not
    end the solve.
    """

    def __init__(self, inner: Executor, on_result: Callable[[SkillResult], None]) -> None:
        self.inner = inner
        self.workers = inner.workers
        self._on_result = on_result

    def _see(self, value: Any) -> None:
        if not isinstance(value, SkillResult):
            return
        try:
            self._on_result(value)
        except Exception:  # a viewer's failure is no failure of the solve
            _log.warning("showing the result of %s failed", value.skill, exc_info=True)

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        results = self.inner.map(fn, items)
        for value in results:
            self._see(value)
        return results

    def as_completed(self, fn: Callable[[T], R], items: Sequence[T], *,
                     on_lost: Callable[[T, str], R] | None = None,
                     retries: int = 1) -> Iterator[tuple[int, R]]:
        for index, value in self.inner.as_completed(fn, items, on_lost=on_lost,
                                                    retries=retries):
            self._see(value)
            yield index, value

    def start(self, fn: Callable[[T], R], item: T) -> Pending[R]:
        return _Watched(self.inner.start(fn, item), self._see)

    def stop_running(self) -> None:
        self.inner.stop_running()

    def close(self) -> None:
        self.inner.close()


class LiveRollouts:
    """Each skill call's rollout as Meshcat's animation, replaced call by call; a failed
    call that simulated nothing shows the world it started from."""

    def __init__(self, meshcat: Any, loaded: LoadedTask) -> None:
        """Compile the task's scene for ``meshcat`` (a live one, from ``StartMeshcat()``)."""
        from mosaic_spec.viz.meshcat import MeshcatAnimator

        self.animator = MeshcatAnimator(meshcat, loaded)
        self.shown = 0
        """How many calls have been shown."""

    def __call__(self, result: SkillResult) -> None:
        if result.states and len(result.times) == len(result.states):
            self.animator.play(result.times, result.states)
        else:
            self.animator.play([0.0], [result.start])
        self.shown += 1
