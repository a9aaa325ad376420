"""Scenario (d) solved end to end: the only usable edge is blocked by a can, so every
plan must move the can first (a Rearrange step), and the plan must pass the replay.

Seed 0 solved in 69-123 s of planning on this 2-core machine (load 2 to 5); the limit
leaves room for a busier machine."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import TASKS

pytestmark = [pytest.mark.slow, pytest.mark.long]

runner = CliRunner()


def test_scenario_d_is_solved_with_a_rearrange_step_and_verified(tmp_path: Path):
    plan = tmp_path / "d.plan.json"
    result = runner.invoke(app, ["solve", str(TASKS / "plate_transport_blocked.yaml"),
                                 "--seed", "0", "--time-limit", "240", "--quiet",
                                 "--out", str(plan)])
    assert result.exit_code == 0, result.output
    data = json.loads(plan.read_text())
    skills = [s["skill"] for s in data["steps"]]
    assert data["solved"] and "rearrange" in skills, skills
    assert skills.index("rearrange") < skills.index("pick"), skills
    verified = runner.invoke(app, ["verify", str(plan)])
    assert verified.exit_code == 0, verified.output
