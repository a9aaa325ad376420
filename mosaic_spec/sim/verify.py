"""End-to-end verification: replay a chain of skill results and test the goal on the outcome.

This is the check behind every "solved", whatever planner found the chain: the
commanded trajectories are replayed open loop, back to back, in a fresh
simulation from the task's start state (:func:`~mosaic_spec.sim.replay.replay_chain`),
and the goal must hold on what the physics did.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mosaic_spec.sim.replay import replay_chain
from mosaic_spec.sim.rollout import Simulation
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState, state_distance
from mosaic_spec.trajectory import JointTrajectory
from mosaic_spec.verification import Verification

__all__ = ["ChainLink", "verify_chain"]

ChainLink = tuple[JointTrajectory | None, WorldState | None]
"""One step of a chain: its commanded trajectory and the end its own rollout promised."""


def verify_chain(sim: Simulation, start: WorldState, goal: CompiledCondition,
                 chain: Sequence[ChainLink], *, tolerance: float = 0.05) -> Verification:
    """Re-simulate a chain from the start state, open loop, and test the goal.

    Args:
        sim: A simulation on a freshly compiled scene of the task.
        start: The task's start state.
        goal: The task's goal.
        chain: The steps, first to last.
        tolerance: If the goal fails, the first step whose simulated end differs from its
            promised end by more than this (``state_distance``) is named the weak link.
    """
    parts = [trajectory for trajectory, _ in chain if trajectory is not None]
    if not parts:
        holds = goal.holds(start)
        return Verification(holds, "" if holds else "empty plan", start, goal.distance(start))
    rollout = replay_chain(sim, start, parts)
    end = rollout.end
    distance = goal.distance(end)
    ok = rollout.ok and goal.holds(end)
    message = "" if ok else (rollout.message or f"the goal does not hold after the replay "
                                                  f"(distance {distance:.3f})")
    weak = None
    if not ok:
        weak = _weak_link(rollout.times, rollout.states, chain, tolerance)
    return Verification(ok, message, end, distance, rollout.times, rollout.states, weak)


def _weak_link(times: np.ndarray, states: list[WorldState], chain: Sequence[ChainLink],
               tolerance: float) -> int:
    """The first step whose replayed end is farther than ``tolerance`` from its promised end."""
    boundary = 0.0
    steps = [(trajectory, end) for trajectory, end in chain if trajectory is not None]
    for i, (trajectory, expected) in enumerate(steps):
        boundary += trajectory.duration
        k = int(np.searchsorted(times, boundary))
        if expected is None or k >= len(states):
            return i
        if state_distance(states[k], expected) > tolerance:
            return i
    return len(steps) - 1
