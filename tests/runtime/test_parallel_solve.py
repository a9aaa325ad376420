"""One solve on several workers: the sliding window is deterministic, Ray gives the local
plan, and the deadline holds with calls in flight."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

from mosaic_spec.planners.base import PlanResult
from mosaic_spec.runtime.executors import Executor
from mosaic_spec.runtime.solve import SolveSettings, make_executor, solve
from mosaic_spec.runtime.task import TaskRef

from ..conftest import REPO, TASKS

pytestmark = pytest.mark.slow

SCENARIO_A = TaskRef.of(TASKS / "plate_transport.yaml")
UNSOLVABLE = TaskRef.of(REPO / "tests" / "data" / "unsolvable.yaml")
# The evaluation budget binds, not the time limit, so that no outcome depends on how
# loaded the machine is.
BUDGET = SolveSettings(seed=3, time_limit_s=900.0, max_evaluations=5, workers=2)


def fingerprint(result: PlanResult) -> tuple:
    """What must not depend on timing: the steps, their parameters, and the calls made."""
    steps = tuple((s.skill, s.role, tuple(sorted(s.result.theta.items()))) for s in result.steps)
    calls = tuple(sorted((k, v.calls, v.successes) for k, v in result.stats.per_skill.items()))
    return result.solved, steps, calls


def solve_with(settings: SolveSettings, ref: TaskRef = SCENARIO_A) -> PlanResult:
    with make_executor(ref, settings.workers, settings.executor) as executor:
        result, _ = solve(ref, settings, executor=executor)
    return result


@pytest.fixture(scope="module")
def local_pool() -> Iterator[Executor]:
    """Two local worker processes with scenario (a) compiled, shared by the solves here."""
    with make_executor(SCENARIO_A, BUDGET.workers) as executor:
        yield executor


@pytest.fixture(scope="module")
def local_plan(local_pool: Executor) -> PlanResult:
    """One two-worker solve on local processes, which the other runs are compared with."""
    result, _ = solve(SCENARIO_A, BUDGET, executor=local_pool)
    return result


def test_two_workers_give_the_same_plan_twice(local_plan: PlanResult, local_pool: Executor):
    # The same workers again, warm from the first solve, so their calls take other times:
    # the plan must not depend on when each call comes back.
    again, _ = solve(SCENARIO_A, BUDGET, executor=local_pool)
    assert local_plan.stats.evaluations == again.stats.evaluations <= 5
    assert fingerprint(local_plan) == fingerprint(again)


# Ray's executor inside one solve; the default run covers Ray through the sweep's tests.
@pytest.mark.long
def test_ray_actors_give_the_local_plan(local_plan: PlanResult):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = solve_with(SolveSettings(**{**BUDGET.__dict__, "executor": "ray"}))
    finally:
        ray.shutdown()
    assert fingerprint(remote) == fingerprint(local_plan)


@pytest.mark.parametrize("workers", [1, 2])
def test_the_time_limit_holds_with_calls_in_flight(workers):
    settings = SolveSettings(time_limit_s=4.0, workers=workers)
    with make_executor(UNSOLVABLE, workers) as executor:
        t0 = time.perf_counter()
        result, _ = solve(UNSOLVABLE, settings, executor=executor)
        elapsed = time.perf_counter() - t0
    assert not result.solved and result.message == "time limit reached"
    assert elapsed < 4.0 + 5.0, f"the solve took {elapsed:.1f} s against a 4 s limit"
