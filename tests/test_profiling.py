"""Phase profiles: nested phases are exclusive, and the rest of the wall time is glue."""

from __future__ import annotations

import time

import pytest

from mosaic_spec.profiling import PHASES, PhaseProfile, phase


def test_nested_phase_time_is_taken_out_of_the_outer_one():
    with PhaseProfile() as profile:
        with phase("ik"):
            time.sleep(0.02)
            with phase("plants"):
                time.sleep(0.03)
        time.sleep(0.01)
    s = profile.seconds
    assert s["plants"] == pytest.approx(0.03, abs=0.01)
    assert s["ik"] == pytest.approx(0.02, abs=0.01)
    assert s["glue"] == pytest.approx(0.01, abs=0.01)
    assert sum(s.values()) == pytest.approx(profile.wall_s, abs=1e-6)
    assert set(s) == set(PHASES)


def test_marks_outside_a_profile_record_nothing():
    with phase("simulation"):
        pass
    with PhaseProfile() as profile:
        pass
    assert all(v == pytest.approx(0.0, abs=1e-3) for v in profile.seconds.values())
