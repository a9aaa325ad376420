"""What a rollout is judged by and what it returns: contact rules, the rollout record, the
command interpolation, and the log a rollout fills (used by :mod:`~mosaic_spec.sim.rollout`,
which re-exports the public names)."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Collection
from dataclasses import dataclass, field

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.geometry import FloatArray
from mosaic_spec.reasons import Reason
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["ContactRules", "Rollout", "RolloutLog", "StepFn", "command_polynomial"]

@dataclass(frozen=True)
class ContactRules:
    """Which contacts a rollout tolerates.

    Attributes:
        robot_may_touch: Objects the robot may touch (the one it pushes or grasps).
        robot_may_touch_fixtures: Fixtures the robot may touch (rarely any).
        force_threshold_n: Contacts with a normal force below this are ignored as grazing.
        objects_must_stay: Objects that must not move more than ``stay_tolerance_m``.
        stay_tolerance_m: Allowed displacement of those objects, metres.
        immovable_tolerance_m: Allowed displacement of every object marked ``movable: false``,
            metres; beyond it the rollout fails as ``disturbed`` whatever the skill or goal.
            1 cm, as for the objects that must stay: objects settle by at most 5 mm on their
            pads at the start (the scene check's rest tolerance).
    """

    robot_may_touch: Collection[str] = ()
    robot_may_touch_fixtures: Collection[str] = ()
    force_threshold_n: float = 2.0
    objects_must_stay: Collection[str] = ()
    stay_tolerance_m: float = 0.01
    immovable_tolerance_m: float = 0.01


@dataclass
class Rollout:
    """What a simulated trajectory did.

    Attributes:
        ok: Whether no monitor fired.
        reason: Why not, if not ok.
        message: Human-readable detail with the numbers (which pair, how much).
        times: Sample times, seconds, shape (M,).
        states: World states at the sample times.
        sim_time_s: Simulated seconds.
        wall_time_s: Wall-clock seconds spent simulating.
        max_contact_force: Peak normal force per contact pair, N.
        command: What was commanded, when the command was assembled during the rollout
            (closed loop); None for :meth:`Simulation.run`, whose command is its input.
        asleep: Objects that slept through the rollout (welded where they lay;
            :mod:`~mosaic_spec.sim.sleeping`).
        woken: Objects woken during earlier runs of the same rollout, in order: each
            woken one made the rollout run again from its start with that body free.
        resimulated_s: Simulated seconds of those earlier runs (their wall time is in
            ``wall_time_s``).
    """

    ok: bool
    reason: Reason | None
    message: str
    times: FloatArray
    states: list[WorldState]
    sim_time_s: float
    wall_time_s: float
    max_contact_force: dict[tuple[str, str], float] = field(default_factory=dict)
    command: JointTrajectory | None = None
    asleep: tuple[str, ...] = ()
    woken: tuple[str, ...] = ()
    resimulated_s: float = 0.0

    @property
    def end(self) -> WorldState:
        """The last sampled state."""
        return self.states[-1]

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall second."""
        return self.sim_time_s / max(self.wall_time_s, 1e-9)


def command_polynomial(traj: JointTrajectory) -> PiecewisePolynomial:
    """Shape-preserving cubic through the knots, with zero end velocities; straight lines
    over the trajectory's ``linear`` intervals (a run of them between two cubic runs joins
    them at its ends).

    Shape-preserving interpolation does not overshoot during holds (a plain cubic
    spline through repeated knots does), which matters while jaws squeeze a plate.
    """
    mask = traj.linear_mask
    if len(traj.t) == 2 or mask.all():
        return PiecewisePolynomial.FirstOrderHold(traj.t, traj.q.T)
    if not mask.any():
        return PiecewisePolynomial.CubicShapePreserving(traj.t, traj.q.T,
                                                        zero_end_point_derivatives=True)
    # Runs of each kind, one after the other, each through its own knots.
    cuts = [0, *(np.flatnonzero(np.diff(mask.astype(int))) + 1), len(mask)]
    joined: PiecewisePolynomial | None = None
    for first, end in itertools.pairwise(cuts):
        t, q = traj.t[first:end + 1], traj.q[first:end + 1].T
        piece = (PiecewisePolynomial.FirstOrderHold(t, q) if mask[first] or len(t) == 2
                 else PiecewisePolynomial.CubicShapePreserving(
                     t, q, zero_end_point_derivatives=True))
        if joined is None:
            joined = piece
        else:
            joined.ConcatenateInTime(piece)
    assert joined is not None
    return joined


StepFn = Callable[[float, WorldState], JointTrajectory | None]
"""A closed-loop controller: ``(t, state) -> next command segment``, or None to stop."""


@dataclass
class RolloutLog:
    """States recorded during one rollout and the peak force per contact pair."""

    start: WorldState
    times: list[float] = field(default_factory=lambda: [0.0])
    states: list[WorldState] = field(default_factory=list)
    peak: dict[tuple[str, str], float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.states.append(self.start)

    def rollout(self, failure: tuple[Reason, str] | None, wall_time_s: float) -> Rollout:
        reason, message = (None, "") if failure is None else failure
        return Rollout(failure is None, reason, message, np.asarray(self.times), self.states,
                       self.times[-1], wall_time_s, self.peak)
