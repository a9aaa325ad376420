"""A sweep on a local Ray instance that the tests start gives the local sweep's outcomes."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from mosaic_spec.bench.sweep import SweepSettings, plan_trials, record_key, run_sweep
from mosaic_spec.runtime.executors import InlineExecutor, ProcessExecutor
from mosaic_spec.runtime.task import TaskRef

from ..conftest import REPO
from .fakes import fake_name, fake_trial

ray = pytest.importorskip("ray")

from mosaic_spec.runtime.ray_executor import RayExecutor  # noqa: E402 - after the skip


@pytest.fixture(scope="module")
def local_ray():
    """A two-CPU Ray instance on this machine, for this module only."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def outcomes(records: list[dict]) -> dict:
    return {record_key(r): (r["solved"], r["plan_hash"], r["evaluations"], r["cost"])
            for r in records}


def test_a_ray_sweep_gives_the_local_outcome_of_every_trial(tmp_path: Path, local_ray):
    def settings(out: str) -> SweepSettings:
        return SweepSettings([TaskRef.of(tmp_path / "fake_push_first.yaml")], tmp_path / out,
                             trials=3, time_limit_s=30.0, max_evaluations=200)

    local = settings("local")
    local_summary = run_sweep(local, InlineExecutor(), trial_fn=fake_trial,
                              trials=plan_trials(local, names=fake_name))
    remote = settings("ray")
    with RayExecutor(workers=2) as executor:
        assert executor.workers == 2 and os.getpid() not in executor.pids
        ray_summary = run_sweep(remote, executor, trial_fn=fake_trial,
                                trials=plan_trials(remote, names=fake_name),
                                executor_name="ray")
    assert ray_summary.run == local_summary.run == 15  # five planners, three seeds
    assert outcomes(ray_summary.records) == outcomes(local_summary.records)
    assert {r["pid"] for r in ray_summary.records} <= set(executor.pids)
    # The Ray instance was the caller's: closing the executor leaves it running.
    assert ray.is_initialized()


# Long (28 s): the default run keeps Ray through the sweep of fake trials above.
@pytest.mark.slow
@pytest.mark.long
def test_a_ray_sweep_of_a_real_task_matches_a_local_process_pool(tmp_path: Path, local_ray):
    ref = TaskRef.of(REPO / "tests" / "data" / "plate_at_edge.yaml")

    def settings(out: str) -> SweepSettings:
        # The evaluation budget binds, not the time limit, so that no outcome can depend on
        # how loaded the machine is (at 60 s, one trial timed out under load in one of the
        # two sweeps).
        return SweepSettings([ref], tmp_path / out, planners=("mosaic", "options"), trials=2,
                             time_limit_s=900.0, max_evaluations=30)

    with ProcessExecutor(2, warm=[ref]) as pool:
        local = run_sweep(settings("local"), pool)
    with RayExecutor(workers=2, warm=[ref]) as executor:
        remote = run_sweep(settings("ray"), executor, executor_name="ray")
    assert local.run == remote.run == 4 and local.errors == remote.errors == 0
    assert outcomes(remote.records) == outcomes(local.records)
    assert all(r["success"] for r in remote.records)
