"""Skills as Options (Konidaris and Barto 2009): sequential forward chaining from the start.

Every skill is an option that runs from the current world state:

* a generator runs from the current state (``start=state``);
* a connector runs toward the goal, or toward a *subgoal*: the start state of an island
  that a generator proposed (a generator call with ``start=None``). Reaching a subgoal
  is followed by the generator that proposed it, re-run from the reached state with
  its parameters: the subgoal was where that generator works.

An episode starts at the task's start, picks an applicable option at random
(connectors whose precheck refuses a target are not applicable), executes it,
and goes on from where it ended, up to ``max_depth`` options; a failed option ends
the episode and the next one restarts from the start. Reaching the goal ends the
episode with a candidate plan, which counts only once it passes the end-to-end
replay (``evaluator.verify``). Nothing here looks ahead: a push to where a pick will
work happens only if a proposed subgoal is such a place and the random choice takes
it, which is why this baseline degrades when the task needs non-obvious steps.

With ``workers > 1``, that many episodes run in lockstep: each proposes its next
call, the calls are evaluated together, and the results are folded in episode
order, so a seed gives the same search whatever the timing.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from pydantic import Field

from mosaic_spec.planners.base import (
    Budget,
    Evaluator,
    Planner,
    PlannerOptions,
    PlanResult,
    PlanStep,
    Problem,
    Progress,
    ProgressCallback,
    SkillCall,
    SolveStopped,
)
from mosaic_spec.planners.budget import Clock, finish, finish_stopped
from mosaic_spec.planners.graph import same_state
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId, SkillResult, Target
from mosaic_spec.state import WorldState

__all__ = ["SkillsAsOptions", "SkillsAsOptionsOptions"]


class SkillsAsOptionsOptions(PlannerOptions):
    """Options of the ``options`` planner."""

    max_depth: int = Field(6, ge=1)
    """Options per episode before it restarts from the start. The paper's longest plans
    (scenario (c): rearrange, push, pick, transport) have four steps, plus two to spare."""
    goal_bias: float = Field(0.5, ge=0, le=1)
    """Probability of taking a connector toward the goal when one is applicable, rather
    than choosing uniformly among all applicable options."""
    subgoals_per_episode: int = Field(1, ge=0)
    """Island proposals per generator at the start of each episode; their start states
    are the subgoals connectors may target."""
    max_subgoals: int = Field(20, ge=1)
    """Subgoals kept (the most recent ones), so that the choice among them stays cheap."""
    max_verifications: int = Field(5, ge=1)
    """Give up after this many candidate plans fail the end-to-end replay."""


@dataclass(frozen=True)
class _Subgoal:
    """A proposed island: where its generator starts, and how to re-run it."""

    state: WorldState
    skill: SkillId
    theta: dict[str, float]


@dataclass(eq=False)  # episodes are told apart by identity
class _Episode:
    """One forward chain from the start."""

    state: WorldState
    steps: list[PlanStep] = field(default_factory=list)
    proposals: deque[SkillId] = field(default_factory=deque)  # generators still to propose
    follow: _Subgoal | None = None  # the generator to run after reaching its subgoal


@dataclass
class _Pending:
    """A call an episode made, and what it was for."""

    episode: _Episode
    call: SkillCall
    kind: str  # "propose", "generator", "connector"
    subgoal: _Subgoal | None = None


@PLANNERS.register("options")
class SkillsAsOptions(Planner[SkillsAsOptionsOptions]):
    """Skills as Options: random forward chaining of skills, restarting on failure."""

    Options: ClassVar[type[PlannerOptions]] = SkillsAsOptionsOptions

    def solve(self, problem: Problem, evaluator: Evaluator, budget: Budget,
              rng: np.random.Generator,
              progress: ProgressCallback | None = None) -> PlanResult:
        """Run episodes until one reaches the goal and passes the replay, or the budget ends."""
        clock = Clock(evaluator, budget, problem.start)
        options = self.options
        search = _Search(problem, options, rng)
        if problem.goal.holds(problem.start):
            verification = evaluator.verify([])
            if verification.ok:
                return finish(evaluator, clock, solved=True, message="solved", steps=[],
                              verification=verification)
        episodes = [search.new_episode() for _ in range(max(1, evaluator.workers))]
        message = "time limit reached"
        try:
            while True:
                spent = clock.spent()
                if spent is not None:
                    message = spent
                    break
                proposed = [(e, search.next_call(e)) for e in episodes]
                if all(p is None and not e.steps for e, p in proposed):
                    # Fresh episodes with nothing to call: no generator, and no connector
                    # admits the goal from the start. Waiting cannot help.
                    return finish(evaluator, clock, solved=False,
                                  message="no option is applicable at the start")
                pending = [p for _, p in proposed if p is not None]
                for i, (_, p) in enumerate(proposed):
                    if p is None:
                        episodes[i] = search.new_episode()  # a dead end: restart it
                if not pending:
                    continue
                results = clock.run([p.call for p in pending])
                for p, result in zip(pending, results, strict=False):
                    done = search.fold(p, result)
                    if done is None:
                        continue
                    index = episodes.index(p.episode)
                    episodes[index] = search.new_episode()
                    if done:
                        verification = evaluator.verify(p.episode.steps)
                        if verification.ok:
                            return finish(evaluator, clock, solved=True, message="solved",
                                          steps=p.episode.steps, verification=verification)
                        evaluator.stats.verification_failures.append(verification.message)
                        if len(evaluator.stats.verification_failures) >= (
                                options.max_verifications):
                            return finish(evaluator, clock, solved=False,
                                          message="too many candidate plans failed the "
                                                  "end-to-end replay")
                if progress is not None:
                    progress(Progress(clock.elapsed(), len(search.subgoals), 0,
                                      evaluator.stats.evaluations, search.success_rates(),
                                      None))
        except SolveStopped as stop:  # a skill raised; an interrupt is the clock's token
            return finish_stopped(evaluator, clock, stop)
        return finish(evaluator, clock, solved=False, message=message)


class _Search:
    """The state shared by a solve's episodes: the subgoal pool and the option choice."""

    def __init__(self, problem: Problem, options: SkillsAsOptionsOptions,
                 rng: np.random.Generator) -> None:
        self.problem = problem
        self.options = options
        self.rng = rng
        self.generators = [n for n, s in problem.skills.items() if "generator" in s.roles]
        self.connectors = [n for n, s in problem.skills.items() if "connector" in s.roles]
        self.subgoals: deque[_Subgoal] = deque(maxlen=options.max_subgoals)
        self.tries: dict[SkillId, list[int]] = {}

    def _seed(self) -> int:
        return int(self.rng.integers(2**31 - 1))

    def new_episode(self) -> _Episode:
        """An episode at the start, with its island proposals queued."""
        queue = deque(g for _ in range(self.options.subgoals_per_episode)
                      for g in self.generators)
        return _Episode(self.problem.start, proposals=queue)

    def _admits(self, skill: SkillId, start: WorldState, target: Target) -> bool:
        return self.problem.skills[skill].precheck(start, target) is None

    def next_call(self, episode: _Episode) -> _Pending | None:
        """The episode's next call, or None at a dead end (no applicable option)."""
        skills = self.problem.skills
        if episode.proposals:
            name = episode.proposals.popleft()
            theta = skills[name].sample_theta(self.rng)
            return _Pending(episode, SkillCall(name, "generator", None, None, theta,
                                               self._seed()), "propose")
        s = episode.state
        if episode.follow is not None:
            sub, episode.follow = episode.follow, None
            return _Pending(episode, SkillCall(sub.skill, "generator", s, None, sub.theta,
                                               self._seed()), "generator")
        goal = self.problem.goal
        to_goal = [c for c in self.connectors if self._admits(c, s, goal)]
        if to_goal and self.rng.uniform() < self.options.goal_bias:
            choice: tuple[SkillId, str, _Subgoal | None] = (
                to_goal[int(self.rng.integers(len(to_goal)))], "goal", None)
        else:
            menu: list[tuple[SkillId, str, list[_Subgoal]]] = [
                (g, "generator", []) for g in self.generators]
            menu += [(c, "goal", []) for c in to_goal]
            for c in self.connectors:
                targets = [t for t in self.subgoals
                           if not same_state(t.state, s) and self._admits(c, s, t.state)]
                if targets:
                    menu.append((c, "subgoal", targets))
            if not menu:
                return None
            name, mode, targets = menu[int(self.rng.integers(len(menu)))]
            choice = (name, mode, targets[int(self.rng.integers(len(targets)))]
                      if targets else None)
        name, mode, subgoal = choice
        theta = skills[name].sample_theta(self.rng)
        if mode == "generator":
            return _Pending(episode, SkillCall(name, "generator", s, None, theta, self._seed()),
                            "generator")
        target = None if subgoal is None else subgoal.state
        return _Pending(episode, SkillCall(name, "connector", s, target, theta, self._seed()),
                        "connector", subgoal)

    def fold(self, pending: _Pending, result: SkillResult) -> bool | None:
        """Apply a result to its episode.

        Returns:
            None while the episode goes on; True when it reached the goal (a candidate plan
            in ``pending.episode.steps``); False when it ended without reaching it.
        """
        episode, call = pending.episode, pending.call
        counts = self.tries.setdefault(call.skill, [0, 0])
        counts[0] += 1
        counts[1] += int(result.ok)
        if pending.kind == "propose":
            if result.ok:
                self.subgoals.append(_Subgoal(result.start, call.skill, dict(result.theta)))
            return None
        if not result.ok or result.end is None:
            return False
        episode.steps.append(PlanStep(call.skill, call.role, result, call.target))
        episode.state = result.end
        if self.problem.goal.holds(result.end):
            return True
        if pending.subgoal is not None:
            episode.follow = pending.subgoal
        if len(episode.steps) >= self.options.max_depth:
            return False
        return None

    def success_rates(self) -> dict[str, float]:
        """Successes per call of each skill, for the live display."""
        return {str(k): v[1] / v[0] for k, v in self.tries.items() if v[0]}
