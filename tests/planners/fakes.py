"""A fake problem on a line, for planner tests without Drake.

The plate sits at x = 0. It can be picked only at x >= 1 ("the edge"), and
the goal is the plate at x >= 5, not held. Push moves it along the table up to
x = 1.2; Pick grasps it where it lies; Transport carries a held plate to x = 5.
So every solution needs the non-obvious push first, as in scenario (a).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mosaic_spec.planners.base import Budget, SkillCall, StopToken, Verification
from mosaic_spec.planners.stats import Stats
from mosaic_spec.reasons import Reason
from mosaic_spec.results import SkillId, SkillResult, ThetaRange, ThetaSpace
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

Q = np.zeros(1)


def state(x: float, grasped: bool = False) -> WorldState:
    return WorldState(Q, Q, {"plate": np.array([x, 0, 0, 1, 0, 0, 0])},
                      "plate" if grasped else None)


def _traj() -> JointTrajectory:
    return JointTrajectory(np.array([0.0, 1.0]), np.zeros((2, 2)), 1)


def ok(skill: str, start: WorldState, end: WorldState, theta: dict[str, float]) -> SkillResult:
    return SkillResult(skill=skill, ok=True, reason=None, start=start, end=end,
                       trajectory=_traj(), cost=1.0, theta=theta)


def fail(skill: str, start: WorldState, reason: Reason, theta: dict[str, float]) -> SkillResult:
    return SkillResult.failure(skill, reason, "fake failure", start, theta)


@dataclass
class FakeSkill:
    name: str
    roles: tuple[str, ...]

    def sample_theta(self, rng: np.random.Generator) -> dict[str, float]:
        return {"x": float(rng.uniform(0.8, 1.2))}

    def theta_space(self) -> ThetaSpace:
        return {"x": ThetaRange(0.8, 1.2)}

    def precheck(self, start: WorldState, target: Any) -> tuple[Reason, str] | None:
        held = start.grasped is not None
        if self.name == "transport" and (not held or isinstance(target, WorldState)):
            return Reason.NOT_APPLICABLE, "transport needs a held plate and a condition"
        if self.name == "push" and (held or not isinstance(target, WorldState)
                                    or target.grasped is not None):
            return Reason.NOT_APPLICABLE, "push needs a free plate and a state"
        return None


def run(call: SkillCall, start_state: WorldState) -> SkillResult:
    x = float(call.theta["x"])
    if call.skill == SkillId("pick"):
        s = call.start or state(x)
        px = s.position("plate")[0]
        if px < 1.0 or s.grasped:
            return fail("pick", s, Reason.NOT_APPLICABLE, call.theta)
        return ok("pick", s, state(px, grasped=True), call.theta)
    assert call.start is not None
    if call.skill == SkillId("push"):
        target = call.target
        assert target is not None
        tx = target.position("plate")[0]
        if tx > 1.2:
            return fail("push", call.start, Reason.TARGET_MISSED, call.theta)
        return ok("push", call.start, state(tx), call.theta)
    if call.skill == SkillId("transport"):
        if call.start.grasped is None:
            return fail("transport", call.start, Reason.NOT_APPLICABLE, call.theta)
        if call.target is not None:
            return fail("transport", call.start, Reason.TARGET_MISSED, call.theta)
        return ok("transport", call.start, state(5.0), call.theta)
    raise AssertionError(call.skill)


@dataclass
class FakeProblem:
    skills: dict[SkillId, FakeSkill] = field(default_factory=lambda: {
        SkillId("push"): FakeSkill("push", ("connector",)),
        SkillId("pick"): FakeSkill("pick", ("generator",)),
        SkillId("transport"): FakeSkill("transport", ("connector",)),
    })
    start: WorldState = field(default_factory=lambda: state(0.0))
    goal: CompiledCondition = field(default_factory=lambda: CompiledCondition(
        lambda s: s.position("plate")[0] >= 5.0 and s.grasped is None,
        lambda s: max(0.0, 5.0 - s.position("plate")[0]) + (s.grasped is not None),
        "plate at x >= 5"))


@dataclass
class FakeEvaluator:
    """The evaluator interface planners use: evaluate, verify, stats, workers; ``problem``
    is the fake problem it evaluates calls of. With ``stop_after``, it trips ``stop`` once
    that many calls have run, as Ctrl-C would (give the planner :meth:`budget`)."""

    workers: int = 1
    stop_after: int | None = None
    stop: StopToken = field(default_factory=StopToken)
    stats: Stats = field(default_factory=Stats)
    calls: list[SkillCall] = field(default_factory=list)
    problem: FakeProblem = field(default_factory=FakeProblem)
    window: list[SkillCall] = field(default_factory=list)

    def budget(self, time_limit_s: float = 30.0, max_evaluations: int | None = 300) -> Budget:
        """A budget whose stop token is the one this evaluator trips."""
        return Budget(time_limit_s, max_evaluations, self.stop)

    def evaluate(self, calls: list[SkillCall]) -> list[SkillResult]:
        self.calls.extend(calls)
        results = [run(c, self.problem.start) for c in calls]
        for r in results:
            self.stats.record(r)
        if self.stop_after is not None and len(self.calls) >= self.stop_after:
            self.stop.stop()
        return results

    @property
    def in_flight(self) -> int:
        return len(self.window)

    def submit(self, call: SkillCall) -> None:
        assert len(self.window) < self.workers, "a planner overfilled the window"
        self.window.append(call)

    def next_result(self, deadline: float | None = None) -> tuple[SkillCall, SkillResult]:
        call = self.window.pop(0)
        return call, self.evaluate([call])[0]

    def abandon(self) -> None:
        self.window.clear()

    def verify(self, steps: list[Any]) -> Verification:
        self.stats.verifications += 1
        s = self.problem.start
        for step in steps:
            s = step.result.end
        holds = self.problem.goal.holds(s)
        return Verification(holds, "" if holds else "goal fails", s,
                            self.problem.goal.distance(s))
