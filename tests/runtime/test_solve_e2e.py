"""End-to-end solves with real physics: solve, verify, an interrupted solve, a timeout."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

pytestmark = pytest.mark.slow

SMALL = REPO / "tests" / "data" / "plate_at_edge.yaml"
UNSOLVABLE = REPO / "tests" / "data" / "unsolvable.yaml"
runner = CliRunner()


def test_small_task_is_solved_verified_and_drawn(tmp_path: Path):
    plan, graph = tmp_path / "plan.json", tmp_path / "graph.png"
    result = runner.invoke(app, ["solve", str(SMALL), "--quiet", "--out", str(plan),
                                 "--graph", str(graph), "--time-limit", "120"])
    assert result.exit_code == 0, result.output
    data = json.loads(plan.read_text())
    assert data["solved"] and [s["skill"] for s in data["steps"]] == ["pick", "transport"]
    assert data["stats"]["evaluations"] >= 2 and data["verification"]["ok"]
    assert graph.stat().st_size > 10_000
    verified = runner.invoke(app, ["verify", str(plan)])
    assert verified.exit_code == 0, verified.output


def test_a_timeout_writes_the_partial_result_and_exits_1(tmp_path: Path):
    plan = tmp_path / "partial.json"
    result = runner.invoke(app, ["solve", str(UNSOLVABLE), "--quiet", "--out", str(plan),
                                 "--time-limit", "4"])
    assert result.exit_code == 1, result.output
    data = json.loads(plan.read_text())
    assert not data["solved"] and data["graph"]["nodes"]
    assert data["stats"]["evaluations"] >= 1


def test_ctrl_c_leaves_a_readable_partial_result(tmp_path: Path):
    plan = tmp_path / "interrupted.json"
    cmd = [sys.executable, "-m", "mosaic_spec.cli", "solve", str(UNSOLVABLE), "--quiet",
           "--out", str(plan), "--time-limit", "120"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(8.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode != 0, out + err
    assert "Traceback" not in err
    data = json.loads(plan.read_text())
    assert data["interrupted"] and not data["solved"]
    assert data["graph"]["nodes"][0]["key"] == "start"


# For make test-all: the default run solves Drake's table (drake_table.yaml, extended) in
# tests/runtime/test_plan_reopen.py, with the same check of the progress lines, and
# verifies plans in fresh processes in tests/sdk/; tests/scene/test_directives.py checks
# that the two spellings compile to the same scene but for the cube's turn.
@pytest.mark.long
@pytest.mark.parametrize("name", ["drake_table_file.yaml", "drake_table.yaml"])
def test_a_drake_wheel_table_is_solved_and_verified_in_a_fresh_process(tmp_path: Path,
                                                                         name: str):
    """Drake's own table and cube, named package://drake/..., in a .dmd.yaml file and inline,
    with the shipped library. Not --quiet, and the output is no terminal (as in a CI log): the
    last progress frame and the summary stay on lines of their own."""
    plan = tmp_path / "plan.json"
    task = REPO / "tests" / "data" / name
    result = runner.invoke(app, ["solve", str(task), "--out", str(plan), "--time-limit", "120"])
    assert result.exit_code == 0, result.output
    data = json.loads(plan.read_text())
    assert data["solved"] and data["verification"]["ok"]
    assert [s["skill"] for s in data["steps"]][-2:] == ["pick", "transport"]
    lines = result.output.splitlines()
    assert any(ln.startswith("best path") for ln in lines), result.output
    assert not [ln for ln in lines if "best path" in ln and " ok" in ln], result.output
    verified = subprocess.run([sys.executable, "-m", "mosaic_spec.cli", "verify", str(plan)],
                              capture_output=True, text=True, timeout=300)
    assert verified.returncode == 0, verified.stdout + verified.stderr
