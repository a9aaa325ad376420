"""The four baselines on the fake push-first world (no Drake): same interface, exact chains,
verified plans, determinism, budgets and interrupts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from pydantic import ValidationError

from mosaic_spec.planners.base import Budget, Verification
from mosaic_spec.planners.graph import SkillGraph, same_state
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId

from .fakes import FakeEvaluator, FakeProblem, state

BASELINES = ["roadmap", "incremental_roadmap", "options", "cem"]


def solve(name: str, seed: int = 0, budget: Budget | None = None, options: dict | None = None,
          evaluator: FakeEvaluator | None = None):
    cls = PLANNERS.get(name)
    evaluator = evaluator or FakeEvaluator()
    planner = cls(cls.Options.model_validate(options or {}))
    result = planner.solve(evaluator.problem, evaluator,
                           budget or evaluator.budget(),
                           np.random.default_rng(seed))
    return result, evaluator


def trace(evaluator: FakeEvaluator) -> list[tuple]:
    """Every call made, as comparable data."""
    return [(c.skill, c.role, None if c.start is None else c.start.position("plate")[0],
             c.seed, tuple(sorted(c.theta.items()))) for c in evaluator.calls]


def test_every_planner_of_table_1_is_registered():
    assert set(PLANNERS.names()) >= {"mosaic", *BASELINES}
    for name in BASELINES:
        with pytest.raises(ValidationError):
            PLANNERS.get(name).Options.model_validate({"no_such_option": 1})


@pytest.mark.parametrize("name", BASELINES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_baselines_solve_the_push_first_world_with_an_exact_verified_chain(name, seed):
    result, evaluator = solve(name, seed)
    assert result.solved, result.message
    assert [str(s.skill) for s in result.steps] == ["push", "pick", "transport"]
    assert result.verification is not None and result.verification.ok
    assert evaluator.stats.verifications >= 1
    # Exact chaining: each step starts where the previous one ended, the first at the start.
    previous = FakeProblem().start
    for step in result.steps:
        assert same_state(step.result.start, previous), (name, step.skill)
        previous = step.result.end
    assert result.stats.wall_time_s > 0 and result.stats.evaluations == len(evaluator.calls)


@pytest.mark.parametrize("name", BASELINES)
def test_the_same_seed_gives_the_same_search(name):
    a, ev_a = solve(name, seed=5)
    b, ev_b = solve(name, seed=5)
    assert trace(ev_a) == trace(ev_b)
    assert [s.result.theta for s in a.steps] == [s.result.theta for s in b.steps]
    _, ev_c = solve(name, seed=6)
    assert trace(ev_c) != trace(ev_a)


@pytest.mark.parametrize("name", BASELINES)
def test_two_workers_batch_deterministically(name):
    a, ev_a = solve(name, seed=1, evaluator=FakeEvaluator(workers=2))
    b, ev_b = solve(name, seed=1, evaluator=FakeEvaluator(workers=2))
    assert a.solved and b.solved and trace(ev_a) == trace(ev_b)


@pytest.mark.parametrize("name", BASELINES)
def test_the_evaluation_budget_is_never_exceeded(name):
    result, evaluator = solve(name, budget=Budget(30.0, max_evaluations=2))
    assert not result.solved and result.message == "evaluation budget spent"
    assert len(evaluator.calls) <= 2


@pytest.mark.parametrize("name", BASELINES)
def test_an_interrupt_returns_a_partial_result(name):
    # The stop token, tripped after the second call: the planner makes no third.
    result, evaluator = solve(name, evaluator=FakeEvaluator(stop_after=2))
    assert result.interrupted and not result.solved and result.steps == []
    assert result.stats.evaluations == 2 and len(evaluator.calls) == 2
    assert result.message == "interrupted"


@dataclass
class FlakyVerifier(FakeEvaluator):
    """The first ``failures`` replays fail, as if a step did not reproduce."""

    failures: int = 1

    def verify(self, steps):
        self.stats.verifications += 1
        if self.failures > 0:
            self.failures -= 1
            return Verification(False, "replay diverged", None, 1.0, weak_link=0)
        return super().verify(steps)


@pytest.mark.parametrize("name", BASELINES)
def test_a_failed_replay_is_recorded_and_the_search_goes_on(name):
    result, evaluator = solve(name, evaluator=FlakyVerifier(failures=1))
    assert result.solved, result.message
    assert result.stats.verification_failures == ["replay diverged"]
    assert evaluator.stats.verifications >= 2


@pytest.mark.parametrize("name", BASELINES)
def test_too_many_failed_replays_end_the_search(name):
    result, _ = solve(name, evaluator=FlakyVerifier(failures=99),
                      options={"max_verifications": 2})
    assert not result.solved and "end-to-end replay" in result.message
    assert len(result.stats.verification_failures) == 2


def test_the_batch_roadmap_samples_its_whole_batch_before_searching():
    result, evaluator = solve("roadmap", options={"nodes_per_generator": 4})
    islands = [c for c in evaluator.calls if c.role == "generator" and c.start is None]
    assert len(islands) == 4  # one batch sufficed, and all of it was sampled
    first_connector = next(i for i, c in enumerate(evaluator.calls) if c.role == "connector")
    assert first_connector == 4
    assert isinstance(result.graph, SkillGraph)
    assert result.graph.to_json()["nodes"][0]["key"] == "start"


def test_the_incremental_roadmap_stops_as_soon_as_a_path_exists():
    batch, ev_batch = solve("roadmap", seed=3)
    online, ev_online = solve("incremental_roadmap", seed=3)
    assert batch.solved and online.solved
    assert len(ev_online.calls) < len(ev_batch.calls)


def test_cem_keeps_parameters_inside_the_skills_ranges():
    for seed in range(4):
        _, evaluator = solve("cem", seed=seed)
        xs = [c.theta["x"] for c in evaluator.calls]
        assert min(xs) >= 0.8 - 1e-12 and max(xs) <= 1.2 + 1e-12


def test_options_reports_a_library_with_nothing_applicable():
    world = FakeProblem()
    del world.skills[SkillId("pick")]  # no generator, and transport cannot start without a grasp
    result, evaluator = solve("options", evaluator=FakeEvaluator(problem=world))
    assert not result.solved and result.message == "no option is applicable at the start"
    assert evaluator.calls == []


def test_a_start_that_already_satisfies_the_goal_is_an_empty_plan():
    for name in BASELINES:
        world = FakeProblem(start=state(6.0))
        result, evaluator = solve(name, evaluator=FakeEvaluator(problem=world))
        assert result.solved and result.steps == [] and evaluator.calls == []
