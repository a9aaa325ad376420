"""Where a skill call's wall time goes, by phase: ``mosaic skills bench --profile``.

The services mark their expensive work with :func:`phase` (``with phase("ik"):``).
While a :class:`PhaseProfile` is active, the time inside each mark is added to
that phase, exclusively: a phase nested in another (a plant built during an IK)
takes its time out of the outer one. With no profile active a mark costs one
attribute check, so the marks stay in place in every run.

The phases, in the order a report lists them:

========================  =====================================================
``plants``                building planning plants and their contexts
``ik``                    inverse kinematics (SNOPT, Newton steps)
``kto``                   KinematicTrajectoryOptimization (SNOPT)
``collision``             clearance queries of joint paths
``simulation``            Drake simulation steps (``Simulator.AdvanceTo``)
``monitors``              contact results, held-object test, state reads
``policy``                push-policy inference (torch)
``glue``                  everything else: Python between the marked phases
========================  =====================================================
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

from mosaic_spec import deadline

__all__ = ["PHASES", "PhaseProfile", "phase"]

PHASES = ("plants", "ik", "kto", "collision", "simulation", "monitors", "policy", "glue")


@dataclass
class PhaseProfile:
    """Seconds per phase while active (exclusive of nested phases).

    Use as a context manager around the work to measure; ``seconds["glue"]`` is the
    measured wall time less every marked phase.
    """

    seconds: dict[str, float] = field(default_factory=lambda: dict.fromkeys(PHASES, 0.0))
    _stack: list[list[float]] = field(default_factory=list)
    _started: float = 0.0
    _wall: float = 0.0

    def __enter__(self) -> PhaseProfile:
        global _active
        self._started = time.perf_counter()
        _active = self
        return self

    def __exit__(self, *exc: object) -> None:
        global _active
        _active = None
        self._wall += time.perf_counter() - self._started
        marked = sum(v for k, v in self.seconds.items() if k != "glue")
        self.seconds["glue"] = max(0.0, self._wall - marked)

    @property
    def wall_s(self) -> float:
        """Wall time measured so far, seconds."""
        return self._wall

    def _push(self) -> None:
        self._stack.append([time.perf_counter(), 0.0])

    def _pop(self, name: str) -> None:
        started, nested = self._stack.pop()
        spent = time.perf_counter() - started
        self.seconds[name] = self.seconds.get(name, 0.0) + spent - nested
        if self._stack:
            self._stack[-1][1] += spent


_active: PhaseProfile | None = None


@contextmanager
def phase(name: str) -> Iterator[None]:
    """Count the time inside to phase ``name`` of the active profile, if any.

    A mark is also where a call past its deadline stops (:func:`mosaic_spec.deadline.check`):
    the marks are where a call's time goes, so a stop there comes within one step of it.
    """
    deadline.check(name)
    profile = _active
    if profile is None:
        yield
        return
    profile._push()
    try:
        yield
    finally:
        profile._pop(name)
