"""``Simulation.run_closed_loop``: segments extend the command without resetting the world."""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.reasons import Reason
from mosaic_spec.sim.rollout import Simulation
from mosaic_spec.trajectory import JointTrajectory

pytestmark = pytest.mark.slow


def _hold(q: np.ndarray, duration: float, n_arm: int) -> JointTrajectory:
    return JointTrajectory(np.array([0.0, duration]), np.vstack([q, q]), n_arm)


def test_segments_continue_from_where_the_last_one_ended(plate_scene):
    sim = Simulation(plate_scene)
    start = plate_scene.start_state()
    q0 = np.concatenate([start.q_arm, start.q_gripper])
    n_arm = len(start.q_arm)
    calls: list[float] = []

    def step(t, state):
        calls.append(t)
        if len(calls) > 2:
            return None
        q_from = q0.copy()
        q_from[0] += 0.05 * (len(calls) - 1)
        q_to = q_from.copy()
        q_to[0] += 0.05
        return JointTrajectory(np.array([0.0, 0.15, 0.3]),
                               np.vstack([q_from, 0.5 * (q_from + q_to), q_to]), n_arm)

    rollout = sim.run_closed_loop(start, _hold(q0, 0.2, n_arm), step, settle_s=0.5)
    assert rollout.ok, rollout.message
    np.testing.assert_allclose(calls, [0.2, 0.5, 0.8], atol=1e-9)
    assert rollout.command is not None
    np.testing.assert_allclose(rollout.command.t, [0.0, 0.2, 0.35, 0.5, 0.65, 0.8, 1.3])
    pan = np.array([s.q_arm[0] for s in rollout.states])
    assert np.all(np.diff(pan) > -1e-3)  # never reset back to the start
    assert abs(rollout.end.q_arm[0] - (q0[0] + 0.1)) < 5e-3
    assert rollout.sim_time_s == pytest.approx(1.3)


def test_a_controller_that_never_stops_times_out(plate_scene):
    sim = Simulation(plate_scene)
    start = plate_scene.start_state()
    q0 = np.concatenate([start.q_arm, start.q_gripper])
    rollout = sim.run_closed_loop(start, _hold(q0, 0.2, len(start.q_arm)),
                                  lambda t, s: _hold(q0, 0.2, len(start.q_arm)), max_time_s=1.0)
    assert rollout.reason is Reason.TIMEOUT
    assert rollout.sim_time_s <= 1.0 + 1e-9


def test_the_record_of_a_closed_loop_rollout_replays_as_it_ran(plate_scene):
    """A closed-loop rollout commands straight lines between knots, and its record says so:
    replayed open loop it tracks what the rollout tracked. Read as a cubic's knots, the same
    record tracks a different path (the end-to-end check replayed pushes so, and a push to
    the table's edge went over it)."""
    sim = Simulation(plate_scene)
    start = plate_scene.start_state()
    q0 = np.concatenate([start.q_arm, start.q_gripper])
    n_arm = len(start.q_arm)
    sent = [q0]

    def step(t, state):  # three quick sweeps of the first two joints, knots far apart
        if len(sent) > 3:
            return None
        q_from = sent[-1]  # a segment starts at the last command sent
        q_to = q_from.copy()
        q_to[:2] += 0.25 * (-1) ** len(sent)
        sent.append(q_to)
        return JointTrajectory(np.array([0.0, 0.4, 0.8]),
                               np.vstack([q_from, 0.5 * (q_from + q_to), q_to]), n_arm)

    ran = sim.run_closed_loop(start, _hold(q0, 0.2, n_arm), step, settle_s=0.3)
    assert ran.ok, ran.message
    assert ran.command is not None and ran.command.linear_mask.all()

    def gap(command: JointTrajectory) -> float:
        """The median over the rollout's samples of the largest joint difference (a sample
        at a segment's switch can read the state a step apart)."""
        replay = sim.run(start, command, settle_s=0.3, sleeping=False)
        assert replay.ok, replay.message
        n = min(len(replay.states), len(ran.states))
        np.testing.assert_allclose(replay.times[:n], ran.times[:n], atol=1e-9)
        return float(np.median([np.max(np.abs(a.q_arm - b.q_arm))
                                for a, b in zip(replay.states[:n], ran.states[:n],
                                                strict=True)]))

    as_recorded = gap(ran.command)
    as_cubic = gap(JointTrajectory(ran.command.t, ran.command.q, n_arm))
    # The same command, but for the gravity feed-forward: the rollout's segments take it at
    # their knots, an open-loop command every 20 ms (measured: 1e-5 against 0.01 rad).
    assert as_recorded < 1e-4, as_recorded
    assert as_cubic > 100 * as_recorded, (as_cubic, as_recorded)
