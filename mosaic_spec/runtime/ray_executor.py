"""A Ray executor: the same ``Executor`` interface, spread over a Ray cluster.

Work runs on a pool of long-lived Ray actors, one per worker. An actor is one
process, so ``open_task``'s per-process cache means it compiles each task's Drake
scene once, at warm-up, and reuses it for every item it runs. Items go to idle
actors as they free up and come back in order of completion
(:meth:`RayExecutor.as_completed`), which is what a sweep saves one by one.

Ray is optional (``pip install 'mosaic-spec[ray]'``) and imported only here. On a
cluster every node needs mosaic-spec installed in the same environment as the
driver (an editable install on a shared filesystem works).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any, Generic, TypeVar

from mosaic_spec.errors import PluginError
from mosaic_spec.runtime.executors import Executor, Pending, retry_or_give_up
from mosaic_spec.runtime.task import TaskRef, open_task

__all__ = ["RayExecutor"]

T = TypeVar("T")
R = TypeVar("R")


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise PluginError("the ray executor needs Ray: pip install 'mosaic-spec[ray]'") from exc
    return ray


class _Worker:
    """The body of one Ray actor: a process that keeps its compiled tasks."""

    def warm(self, refs: list[TaskRef]) -> int:
        """Compile every task now, so that no trial pays for it."""
        for ref in refs:
            open_task(ref)
        import os

        return os.getpid()

    def run(self, fn: Callable[[Any], Any], item: Any) -> Any:
        """``fn(item)`` in this process."""
        return fn(item)


class _RayPending(Generic[R]):
    """An item running on one actor; the actor is free again once the result is taken."""

    def __init__(self, ray: Any, actor: Any, ref: Any) -> None:
        self._ray, self.actor, self._ref = ray, actor, ref
        self.released = False

    def result(self, timeout: float | None = None) -> R:
        try:
            value: R = self._ray.get(self._ref, timeout=timeout)
        except self._ray.exceptions.GetTimeoutError as exc:
            raise TimeoutError from exc
        self.released = True
        return value

    def done(self) -> bool:
        ready, _ = self._ray.wait([self._ref], timeout=0)
        return bool(ready)

    def abandon(self) -> None:
        # Cancelling raises an interrupt in the actor; best effort, it may be gone.
        with contextlib.suppress(Exception):
            self._ray.cancel(self._ref)
        self.released = True


class RayExecutor(Executor):
    """Runs items on a pool of Ray actors.

    Args:
        workers: Actors in the pool (default: the cluster's CPUs).
        address: The cluster to join (``auto``, ``ray://host:10001``, ...). Without it an
            already initialised Ray is used, or a local instance is started.
        warm: Tasks every actor compiles when it starts.

    Raises:
        PluginError: If Ray is not installed.
    """

    def __init__(self, workers: int | None = None, address: str | None = None,
                 warm: Iterable[TaskRef] = ()) -> None:
        ray = _import_ray()
        self._ray = ray
        self._owns = not ray.is_initialized()
        if self._owns:
            # Workers' log lines would tear the progress display; they stay in Ray's logs.
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.workers = max(1, workers or cpus)
        self._actor_cls = ray.remote(num_cpus=1)(_Worker)
        self._actors = [self._actor_cls.remote() for _ in range(self.workers)]
        refs = self._warm = list(warm)
        # Every actor answers the warm-up (compiling first if asked), so that the pool is
        # known to be up before work is handed out.
        self.pids = ray.get([a.warm.remote(refs) for a in self._actors])
        self._pending: list[_RayPending[Any]] = []

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """Parallel map over the actors; results in item order."""
        results: list[Any] = [None] * len(items)
        for index, result in self.as_completed(fn, items):
            results[index] = result
        return results

    def as_completed(self, fn: Callable[[T], R], items: Sequence[T], *,
                     on_lost: Callable[[T, str], R] | None = None,
                     retries: int = 1) -> Iterator[tuple[int, R]]:
        """Items to idle actors as they free up; ``(index, result)`` in order of completion.

        An actor that dies is replaced (it compiles the warm tasks again) and its item is
        run again, up to ``retries`` times; then ``on_lost(item, why)`` is yielded for it.
        Without ``on_lost`` the actor's error is raised.
        """
        ray = self._ray
        idle = list(reversed(self._actors))
        running: dict[Any, tuple[int, Any, Any]] = {}
        queue = list(enumerate(items))[::-1]
        lost: dict[int, int] = {}
        try:
            while queue or running:
                while idle and queue:
                    index, item = queue.pop()
                    actor = idle.pop()
                    running[actor.run.remote(fn, item)] = (index, item, actor)
                ready, _ = ray.wait(list(running), num_returns=1)
                for ref in ready:
                    index, item, actor = running.pop(ref)
                    try:
                        result = ray.get(ref)
                    except ray.exceptions.RayActorError as exc:
                        if on_lost is None:
                            raise
                        idle.append(self._replace(actor))
                        lost[index] = lost.get(index, 0) + 1
                        given_up = retry_or_give_up(index, item, lost[index], retries, queue,
                                                    on_lost, f"its Ray actor died ({exc})")
                        if given_up is not None:
                            yield given_up
                        continue
                    idle.append(actor)
                    yield index, result
        finally:
            for ref in running:
                # Cancelling raises an interrupt in the actor, so its solve returns early;
                # it is best effort, as the actor may already be gone.
                with contextlib.suppress(Exception):
                    ray.cancel(ref)

    def _replace(self, dead: Any) -> Any:
        """A new actor in the place of a dead one, warmed like the others."""
        fresh = self._actor_cls.remote()
        self._ray.get(fresh.warm.remote(self._warm))
        self._actors = [fresh if a is dead else a for a in self._actors]
        return fresh

    def start(self, fn: Callable[[T], R], item: T) -> Pending[R]:
        """Run ``fn(item)`` on an idle actor (the caller keeps at most ``workers`` pending)."""
        busy = {id(p.actor) for p in self._pending if not p.released}
        actor = next((a for a in self._actors if id(a) not in busy), None)
        if actor is None:
            raise PluginError(f"all {self.workers} Ray actors are busy; keep at most "
                              "`workers` items pending")
        pending: _RayPending[R] = _RayPending(self._ray, actor, actor.run.remote(fn, item))
        self._pending = [p for p in self._pending if not p.released] + [pending]
        return pending

    def close(self) -> None:
        """Stop the actors, and the local Ray instance if this executor started it."""
        for actor in self._actors:
            self._ray.kill(actor)
        self._actors = []
        if self._owns:
            self._ray.shutdown()
