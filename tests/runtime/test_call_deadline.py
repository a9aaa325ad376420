"""A call running in this process stops at its solve's deadline (issue 28, item 5).

The end-to-end case is a plug-in generator of the test's own whose motion holds the arm for
five simulated minutes: a minute of wall time or more. Under a 3 s limit the solve must end
within seconds of it, with the call given up, instead of waiting for the rollout.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec import deadline
from mosaic_spec.cli import app
from mosaic_spec.profiling import phase
from mosaic_spec.registry import SKILLS
from mosaic_spec.runtime.executors import InlineExecutor
from mosaic_spec.sdk import Generator, Hold, Motion, SkillDeclaration, SkillParams

from ..conftest import REPO

runner = CliRunner()


def test_a_check_past_the_deadline_stops_and_says_where() -> None:
    deadline.check("kto")  # no deadline: nothing happens
    past = deadline.running_until(time.perf_counter() - 0.5)
    with past, pytest.raises(deadline.CallStopped, match=r"by 0\.5\d s in kto"):
        deadline.check("kto")
    deadline.check("kto")  # the deadline ended with its block


def test_a_nested_deadline_keeps_the_earlier_one() -> None:
    with deadline.running_until(time.perf_counter() - 1.0):
        later = deadline.running_until(time.perf_counter() + 60.0)
        with later, pytest.raises(deadline.CallStopped):
            deadline.check("ik")
        with deadline.running_until(None), pytest.raises(deadline.CallStopped):
            deadline.check("ik")


def test_a_skill_catching_exceptions_does_not_swallow_the_stop() -> None:
    past = deadline.running_until(time.perf_counter() - 0.1)
    with past, pytest.raises(deadline.CallStopped):
        try:
            with phase("simulation"):
                pass
        except Exception:  # what a careless skill writes around a service call
            pytest.fail("the stop was caught as an ordinary exception")


def _marked_work(steps: int) -> int:
    for _ in range(steps):
        with phase("simulation"):
            time.sleep(0.01)
    return steps


def test_an_in_process_call_asked_with_a_timeout_stops_at_its_next_mark() -> None:
    pending = InlineExecutor().start(_marked_work, 1000)  # 10 s of work
    t0 = time.perf_counter()
    with pytest.raises(TimeoutError, match="passed its deadline"):
        pending.result(timeout=0.2)
    assert time.perf_counter() - t0 < 5.0  # stopped, not run through
    assert not pending.done()
    with pytest.raises(TimeoutError):  # a stopped call is not run again
        pending.result(timeout=60.0)
    assert InlineExecutor().start(_marked_work, 3).result(timeout=60.0) == 3


class _HoldParams(SkillParams):
    hold_s: float = 300.0


class _LongHold(Generator[_HoldParams]):
    """Holds the arm still for ``hold_s`` simulated seconds from the task's start."""

    def theta_space(self):
        return {}

    def motion(self, start, target, theta, rng):
        begin = start or self.context.start_state()
        return Motion.compose(self.context, begin, [Hold(self.p.hold_s)], rng,
                              island=None if start is not None else begin)


def test_an_interrupt_stops_a_running_call_and_then_lets_calls_run() -> None:
    pending = InlineExecutor().start(_marked_work, 1000)
    threading.Timer(0.2, deadline.stop_calls).start()
    try:
        with pytest.raises(TimeoutError, match="was interrupted"):
            pending.result(timeout=60.0)
        with pytest.raises(TimeoutError):  # interrupted, later ones stop too
            InlineExecutor().start(_marked_work, 3).result()
    finally:
        deadline.allow_calls()
    assert InlineExecutor().start(_marked_work, 3).result() == 3
    deadline.check("outside a call")  # never stops what is not a call


def _long_hold_task(tmp_path: Path) -> Path:
    task = tmp_path / "long_hold.yaml"
    task.write_text(f"""
extends: {REPO / "tests" / "data" / "plate_at_edge.yaml"}
name: long_hold
skills:
  library: long_hold
  skills:
    hold: {{type: test_long_hold, roles: [generator]}}
    pick: {{type: edge_pick, roles: [generator], enabled: false}}
    transport: {{type: transport, roles: [connector], enabled: false}}
""")
    return task


def _solve_long_hold(tmp_path: Path, time_limit_s: float) -> tuple[int, dict]:
    plan = tmp_path / "plan.json"
    declaration = SkillDeclaration(f"{__name__}:_LongHold", _HoldParams, ("generator",))
    with SKILLS.registered("test_long_hold", declaration, "tests (built-in)"):
        result = runner.invoke(app, ["solve", str(_long_hold_task(tmp_path)), "--quiet",
                                     "--allow-outside", "--planner", "mosaic", "--out",
                                     str(plan), "--time-limit", str(time_limit_s)])
    return result.exit_code, json.loads(plan.read_text())


@pytest.mark.slow
def test_a_solve_ends_on_time_though_its_call_would_run_a_minute(tmp_path: Path) -> None:
    exit_code, data = _solve_long_hold(tmp_path, 3)
    assert exit_code == 1
    assert not data["solved"] and "time limit" in data["message"]
    # The rollout alone would take over a minute (five simulated minutes at 4-6 times
    # real time); stopped at its deadline, the solve ends within one simulation step.
    assert data["stats"]["wall_time_s"] < 20.0, data["stats"]
    assert data["stats"]["evaluations"] == 0  # the stopped call has no result to count


@pytest.mark.slow
def test_ctrl_c_during_a_long_call_ends_the_solve_at_once_and_writes_the_plan(
        tmp_path: Path) -> None:
    """SIGINT, as Ctrl-C, 4 s into a solve whose one call would simulate for a minute (the
    task compiles in about 2 s first): the call stops at its next simulation step, and the
    interrupted solve's plan file is written."""
    timer = threading.Timer(4.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        exit_code, data = _solve_long_hold(tmp_path, 120)
    finally:
        timer.cancel()
    assert exit_code == 1, data["message"]
    assert data["interrupted"] and not data["solved"]
    assert data["stats"]["wall_time_s"] < 30.0, data["stats"]  # not the minute of the call


def test_the_optimiser_gets_only_the_iterations_that_fit_before_the_deadline() -> None:
    from mosaic_spec.motion._trajopt import _MAJOR_ITERATION_S, _iterations_that_fit

    assert _iterations_that_fit(60) == 60  # no call running: the settings' limit
    with deadline.running_until(time.perf_counter() + 600.0):
        assert _iterations_that_fit(60) == 60  # far from the deadline
    with deadline.running_until(time.perf_counter() + 10.5 * _MAJOR_ITERATION_S):
        assert _iterations_that_fit(60) == 10
    with deadline.running_until(time.perf_counter() - 1.0):
        assert _iterations_that_fit(60) == 1  # past it the next mark stops the call
    with deadline.running_until(None):
        assert _iterations_that_fit(60) == 60  # interruptible only: no time to fit
