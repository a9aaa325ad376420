"""Sweeps on the fake world: one line per trial, resume after an interrupt, the report."""

from __future__ import annotations

import inspect
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.bench.report import render_csv, render_markdown, summarise, write_report
from mosaic_spec.bench.sweep import (
    RAW_FILE,
    RUNS_FILE,
    SweepSettings,
    load_records,
    plan_trials,
    record_key,
    run_sweep,
)
from mosaic_spec.cli import app
from mosaic_spec.cli.bench import bench
from mosaic_spec.runtime.executors import InlineExecutor, ProcessExecutor
from mosaic_spec.runtime.task import TaskRef

from ..conftest import REPO, TASKS
from .fakes import fake_name, fake_trial

PNG = b"\x89PNG\r\n\x1a\n"


def settings(tmp_path: Path, **changes) -> SweepSettings:
    values = {"tasks": [TaskRef.of(tmp_path / "fake_push_first.yaml")], "out": tmp_path / "out",
              "planners": ("mosaic", "options"), "trials": 3, "time_limit_s": 30.0,
              "max_evaluations": 200}
    values.update(changes)
    return SweepSettings(**values)


def sweep(s: SweepSettings, trial_fn=fake_trial, executor=None):
    return run_sweep(s, executor or InlineExecutor(), trial_fn=trial_fn,
                     trials=plan_trials(s, names=fake_name))


def test_a_sweep_writes_one_line_per_trial_and_a_rerun_skips_them(tmp_path: Path):
    s = settings(tmp_path)
    first = sweep(s)
    assert (first.planned, first.skipped, first.run, first.errors) == (6, 0, 6, 0)
    records = load_records(s.out / RAW_FILE)
    assert len(records) == 6 and all(r["success"] for r in records)
    assert {(r["planner"], r["seed"]) for r in records} == {
        (p, k) for p in ("mosaic", "options") for k in range(3)}
    for record in records:  # the trace of every call, in order, with the plan's marked
        trace = record["trace"]
        assert [c["index"] for c in trace] == list(range(record["evaluations"]))
        assert [c["skill"] for c in trace if c["on_path"]] == record["plan"]
    again = sweep(s)
    assert (again.skipped, again.run) == (6, 0)
    assert len(load_records(s.out / RAW_FILE)) == 6
    runs = [json.loads(line) for line in (s.out / RUNS_FILE).read_text().splitlines()]
    assert [r["trials_run"] for r in runs] == [6, 0] and all("wall_s" in r for r in runs)


def test_more_seeds_later_run_only_the_new_ones(tmp_path: Path):
    sweep(settings(tmp_path, trials=2))
    more = sweep(settings(tmp_path, trials=4))
    assert (more.skipped, more.run) == (4, 4)


class Interrupting:
    """A trial function that is interrupted (Ctrl-C) at its ``at``-th trial."""

    def __init__(self, at: int) -> None:
        self.at, self.calls = at, 0

    def __call__(self, spec):
        self.calls += 1
        if self.calls == self.at:
            raise KeyboardInterrupt
        return fake_trial(spec)


def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path: Path):
    s = settings(tmp_path)
    stopped = sweep(s, Interrupting(at=3))
    assert stopped.interrupted and stopped.run == 2
    kept = load_records(s.out / RAW_FILE)
    assert len(kept) == 2
    counting = Interrupting(at=0)
    resumed = sweep(s, counting)
    assert not resumed.interrupted and resumed.run == 4 and counting.calls == 4
    records = load_records(s.out / RAW_FILE)
    assert records[:2] == kept
    assert len({record_key(r) for r in records}) == 6


def test_a_trial_that_saw_the_interrupt_is_not_saved(tmp_path: Path):
    def interrupted(spec):
        return {**fake_trial(spec), "interrupted": True}

    s = settings(tmp_path)
    summary = sweep(s, interrupted)
    assert summary.interrupted and summary.run == 0
    assert load_records(s.out / RAW_FILE) == []


def test_a_torn_last_line_is_skipped_and_redone(tmp_path: Path):
    s = settings(tmp_path)
    sweep(s)
    raw = s.out / RAW_FILE
    lines = raw.read_text().splitlines()
    raw.write_text("\n".join(lines[:-1]) + "\n" + lines[-1][:40])
    assert len(load_records(raw)) == 5
    assert sweep(s).run == 1


def test_a_process_pool_sweep_gives_the_inline_outcomes(tmp_path: Path):
    inline = sweep(settings(tmp_path / "a"))
    with ProcessExecutor(2) as pool:
        pooled = sweep(settings(tmp_path / "b"), executor=pool)
    outcome = {record_key(r): (r["solved"], r["plan_hash"], r["evaluations"])
               for r in inline.records}
    assert outcome == {record_key(r): (r["solved"], r["plan_hash"], r["evaluations"])
                       for r in pooled.records}


def record(planner: str, seed: int, success: bool, time_s: float, evaluations: int = 10,
           length: int = 3) -> dict:
    return {"task": "t", "planner": planner, "seed": seed, "time_limit_s": 100.0,
            "max_evaluations": None, "solved": success, "success": success,
            "planning_time_s": time_s, "evaluations": evaluations,
            "plan_length": length if success else None, "error": None}


def test_the_table_has_table_1s_figures():
    records = [record("mosaic", 0, True, 10.0, 4), record("mosaic", 1, True, 30.0, 8),
               record("mosaic", 2, True, 50.0, 12), record("cem", 0, False, 100.2),
               record("cem", 1, True, 80.0, 40, 4), record("cem", 2, False, 100.0)]
    rows = {r.planner: r for r in summarise(records)}
    assert [r.planner for r in summarise(records)] == ["mosaic", "cem"]  # Table 1's order
    assert rows["mosaic"].success_rate == 1.0 and rows["mosaic"].mean_time_s == 30.0
    assert rows["mosaic"].median_time_s == 30.0 and rows["mosaic"].evaluations_per_solve == 8
    assert rows["cem"].success_rate == pytest.approx(1 / 3)
    assert rows["cem"].mean_time_s == 80.0 and rows["cem"].plan_length == 4
    assert rows["cem"].mean_time_all_s == pytest.approx(280.0 / 3)
    table = render_markdown(list(rows.values()))
    assert "| | MOSAIC | CEM |" in table
    assert "| Success rate [%] | 100 | 33 |" in table
    assert "| Mean planning time [s] | 30.0 | 80.0 |" in table
    # The median calls beside the mean: 8 of 4/8/12 for MOSAIC, cem's one success 40; a
    # fourth MOSAIC trial of 40 calls moves the mean to 16 and the median only to 10.
    extra = record("mosaic", 3, True, 60.0, 40)
    skewed = {r.planner: r for r in summarise([*records, extra])}["mosaic"]
    assert skewed.median_evaluations == 10 and skewed.evaluations_per_solve == 16
    assert "| Median skill evaluations per solve | 8.0 | 40.0 |" in table
    assert "Median search calls" not in table  # no shortcut recorded
    searched = [{**r, "shortcut_calls": 2} for r in records]
    rows = {r.planner: r for r in summarise(searched)}
    assert rows["mosaic"].median_search_evaluations == 6
    assert "| Median search calls (less the shortcut's) | 6.0 | 38.0 |" in render_markdown(
        list(rows.values()))
    csv = render_csv(list(rows.values())).splitlines()
    assert csv[0].startswith("task,time_limit_s,planner,trials,successes,success_rate")
    assert csv[2].startswith("t,100,cem,3,1,0.333,80.000,80.000,40.000,4.000")


def test_a_planner_without_a_success_shows_a_dash():
    rows = summarise([record("cem", 0, False, 100.0)])
    assert "| Mean planning time [s] | – |" in render_markdown(rows)


def test_the_report_writes_markdown_csv_and_one_plot_per_task(tmp_path: Path):
    s = settings(tmp_path, tasks=[TaskRef.of(tmp_path / "task_a.yaml"),
                                  TaskRef.of(tmp_path / "task_b.yaml")])
    sweep(s)
    written = write_report(s.out, load_records(s.out / RAW_FILE))
    names = sorted(p.name for p in written)
    assert names == ["success_task_a.png", "success_task_b.png", "table.csv", "table.md"]
    assert "**task_a**" in (s.out / "table.md").read_text()
    assert (s.out / "success_task_a.png").read_bytes().startswith(PNG)


def test_bench_report_only_rebuilds_the_table_of_the_named_trials(tmp_path: Path):
    task = TASKS / "plate_transport.yaml"
    s = settings(tmp_path, tasks=[TaskRef.of(task)], trials=2)
    run_sweep(s, InlineExecutor(), trial_fn=fake_trial, trials=plan_trials(s))
    runner = CliRunner()
    args = ["bench", str(task), "--planners", "mosaic,options", "--trials", "2",
            "--time-limit", "30", "--max-evaluations", "200", "--out", str(s.out),
            "--report-only"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "**plate_transport** (time limit 30 s, 2 trials per planner)" in result.output
    assert (s.out / "table.md").exists() and (s.out / "success_plate_transport.png").exists()
    other = runner.invoke(app, [*args[:6], "--time-limit", "60", "--out", str(s.out),
                                "--report-only"])
    assert other.exit_code == 1 and "none of these trials" in other.output


def test_bench_usage_errors(tmp_path: Path):
    runner = CliRunner()
    missing = runner.invoke(app, ["bench", str(tmp_path / "nope.yaml"), "--out", str(tmp_path)])
    assert missing.exit_code == 2
    unknown = runner.invoke(app, ["bench", str(TASKS / "plate_transport.yaml"), "--planners",
                                  "mosiac", "--out", str(tmp_path), "--report-only"])
    assert unknown.exit_code == 1 and "did you mean 'mosaic'" in unknown.output


def test_the_cli_defaults_are_the_librarys():
    params = inspect.signature(bench).parameters
    defaults = SweepSettings(tasks=[], out=Path("x"))
    assert params["planners"].default == ",".join(defaults.planners)
    assert params["trials"].default == defaults.trials
    assert params["time_limit"].default == defaults.time_limit_s


SMALL = TASKS.parent / "tests" / "data" / "plate_at_edge.yaml"


@pytest.mark.slow
def test_bench_runs_real_trials_in_a_process_pool_and_resumes(tmp_path: Path):
    runner = CliRunner()
    args = ["bench", str(SMALL), "--planners", "mosaic", "--trials", "1", "--time-limit", "60",
            "--out", str(tmp_path)]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    assert "ran 1 trials (0 already done, 0 crashed)" in first.output
    [record] = load_records(tmp_path / RAW_FILE)
    assert record["success"] and record["plan"] == ["pick", "transport"]
    assert record["pid"] != os.getpid()  # it ran in a worker process
    again = runner.invoke(app, args)
    assert again.exit_code == 0 and "nothing to run: all 1 trials are in" in again.output
    assert load_records(tmp_path / RAW_FILE) == [record]


def _bench(out: Path, *tasks: Path) -> subprocess.Popen[str]:
    """``mosaic bench`` of ``tasks`` (one seed, one worker) in a session of its own, so that
    a Ctrl-C sent to its group reaches the sweep and its workers as a terminal's does."""
    cmd = [sys.executable, "-m", "mosaic_spec.cli", "bench", *map(str, tasks), "--planners",
           "mosaic", "--trials", "1", "--workers", "1", "--time-limit", "60", "--out", str(out)]
    # A test process may ignore SIGINT (pytest-xdist's workers do), and an ignored signal
    # stays ignored across exec, so Python would not turn it into KeyboardInterrupt: while
    # the bench starts, SIGINT is caught here, which exec resets to the default.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, start_new_session=True)
    finally:
        signal.signal(signal.SIGINT, previous)


def _wait_for(condition, proc: subprocess.Popen[str], what: str) -> None:
    deadline = time.monotonic() + 120
    while not condition():
        assert proc.poll() is None, f"the bench ended before {what}: {proc.communicate()}"
        assert time.monotonic() < deadline, f"no {what} after 120 s"
        time.sleep(0.02)


def _worker_pids(parent: int) -> list[int]:
    """The sweep's spawned worker processes (not multiprocessing's resource tracker)."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(stat.read_text().rsplit(")", 1)[1].split()[1])
            cmdline = (stat.parent / "cmdline").read_bytes()
        except (OSError, ValueError, IndexError):
            continue  # gone meanwhile
        if ppid == parent and b"spawn_main" in cmdline:
            pids.append(int(stat.parent.name))
    return pids


def _interrupt(proc: subprocess.Popen[str]) -> str:
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, out + err
    assert "Traceback" not in err and "run the same command again to resume" in err, err
    return err


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_ctrl_c_while_the_workers_start_stops_the_sweep_cleanly(tmp_path: Path):
    # The moment a worker process exists, it is still starting Python and importing, before
    # its own SIGINT handler is in place: it must neither die with a traceback nor break
    # the sweep, which ends as interrupted with nothing run.
    proc = _bench(tmp_path, REPO / "tests" / "data" / "plate_at_edge.yaml")
    _wait_for(lambda: _worker_pids(proc.pid), proc, "worker process")
    _interrupt(proc)
    assert load_records(tmp_path / RAW_FILE) == []
    [run] = [json.loads(line) for line in (tmp_path / RUNS_FILE).read_text().splitlines()]
    assert run["interrupted"] and run["trials_run"] == 0


@pytest.mark.slow
def test_ctrl_c_during_a_trial_stops_the_sweep_and_saves_no_half_done_trial(tmp_path: Path):
    # The small task's trial is saved first; the unsolvable task's trial then runs until it
    # is stopped, so that the interrupt always comes while it is in progress.
    data = REPO / "tests" / "data"
    proc = _bench(tmp_path, data / "plate_at_edge.yaml", data / "unsolvable.yaml")
    _wait_for(lambda: load_records(tmp_path / RAW_FILE), proc, "first trial saved")
    _interrupt(proc)
    [saved] = load_records(tmp_path / RAW_FILE)
    assert saved["task"] == "plate_at_edge" and not saved["interrupted"]
    [run] = [json.loads(line) for line in (tmp_path / RUNS_FILE).read_text().splitlines()]
    assert run["interrupted"] and run["trials_run"] == 1


def test_the_tables_in_docs_results_come_from_the_committed_raw_results():
    doc = (TASKS.parent / "docs" / "results.md").read_text()
    folders = sorted((TASKS.parent / "docs" / "results").glob("*/raw.jsonl"))
    assert folders, "docs/results/ holds no raw results"
    for raw in folders:
        table = render_markdown(summarise(load_records(raw)))
        rows = [line for line in table.splitlines() if line.startswith("| ")]
        missing = [line for line in rows if line not in doc]
        assert not missing, f"{raw.parent.name}: docs/results.md lacks {missing}"
