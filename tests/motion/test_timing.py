"""Paths timed by joint limits: they respect the limits, start and stop at rest, and hit
every waypoint."""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.motion._timing import segment_duration, time_path


def _rates(traj):
    dt = np.diff(traj.t)
    v = np.diff(traj.q, axis=0) / dt[:, None]
    a = np.diff(v, axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
    return v, a


def test_short_move_is_a_triangle_and_long_move_a_trapezoid():
    v, a = np.array([1.0]), np.array([2.0])
    # 0.2 rad: never reaches 1 rad/s (it would need 0.25 rad each to accelerate and brake).
    assert segment_duration(np.array([0.2]), v, a) == pytest.approx(2 * np.sqrt(0.2 / 2.0))
    # 2 rad: 0.5 s up, 0.5 s down (0.5 rad), 1.5 rad at 1 rad/s.
    assert segment_duration(np.array([2.0]), v, a) == pytest.approx(2.5)


def test_slowest_joint_sets_the_pace():
    v, a = np.array([1.0, 0.1]), np.array([10.0, 10.0])
    fast_only = segment_duration(np.array([1.0, 0.0]), v, a)
    both = segment_duration(np.array([1.0, 1.0]), v, a)
    assert both > 5 * fast_only


@pytest.mark.parametrize("waypoints", [
    [np.zeros(3), np.array([1.5, -0.4, 0.2])],
    [np.zeros(3), np.array([0.3, 0.3, 0.3]), np.array([-0.5, 1.0, 0.0])],
    [np.zeros(2), np.array([0.01, 0.0])],
])
def test_timed_path_respects_limits_and_waypoints(waypoints):
    n = len(waypoints[0])
    v_max, a_max = np.full(n, 1.2), np.full(n, 3.0)
    traj = time_path(waypoints, v_max, a_max, knot_period_s=0.01)
    v, a = _rates(traj)
    assert np.all(np.abs(v) <= v_max * 1.01)
    assert np.all(np.abs(a) <= a_max * 1.2)  # finite differences of a trapezoid overshoot a bit
    np.testing.assert_allclose(traj.q[0], waypoints[0])
    np.testing.assert_allclose(traj.q[-1], waypoints[-1])
    for w in waypoints[1:-1]:
        assert np.min(np.linalg.norm(traj.q - w, axis=1)) < 1e-9
    assert np.all(np.abs(v[0]) < 0.1) and np.all(np.abs(v[-1]) < 0.1)


def test_minimum_duration_stretches_the_profile_to_still_end_at_the_goal():
    traj = time_path([np.zeros(1), np.array([1e-3])], np.ones(1), np.ones(1),
                     min_duration_s=0.5, knot_period_s=0.05)
    assert traj.duration == pytest.approx(0.5)
    np.testing.assert_allclose(traj.q[-1], [1e-3])
    assert np.all(np.diff(traj.q[:, 0]) >= 0)
