"""The outcome of re-simulating a plan end to end: the one check behind every "solved"."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mosaic_spec.state import WorldState

__all__ = ["Verification"]


@dataclass
class Verification:
    """The end-to-end re-simulation of a chain of skill trajectories.

    Attributes:
        ok: Whether the replay ran cleanly and the goal holds at its end.
        message: Why not, when not ok.
        end: The replayed world at the end (None when nothing could be replayed).
        goal_distance: The goal's distance at the end (0 where it holds).
        times: Times of the replayed states, seconds from the plan's start.
        states: The replayed states.
        weak_link: Index of the first step whose replayed end strays from the end its own
            rollout promised, when the goal fails.
    """

    ok: bool
    message: str
    end: WorldState | None
    goal_distance: float
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    states: list[WorldState] = field(default_factory=list)
    weak_link: int | None = None
