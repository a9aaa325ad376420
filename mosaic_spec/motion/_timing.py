"""Timing a piecewise-linear joint path by the robot's velocity and acceleration limits.

Each segment is run from rest to rest along its straight line. For a straight
segment under per-joint box limits, the time-optimal profile of the path
parameter is a trapezoid (accelerate at the largest rate every joint allows,
cruise at the largest common speed, decelerate), which is what a time-optimal
path parameterisation such as TOPPRA returns for it; in closed form it costs
microseconds instead of one small LP per grid point. Stopping at interior
waypoints keeps the executed path on the checked segments exactly: a blended
corner would leave them.
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["segment_duration", "time_path"]


def segment_duration(delta_q: FloatArray, v_max: FloatArray, a_max: FloatArray) -> float:
    """Shortest rest-to-rest time of the straight move ``delta_q`` under the limits.

    Args:
        delta_q: Joint displacement, radians (or metres), shape (n,).
        v_max: Velocity limit of every joint, > 0, shape (n,).
        a_max: Acceleration limit of every joint, > 0, shape (n,).
    """
    moving = np.abs(delta_q) > 1e-12
    if not np.any(moving):
        return 0.0
    # Limits on the path parameter s in [0, 1]: the slowest joint for this direction binds.
    v_s = float(np.min(v_max[moving] / np.abs(delta_q[moving])))
    a_s = float(np.min(a_max[moving] / np.abs(delta_q[moving])))
    if v_s * v_s / a_s >= 1.0:  # never reaches cruise speed: a triangle
        return 2.0 * math.sqrt(1.0 / a_s)
    return 1.0 / v_s + v_s / a_s


def _trapezoid_s(t: float, duration: float, v_s: float, a_s: float) -> float:
    """The path parameter at time ``t`` of a rest-to-rest trapezoid of ``duration``."""
    t_acc = min(v_s / a_s, 0.5 * duration)
    peak = a_s * t_acc
    if t <= t_acc:
        return 0.5 * a_s * t * t
    if t >= duration - t_acc:
        left = duration - t
        return 1.0 - 0.5 * a_s * left * left
    return 0.5 * a_s * t_acc * t_acc + peak * (t - t_acc)


def time_path(waypoints: list[FloatArray], v_max: FloatArray, a_max: FloatArray, *,
              knot_period_s: float = 0.05, min_duration_s: float = 0.2) -> JointTrajectory:
    """Knots of the path through ``waypoints``, each segment timed rest to rest.

    Args:
        waypoints: Arm configurations, at least two, each shape (n,).
        v_max: Joint velocity limits, shape (n,).
        a_max: Joint acceleration limits, shape (n,).
        knot_period_s: Spacing of the returned knots in time.
        min_duration_s: Shortest segment; a tiny move still gets time to settle.

    Returns:
        An arm-only trajectory starting at t = 0.
    """
    v_max, a_max = np.asarray(v_max, dtype=float), np.asarray(a_max, dtype=float)
    times: list[float] = [0.0]
    knots: list[FloatArray] = [np.asarray(waypoints[0], dtype=float)]
    for q_start, q_end in pairwise(waypoints):
        q_a, q_b = np.asarray(q_start, dtype=float), np.asarray(q_end, dtype=float)
        delta = q_b - q_a
        duration = max(min_duration_s, segment_duration(delta, v_max, a_max))
        moving = np.abs(delta) > 1e-12
        if np.any(moving):
            v_s = float(np.min(v_max[moving] / np.abs(delta[moving])))
            a_s = float(np.min(a_max[moving] / np.abs(delta[moving])))
            # Stretched to ``duration`` (the minimum duration may exceed the optimum): scale
            # the trapezoid's rates so that it still ends at s = 1.
            t_opt = segment_duration(delta, v_max, a_max)
            if duration > t_opt and t_opt > 0:
                ratio = t_opt / duration
                v_s, a_s = v_s * ratio, a_s * ratio * ratio
        else:
            v_s = a_s = 1.0
        n = max(2, math.ceil(duration / knot_period_s) + 1)
        t0 = times[-1]
        for t in np.linspace(0.0, duration, n)[1:]:
            s = _trapezoid_s(float(t), duration, v_s, a_s) if np.any(moving) else 1.0
            times.append(t0 + float(t))
            knots.append(q_a + min(max(s, 0.0), 1.0) * delta)
    return JointTrajectory(np.array(times), np.array(knots), len(knots[0]))
