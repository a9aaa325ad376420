"""End-to-end verification: replay a chain of skill results and test the goal on the outcome.

This is the check behind every "solved", whatever planner found the chain: the
commanded trajectories are replayed open loop, back to back, in a fresh
simulation from the task's start state (:func:`~mosaic_spec.sim.replay.replay_chain`),
and the goal must hold on what the physics did. The replay's states at each step's end
are judged by one function, :func:`~mosaic_spec.spec.goal_progress.judge_replay`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mosaic_spec.sim.replay import replay_chain
from mosaic_spec.sim.rollout import Simulation
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.spec.goal_progress import judge_replay
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory
from mosaic_spec.verification import Verification

__all__ = ["ChainLink", "step_ends", "verify_chain"]

ChainLink = tuple[JointTrajectory | None, WorldState | None]
"""One step of a chain: its commanded trajectory and the end its own rollout promised."""


def verify_chain(sim: Simulation, start: WorldState, goal: CompiledCondition,
                 chain: Sequence[ChainLink], *, tolerance: float = 0.05) -> Verification:
    """Re-simulate a chain from the start state, open loop, and judge it.

    Args:
        sim: A simulation on a freshly compiled scene of the task.
        start: The task's start state.
        goal: The task's goal.
        chain: The steps, first to last; a step without a trajectory is skipped.
        tolerance: If the goal fails, the first step whose simulated end differs from its
            promised end by more than this (``state_distance``) is named the weak link.

    Returns:
        The verification, with the replayed state at each step's end (``step_ends``).
    """
    steps = [(trajectory, end) for trajectory, end in chain if trajectory is not None]
    if not steps:
        holds = goal.holds(start)
        return Verification(holds, "" if holds else "empty plan", start, goal.distance(start))
    rollout = replay_chain(sim, start, [trajectory for trajectory, _ in steps])
    end = rollout.end
    reached = step_ends(rollout.times, rollout.states, [t.duration for t, _ in steps])
    verdict = judge_replay(goal, ran=rollout.ok, message=rollout.message, end=end,
                           step_ends=reached, promised_ends=[e for _, e in steps],
                           tolerance=tolerance)
    message, weak = ("", None) if verdict is None else verdict
    return Verification(verdict is None, message, end, goal.distance(end), rollout.times,
                        rollout.states, weak, reached)


def step_ends(times: np.ndarray, states: list[WorldState], durations: Sequence[float]
              ) -> list[WorldState | None]:
    """The replayed state at the end of each step (steps run back to back, ``durations``
    seconds each), None for a step the replay did not reach."""
    out: list[WorldState | None] = []
    boundary = 0.0
    for duration in durations:
        boundary += duration
        k = int(np.searchsorted(times, boundary))
        out.append(states[k] if k < len(states) else None)
    return out
