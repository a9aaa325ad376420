"""A sweep survives its faults: a killed worker is replaced and its trial retried once,
then recorded as crashed; workers end when the sweep's process is killed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from mosaic_spec.bench.sweep import RAW_FILE, SweepSettings, load_records, plan_trials, run_sweep
from mosaic_spec.runtime.executors import ProcessExecutor
from mosaic_spec.runtime.task import TaskRef

from .fakes import fake_name, killing_trial


def test_a_killed_worker_is_replaced_and_its_trial_retried_once(tmp_path: Path):
    settings = SweepSettings([TaskRef.of(tmp_path / "fake_push_first.yaml")], tmp_path / "out",
                             planners=("mosaic",), trials=4, time_limit_s=30.0,
                             max_evaluations=200)
    with ProcessExecutor(2) as pool:
        summary = run_sweep(settings, pool, trial_fn=killing_trial,
                            trials=plan_trials(settings, names=fake_name))
    assert not summary.interrupted and summary.stopped is None
    assert summary.run == 4 and summary.errors == 1
    by_seed = {r["seed"]: r for r in load_records(settings.out / RAW_FILE)}
    assert sorted(by_seed) == [0, 1, 2, 3]
    assert "crashed: its worker process died" in by_seed[1]["error"]
    assert "lost 2 times" in by_seed[1]["error"]
    assert by_seed[2]["success"] and by_seed[2]["error"] is None  # the retry succeeded
    assert by_seed[0]["success"] and by_seed[3]["success"]


_PARENT = """
import sys, time
from mosaic_spec.runtime.executors import ProcessExecutor
if __name__ == "__main__":
    pool = ProcessExecutor(2)
    pool.map(abs, [1, 2, 3, 4])  # the workers are up
    print(" ".join(str(p) for p in pool._pool._processes), flush=True)
    time.sleep(600)
"""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie still answers kill(0); it is gone for our purpose.
    stat = Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().split()[2] != "Z"


def test_workers_end_when_their_parent_is_killed(tmp_path: Path):
    script = tmp_path / "parent.py"
    script.write_text(_PARENT)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    parent = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                              cwd=tmp_path, env=env)
    assert parent.stdout is not None
    workers = [int(p) for p in parent.stdout.readline().split()]
    assert len(workers) == 2 and all(_alive(p) for p in workers)
    parent.send_signal(signal.SIGKILL)
    parent.wait(timeout=10)
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(_alive(p) for p in workers), json.dumps(workers)
