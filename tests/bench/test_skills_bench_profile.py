"""``mosaic skills bench --profile``: every call's wall time split by phase, on real physics."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app
from mosaic_spec.profiling import PHASES

from ..conftest import REPO

runner = CliRunner()


@pytest.mark.slow
def test_profile_splits_each_call_into_phases_that_add_up_to_its_wall_time():
    task = REPO / "tests" / "data" / "plate_at_edge.yaml"
    result = runner.invoke(app, ["skills", "bench", str(task), "--samples", "1", "--profile",
                                 "--format", "json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)["skills"]
    assert rows
    for row in rows:
        phases = row["phases_s_per_call"]
        assert set(phases) == set(PHASES)
        total = sum(phases.values())
        # The phases cover the call; the bench's own wall clock also counts the bookkeeping
        # between calls, so it may be slightly longer.
        assert total == pytest.approx(row["wall_s"]["median"], rel=0.1, abs=0.05)
    # A call that succeeded was rolled out in the physics engine.
    succeeded = [row for row in rows if row["calls"] and row["success_rate"]]
    assert succeeded, rows
    assert all(row["phases_s_per_call"]["simulation"] > 0 for row in succeeded)
