"""A skill that raises is a bug report: the solve stops within seconds and says which skill.

The skills here are plug-ins of the test's own, registered like a third-party skill, on
the real scene of a small task: one raises ``KeyError`` on every call (a bug), one
raises a ``ConfigError`` (a configuration mistake).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app
from mosaic_spec.errors import ConfigError
from mosaic_spec.registry import SKILLS
from mosaic_spec.sdk import (
    Generator,
    SkillDeclaration,
    SkillParams,
    SkillResult,
    Theta,
    ThetaSpace,
)
from mosaic_spec.state import WorldState

from ..conftest import REPO

pytestmark = pytest.mark.slow
runner = CliRunner()


class _CrashParams(SkillParams):
    table_name: str = "table"


class _AlwaysKeyError(Generator[_CrashParams]):
    def sample_theta(self, rng: np.random.Generator) -> Theta:
        return {}

    def theta_space(self) -> ThetaSpace:
        return {}

    def generate(self, state: WorldState | None, theta: Theta,
                 rng: np.random.Generator) -> SkillResult:
        return {"plate": 1}["the_plate"]  # type: ignore[return-value]


class _SamplesAKeyError(_AlwaysKeyError):
    """Raises where Push raised for a misspelt object: in sample_theta, which the planner
    calls itself, outside any skill call."""

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        return {"u": {"plate": 1.0}["the_plate"]}


class _Misconfigured(_AlwaysKeyError):
    def generate(self, state: WorldState | None, theta: Theta,
                 rng: np.random.Generator) -> SkillResult:
        raise ConfigError("this skill needs a cylinder object", code="needs_cylinder")


@pytest.fixture
def crashing_skills():
    """The two skills, registered for one test only: registered at import, they would show
    in the skill listings and the generated spec reference of every later test."""
    key_error = SkillDeclaration(f"{__name__}:_AlwaysKeyError", _CrashParams, ("generator",))
    misconfigured = SkillDeclaration(f"{__name__}:_Misconfigured", _CrashParams, ("generator",))
    samples = SkillDeclaration(f"{__name__}:_SamplesAKeyError", _CrashParams, ("generator",))
    with SKILLS.registered("test_always_key_error", key_error, "tests (built-in)"), \
            SKILLS.registered("test_misconfigured", misconfigured, "tests (built-in)"), \
            SKILLS.registered("test_samples_key_error", samples, "tests (built-in)"):
        yield


def _task(tmp_path: Path, skill_type: str) -> Path:
    base = REPO / "tests" / "data" / "plate_at_edge.yaml"
    task = tmp_path / "crashing.yaml"
    task.write_text(f"""
extends: {base}
name: crashing
skills:
  library: crashing
  skills:
    broken:
      type: {skill_type}
      roles: [generator]
      params: {{table_name: tabel}}
    pick: {{type: edge_pick, roles: [generator], enabled: false}}
    transport: {{type: transport, roles: [connector], enabled: false}}
""")
    return task


@pytest.mark.parametrize(("skill_type", "repeats", "said"), [
    ("test_always_key_error", 3, "raised the same exception 3 times: KeyError"),
    ("test_misconfigured", 1, "is misconfigured: ConfigError"),
    ("test_samples_key_error", 0, "raised in sample_theta: KeyError"),
])
def test_a_raising_skill_stops_the_solve_and_names_itself(tmp_path, skill_type, repeats, said,
                                                          crashing_skills):
    plan = tmp_path / "plan.json"
    t0 = time.perf_counter()
    result = runner.invoke(app, ["solve", str(_task(tmp_path, skill_type)), "--quiet",
                                 "--allow-outside", "--out", str(plan), "--time-limit", "120"])
    elapsed = time.perf_counter() - t0
    assert result.exit_code == 1, result.output
    assert elapsed < 60, f"the solve ran {elapsed:.0f} s instead of stopping"
    assert f"skill 'broken' {said}" in result.output
    assert "tabel" in result.output  # the params are named
    assert "Traceback" not in result.output  # it is in the plan file
    data = json.loads(plan.read_text())
    assert not data["solved"] and data["stats"]["evaluations"] == repeats
    assert data["error"]["skill"] == "broken" and data["error"]["repeats"] == max(repeats, 1)
    assert "Traceback (most recent call last)" in data["error"]["traceback"]


def test_skills_bench_names_a_skill_that_raises_and_prints_no_traceback(tmp_path,
                                                                        crashing_skills):
    result = runner.invoke(app, ["skills", "bench", str(_task(tmp_path, "test_samples_key_error")),
                                 "--samples", "2", "--allow-outside"])
    assert result.exit_code == 1, result.output
    assert "skill 'broken' raised KeyError in sample_theta" in result.output
    assert "Traceback" not in result.output


def test_ctrl_c_after_the_nth_call_stops_the_solve_and_the_partial_plan_reads_back(tmp_path):
    """The interrupt path of ``mosaic solve`` without sleeping: the process interrupts itself
    (SIGINT, as Ctrl-C) right after the second skill call returns, the handler that
    ``solve`` installs trips the stop token, and the planner makes no third call. The
    partial result is written and read back as a plan file."""
    import signal

    from mosaic_spec._api._live import WatchedExecutor
    from mosaic_spec._api._solve import _interrupts_stop
    from mosaic_spec.planners.base import StopToken
    from mosaic_spec.runtime.executors import InlineExecutor
    from mosaic_spec.runtime.plan_file import load_plan, plan_file_from
    from mosaic_spec.runtime.solve import SolveSettings, solve
    from mosaic_spec.runtime.task import TaskRef

    unsolvable = REPO / "tests" / "data" / "unsolvable.yaml"
    seen = []

    def interrupt_after_two(result):
        seen.append(result)
        if len(seen) == 2:
            signal.raise_signal(signal.SIGINT)

    stop = StopToken()
    executor = WatchedExecutor(InlineExecutor(), interrupt_after_two)
    with _interrupts_stop(stop):
        result, used = solve(TaskRef.of(unsolvable), SolveSettings(time_limit_s=120),
                             executor=executor, stop=stop)
    assert stop.stopped and result.interrupted and not result.solved
    assert result.error is None and len(seen) == 2 and result.stats.evaluations == 2
    plan = tmp_path / "interrupted.json"
    plan.write_text(plan_file_from(result, task_path=unsolvable, task_name="unsolvable",
                                   planner=used["planner"], seed=used["seed"])
                    .model_dump_json())
    record = load_plan(plan)
    assert record.interrupted and not record.solved and len(record.trace) == 2
    assert record.graph is not None and record.graph["nodes"][0]["key"] == "start"
