"""CEM (Rubinstein and Kroese 2004): receding-horizon cross-entropy over skill sequences.

From the current state, a distribution over sequences of ``horizon`` steps is
optimised by the cross-entropy method. A step is an action and its parameters:

* a generator run from the state it is in (``start=state``), with its theta;
* a connector toward the goal, with its theta;
* a connector toward a *subgoal*, the start of an island a generator proposed
  (``start=None``) at the beginning of the episode, followed by that generator re-run
  from the reached state with its parameters (the island is where it works).

The distribution is one categorical over actions per step, one categorical over the
subgoals per step, and for each (step, skill) a diagonal Gaussian over theta,
clipped to the range the skill's own ``sample_theta`` draws from (and rounded where
those draws are integers); before a Gaussian is fitted, theta comes from
``sample_theta``. Each iteration samples ``population`` sequences, rolls them out
sequentially from the current state (each step from the previous step's end; a
connector whose precheck refuses its target fails without a call), scores each by
the goal distance where it stopped plus ``failure_penalty`` if a step failed, and
refits to the ``elites`` best with ``smoothing``. After ``iterations`` iterations
the first step of the best sequence is committed (its result is exact: it ran
from the current state), the distribution shifts by one step, and the search goes
on from there: the receding horizon. A sequence that reaches the goal is a
candidate plan (committed steps plus its own) and counts only once it passes the
end-to-end replay. An episode restarts from the start after ``max_steps`` committed
steps or ``patience`` receding steps in which no first step succeeded.

Scoring by goal distance is what makes CEM weak on these tasks: a push toward the
table's edge does not bring the plate closer to the bin, so nothing rewards it
until a whole push-pick-transport sequence happens to succeed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from pydantic import Field

from mosaic_spec.planners.base import (
    Budget,
    Evaluator,
    Planner,
    PlannerOptions,
    PlannerSkill,
    PlanResult,
    PlanStep,
    Problem,
    Progress,
    ProgressCallback,
    SkillCall,
    SolveStopped,
)
from mosaic_spec.planners.budget import Clock, finish, finish_stopped
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId, SkillResult, Target
from mosaic_spec.state import WorldState

__all__ = ["Cem", "CemOptions"]


class CemOptions(PlannerOptions):
    """Options of the ``cem`` planner."""

    horizon: int = Field(3, ge=1)
    """Steps per sampled sequence. Three is scenario (a)'s push, pick, transport."""
    population: int = Field(10, ge=2)
    """Sequences sampled per iteration."""
    elites: int = Field(3, ge=1)
    """Best sequences the distribution is refitted to."""
    iterations: int = Field(2, ge=1)
    """CEM iterations per receding-horizon step. Each costs up to population x horizon
    skill calls (seconds each on real physics), hence few."""
    smoothing: float = Field(0.3, ge=0, lt=1)
    """Weight of the previous distribution in a refit, so that it never collapses at once."""
    min_std_fraction: float = Field(0.05, gt=0)
    """Least standard deviation of a fitted theta, as a fraction of its range."""
    failure_penalty: float = Field(1.0, ge=0)
    """Added to the score of a sequence a step of which failed."""
    subgoals: int = Field(4, ge=0)
    """Island proposals (generator calls with start=None) per episode, shared among the
    generators in turn; their starts are the subgoals connectors may target."""
    max_steps: int = Field(6, ge=1)
    """Committed steps after which an episode restarts from the start."""
    patience: int = Field(2, ge=1)
    """Receding steps in a row without a successful first step before a restart."""
    max_verifications: int = Field(5, ge=1)
    """Give up after this many candidate plans fail the end-to-end replay."""


@dataclass(frozen=True)
class _Action:
    skill: SkillId
    mode: str  # "generator", "goal", "subgoal"


@dataclass(frozen=True)
class _Subgoal:
    state: WorldState
    skill: SkillId
    theta: dict[str, float]


@dataclass(frozen=True)
class _Choice:
    """One sampled step: an action, its theta and, for a subgoal, which one."""

    action: int
    theta: dict[str, float]
    subgoal: int


@dataclass(eq=False)
class _Rollout:
    """One sampled sequence being executed."""

    choices: list[_Choice]
    state: WorldState
    steps: list[list[PlanStep]] = field(default_factory=list)  # per horizon step
    h: int = 0
    follow: _Subgoal | None = None
    failed: bool = False
    reached: bool = False
    finished: bool = False
    score: float = float("inf")

    @property
    def flat(self) -> list[PlanStep]:
        return [s for group in self.steps for s in group]


@dataclass
class _Distribution:
    """Per horizon step: action probabilities, subgoal probabilities, theta Gaussians."""

    actions: np.ndarray  # (horizon, n_actions)
    subgoals: np.ndarray  # (horizon, n_subgoals), empty columns when there are none
    theta: list[dict[SkillId, tuple[dict[str, float], dict[str, float]]]]  # mean, std by skill


@PLANNERS.register("cem")
class Cem(Planner[CemOptions]):
    """Receding-horizon cross-entropy optimisation over skill sequences and parameters."""

    Options: ClassVar[type[PlannerOptions]] = CemOptions

    def solve(self, problem: Problem, evaluator: Evaluator, budget: Budget,
              rng: np.random.Generator,
              progress: ProgressCallback | None = None) -> PlanResult:
        """Optimise, commit and re-plan until a candidate passes the replay or the budget ends."""
        clock = Clock(evaluator, budget, problem.start)
        if problem.goal.holds(problem.start):
            verification = evaluator.verify([])
            if verification.ok:
                return finish(evaluator, clock, solved=True, message="solved",
                              verification=verification)
        search = _Cem(problem, self.options, evaluator, clock, rng, progress)
        try:
            return search.run()
        except SolveStopped as stop:  # a skill raised; an interrupt is the clock's token
            return finish_stopped(evaluator, clock, stop)


class _Cem:
    """The state of one CEM solve."""

    def __init__(self, problem: Problem, options: CemOptions, evaluator: Evaluator,
                 clock: Clock, rng: np.random.Generator,
                 progress: ProgressCallback | None) -> None:
        self.problem, self.o, self.evaluator, self.clock = problem, options, evaluator, clock
        self.rng, self.progress = rng, progress
        self.generators = [n for n, s in problem.skills.items() if "generator" in s.roles]
        self.connectors = [n for n, s in problem.skills.items() if "connector" in s.roles]
        self.bounds = {name: self._bounds(skill) for name, skill in problem.skills.items()}
        self.pool: list[_Subgoal] = []
        self.actions: list[_Action] = []
        self.message = "time limit reached"

    # -- parameters -------------------------------------------------------------------------

    @staticmethod
    def _bounds(skill: PlannerSkill) -> dict[str, tuple[float, float, bool]]:
        """Range of each theta entry as the skill declares it, and whether it is an integer."""
        space = skill.theta_space()
        return {key: (r.low, r.high, r.integer) for key, r in sorted(space.items())}

    def _theta(self, skill: SkillId, fit: dict[SkillId, tuple[dict[str, float], dict[str, float]]]
               ) -> dict[str, float]:
        if skill not in fit:
            return dict(self.problem.skills[skill].sample_theta(self.rng))
        mean, std = fit[skill]
        theta = {}
        for key, (lo, hi, integer) in self.bounds[skill].items():
            value = float(np.clip(self.rng.normal(mean[key], std[key]), lo, hi))
            theta[key] = float(np.round(value)) if integer else value
        return theta

    def _seed(self) -> int:
        return int(self.rng.integers(2**31 - 1))

    # -- the distribution -------------------------------------------------------------------

    def _uniform(self, steps: int) -> _Distribution:
        n_a, n_s = len(self.actions), len(self.pool)
        return _Distribution(np.full((steps, n_a), 1.0 / n_a),
                             np.full((steps, n_s), 1.0 / n_s if n_s else 0.0),
                             [{} for _ in range(steps)])

    def _shift(self, dist: _Distribution) -> _Distribution:
        fresh = self._uniform(1)
        return _Distribution(np.vstack([dist.actions[1:], fresh.actions]),
                             np.vstack([dist.subgoals[1:], fresh.subgoals]),
                             [*dist.theta[1:], {}])

    def _sample(self, dist: _Distribution) -> list[_Choice]:
        choices = []
        for h in range(self.o.horizon):
            a = int(self.rng.choice(len(self.actions), p=dist.actions[h]))
            action = self.actions[a]
            sub = -1
            if action.mode == "subgoal":
                sub = int(self.rng.choice(len(self.pool), p=dist.subgoals[h]))
            choices.append(_Choice(a, self._theta(action.skill, dist.theta[h]), sub))
        return choices

    def _refit(self, dist: _Distribution, elites: list[_Rollout]) -> _Distribution:
        s = self.o.smoothing
        actions, subgoals = dist.actions.copy(), dist.subgoals.copy()
        theta = [dict(t) for t in dist.theta]
        for h in range(self.o.horizon):
            # Only elites whose step h succeeded say anything about it.
            used = [r.choices[h] for r in elites if len(r.steps) > h]
            if not used:
                continue
            counts = np.bincount([c.action for c in used], minlength=len(self.actions))
            actions[h] = s * actions[h] + (1 - s) * counts / counts.sum()
            subs = [c.subgoal for c in used if c.subgoal >= 0]
            if subs:
                sc = np.bincount(subs, minlength=len(self.pool))
                subgoals[h] = s * subgoals[h] + (1 - s) * sc / sc.sum()
            for skill in {self.actions[c.action].skill for c in used}:
                values = [c.theta for c in used if self.actions[c.action].skill == skill]
                mean, std = {}, {}
                for key, (lo, hi, _) in self.bounds[skill].items():
                    v = np.array([t[key] for t in values if key in t], dtype=float)
                    if v.size == 0:
                        v = np.array([0.5 * (lo + hi)])
                    floor = self.o.min_std_fraction * max(hi - lo, 1e-9)
                    m, d = float(v.mean()), max(float(v.std()), floor)
                    if skill in theta[h]:
                        old_m, old_d = theta[h][skill]
                        m, d = s * old_m[key] + (1 - s) * m, s * old_d[key] + (1 - s) * d
                    mean[key], std[key] = m, d
                theta[h][skill] = (mean, std)
        return _Distribution(actions, subgoals, theta)

    # -- rollouts ---------------------------------------------------------------------------

    def _next_call(self, r: _Rollout) -> SkillCall | None:
        """The rollout's next call; None when it has finished (or failed a precheck)."""
        if r.follow is not None:
            sub = r.follow
            return SkillCall(sub.skill, "generator", r.state, None, sub.theta, self._seed())
        if r.finished or r.h >= len(r.choices):
            r.finished = True
            return None
        choice = r.choices[r.h]
        action = self.actions[choice.action]
        if action.mode == "generator":
            return SkillCall(action.skill, "generator", r.state, None, choice.theta,
                             self._seed())
        target: Target = self.problem.goal if action.mode == "goal" else \
            self.pool[choice.subgoal].state
        if self.problem.skills[action.skill].precheck(r.state, target) is not None:
            r.failed = r.finished = True  # inapplicable: a failure that costs no call
            return None
        subgoal = None if action.mode == "goal" else self.pool[choice.subgoal].state
        return SkillCall(action.skill, "connector", r.state, subgoal, choice.theta,
                         self._seed())

    def _fold(self, r: _Rollout, call: SkillCall, result: SkillResult) -> None:
        if not result.ok or result.end is None:
            r.failed = r.finished = True
            r.follow = None
            return
        step = PlanStep(call.skill, call.role, result, call.target)
        if r.follow is not None:
            r.follow = None
            r.steps[-1].append(step)
        else:
            r.steps.append([step])
            choice = r.choices[r.h]
            if self.actions[choice.action].mode == "subgoal":
                r.follow = self.pool[choice.subgoal]
        r.state = result.end
        if r.follow is None:
            r.h += 1
            if self.problem.goal.holds(r.state):
                r.reached = r.finished = True

    def _roll_out(self, rollouts: list[_Rollout]) -> bool:
        """Execute rollouts in lockstep; False if the budget ran out first."""
        while True:
            pending = [(r, c) for r in rollouts if (c := self._next_call(r)) is not None]
            if not pending:
                return True
            results = self.clock.run([c for _, c in pending])
            for (r, c), result in zip(pending, results, strict=False):
                self._fold(r, c, result)
            if len(results) < len(pending):
                return False

    # -- the receding horizon ---------------------------------------------------------------

    def _propose(self) -> bool:
        """Fill the subgoal pool for a new episode; False if the budget ran out."""
        calls = [SkillCall(self.generators[i % len(self.generators)], "generator", None, None,
                           self.problem.skills[self.generators[i % len(self.generators)]]
                           .sample_theta(self.rng), self._seed())
                 for i in range(self.o.subgoals if self.generators else 0)]
        results = self.clock.run(calls)
        self.pool = [_Subgoal(r.start, c.skill, dict(r.theta))
                     for c, r in zip(calls, results, strict=False) if r.ok]
        self.actions = [_Action(g, "generator") for g in self.generators]
        self.actions += [_Action(c, "goal") for c in self.connectors]
        if self.pool:
            self.actions += [_Action(c, "subgoal") for c in self.connectors]
        return len(results) == len(calls)

    def _try_plans(self, committed: list[PlanStep], rollouts: list[_Rollout]
                   ) -> PlanResult | None:
        """Replay the rollouts that reached the goal, cheapest first; a result to return."""
        stats = self.evaluator.stats
        reached = sorted((r for r in rollouts if r.reached),
                         key=lambda r: sum(s.result.cost for s in r.flat))
        for r in reached:
            steps = committed + r.flat
            verification = self.evaluator.verify(steps)
            if verification.ok:
                return finish(self.evaluator, self.clock, solved=True, message="solved",
                              steps=steps, verification=verification)
            stats.verification_failures.append(verification.message)
            r.reached, r.failed = False, True
            r.score += self.o.failure_penalty
            if len(stats.verification_failures) >= self.o.max_verifications:
                return finish(self.evaluator, self.clock, solved=False,
                              message="too many candidate plans failed the end-to-end replay")
        return None

    def run(self) -> PlanResult:
        """Episodes of receding-horizon CEM until solved or out of budget."""
        while self.clock.spent() is None:
            if not self._propose():
                break
            if not self.actions:
                return finish(self.evaluator, self.clock, solved=False,
                              message="the skill library has no skills to sequence")
            outcome = self._episode()
            if outcome is not None:
                return outcome
        return finish(self.evaluator, self.clock, solved=False,
                      message=self.clock.spent() or self.message)

    def _episode(self) -> PlanResult | None:
        state: WorldState = self.problem.start
        committed: list[PlanStep] = []
        dist = self._uniform(self.o.horizon)
        stalls = 0
        while len(committed) < self.o.max_steps and stalls < self.o.patience:
            best: _Rollout | None = None
            for _ in range(self.o.iterations):
                rollouts = [_Rollout(self._sample(dist), state)
                            for _ in range(self.o.population)]
                complete = self._roll_out(rollouts)
                for r in rollouts:
                    r.score = self.problem.goal.distance(r.state) + (
                        self.o.failure_penalty if r.failed else 0.0)
                outcome = self._try_plans(committed, rollouts)
                if outcome is not None or not complete:
                    return outcome
                ranked = sorted(rollouts, key=lambda r: r.score)
                dist = self._refit(dist, ranked[:self.o.elites])
                first = [r for r in ranked if r.steps and len(r.steps[0]) ==
                         (2 if self.actions[r.choices[0].action].mode == "subgoal" else 1)]
                if first and (best is None or first[0].score < best.score):
                    best = first[0]
                if self.progress is not None:
                    self.progress(Progress(self.clock.elapsed(), len(self.pool), 0,
                                           self.evaluator.stats.evaluations, {},
                                           [str(s.skill) for s in committed]))
            if best is None:
                stalls += 1
                continue
            stalls = 0
            committed = committed + best.steps[0]
            end = best.steps[0][-1].result.end
            assert end is not None  # a successful step has simulated an end
            state = end
            dist = self._shift(dist)
        return None
