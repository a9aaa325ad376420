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
        weak_link: Index of the step to blame when the replay fails
            (:func:`~mosaic_spec.spec.goal_progress.judge_replay`): the first whose replayed
            end strays from the end its own rollout promised, or the one that undid a part
            of the goal placed before it.
        step_ends: The replayed world at each step's end, first to last; None for a step
            the replay did not reach.
    """

    ok: bool
    message: str
    end: WorldState | None
    goal_distance: float
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    states: list[WorldState] = field(default_factory=list)
    weak_link: int | None = None
    step_ends: list[WorldState | None] = field(default_factory=list)
