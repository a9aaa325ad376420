"""Open-loop replay of a chain of commanded trajectories in one fresh simulation.

This is the independent check behind every "solved": the commanded joint
trajectories of a plan, joined end to start, are simulated once from the
task's start state, and the goal is tested on what the physics did.
"""

from __future__ import annotations

from collections.abc import Sequence

from mosaic_spec.sim.rollout import ContactRules, Rollout, Simulation
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory, concatenate

__all__ = ["replay_chain"]


def replay_chain(sim: Simulation, start: WorldState, parts: Sequence[JointTrajectory], *,
                 settle_s: float = 0.5, wall_time_limit_s: float = 300.0) -> Rollout:
    """Simulate ``parts`` back to back from ``start``, open loop.

    The robot may touch every object (each skill checked its own contacts when it
    was planned) but no fixture, and every object is free: no body sleeps
    (:mod:`~mosaic_spec.sim.sleeping`), so the check is the free model's. Each part's
    first knot replaces the previous part's last one, so the small tracking error
    between a skill's commanded end and the measured start of the next is bridged by
    the PD controller.

    Args:
        sim: A simulation on a freshly compiled scene of the task.
        start: The task's start state.
        parts: The commanded trajectories of the plan, in order.
        settle_s: Simulated time after the last command, for objects to come to rest.
        wall_time_limit_s: Wall-time bound of the whole replay.
    """
    command = concatenate(parts)
    rules = ContactRules(robot_may_touch=tuple(start.X_WO))
    return sim.run(start, command, rules=rules, settle_s=settle_s,
                   wall_time_limit_s=wall_time_limit_s, sleeping=False)
