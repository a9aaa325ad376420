"""A trajectory's interpolation: which intervals a closed-loop record commands as straight
lines, kept through joins, plan files and the command polynomial."""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.sim.rollout import command_polynomial
from mosaic_spec.trajectory import JointTrajectory, concatenate, linear_runs


def _ramp(t0: float, n: int, linear: bool) -> JointTrajectory:
    t = t0 + np.arange(n) * 0.5
    q = np.column_stack([np.arange(n) ** 2 * 0.1, np.zeros(n)])
    return JointTrajectory(t, q, 1, linear)


def test_linear_flags_are_one_per_interval() -> None:
    assert _ramp(0.0, 4, True).linear_mask.tolist() == [True, True, True]
    assert not _ramp(0.0, 4, False).linear_mask.any()
    with pytest.raises(ValueError, match="one linear flag per interval"):
        JointTrajectory(np.array([0.0, 1.0, 2.0]), np.zeros((3, 1)), 1, [True])


def test_joining_keeps_each_part_s_intervals_and_a_pause_is_a_hold() -> None:
    cubic, linear = _ramp(0.0, 3, False), _ramp(0.0, 4, True)
    joined = concatenate([cubic, linear])
    assert joined.linear_mask.tolist() == [False, False, True, True, True]
    paused = concatenate([linear, cubic], pause_s=1.0)
    assert paused.linear_mask.tolist() == [True, True, True, False, False, False]
    assert linear_runs(joined.linear_mask) == [[2, 5]]
    assert joined.shifted(3.0).linear_mask.tolist() == joined.linear_mask.tolist()


def test_a_plan_file_keeps_the_linear_runs_and_old_ones_read_as_cubic() -> None:
    joined = concatenate([_ramp(0.0, 3, False), _ramp(0.0, 4, True), _ramp(0.0, 3, False)])
    data = joined.to_json()
    assert data["linear"] == [[2, 5]]
    back = JointTrajectory.from_json(data)
    assert back.linear_mask.tolist() == joined.linear_mask.tolist()
    assert "linear" not in _ramp(0.0, 3, False).to_json()
    old = {key: value for key, value in data.items() if key != "linear"}
    assert not JointTrajectory.from_json(old).linear_mask.any()


def test_the_command_is_a_straight_line_over_linear_intervals_only() -> None:
    joined = concatenate([_ramp(0.0, 4, False), _ramp(0.0, 4, True)])
    poly = command_polynomial(joined)
    t, q = joined.t, joined.q[:, 0]
    for i in range(len(t) - 1):
        middle = float(poly.value(0.5 * (t[i] + t[i + 1]))[0, 0])
        on_line = 0.5 * (q[i] + q[i + 1])
        if joined.linear_mask[i]:
            assert middle == pytest.approx(on_line, abs=1e-12)
        elif q[i] != q[i + 1]:
            assert middle != pytest.approx(on_line, abs=1e-6)  # the cubic bends
    for knot_t, knot_q in zip(t, q, strict=True):  # through every knot, either way
        assert float(poly.value(knot_t)[0, 0]) == pytest.approx(knot_q, abs=1e-12)
