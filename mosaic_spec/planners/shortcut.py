"""Plans without needless steps: a verified plan shortened, as motion planners shortcut paths.

A search returns the first chain that verifies, and a chain found by sampling carries
steps that do nothing for the goal (a push of a plate the goal only asks to stay on
the table; two pushes where one does). After a plan verifies, :func:`shortcut` tries,
in turn:

1. **truncating** it where the goal already holds (no call; one replay);
2. **dropping** one step that makes no more parts of the goal hold, the steps after it
   re-run from the world the shorter chain reaches (their own parameters; a connector
   aimed at a world state moves what it moved before and leaves the rest where the new
   chain has it), or reused as they are, with no call, where nothing they depend on
   differs (the arm, the held object, the objects they move);
3. **merging** two steps of one connector in a row on the same objects into one call,
   from the first's start to the second's end (two pushes into one).

Each change is kept only if its chain re-simulates end to end to the goal (the
evaluator's ``verify``, the same replay every solved plan passes) and costs less. No
call is started that the mean call so far would take past the solve's time limit. The
calls are counted in the solve's statistics like any other, and a connector's re-run
that its own precheck refuses fails without one (dropping the pick before a transport
asks the transport from where nothing is held). The plan's
validity never goes down, only its cost and length. Nothing here knows a skill or Drake.
"""

from __future__ import annotations

import time
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from mosaic_spec.planners.base import Evaluator, PlanStep, Problem, SkillCall
from mosaic_spec.planners.graph import MOVED_TOLERANCE_M, moved_objects, with_bystanders_of
from mosaic_spec.results import SkillResult
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState
from mosaic_spec.verification import Verification

__all__ = ["Shortening", "moved_objects", "prechecked", "shortcut"]

@dataclass(frozen=True)
class Shortening:
    """One change a shortcut kept.

    Attributes:
        kind: ``truncate``, ``drop`` or ``merge``.
        steps: The 1-based indices of the steps it removed or merged, in the plan before it.
        skills: Their skills.
        cost_before: The plan's cost before the change.
        cost_after: After it.
    """

    kind: str
    steps: tuple[int, ...]
    skills: tuple[str, ...]
    cost_before: float
    cost_after: float

    def to_json(self) -> dict[str, object]:
        """JSON-ready dict."""
        return {"kind": self.kind, "steps": list(self.steps), "skills": list(self.skills),
                "cost_before": round(self.cost_before, 3),
                "cost_after": round(self.cost_after, 3)}

    def __str__(self) -> str:
        which = ", ".join(f"{i} ({s})" for i, s in zip(self.steps, self.skills, strict=True))
        return (f"{self.kind} step{'s' if len(self.steps) > 1 else ''} {which}: cost "
                f"{self.cost_before:.1f} -> {self.cost_after:.1f}")


def _cost(steps: Sequence[PlanStep]) -> float:
    return float(sum(s.result.cost for s in steps))


def _retarget(step: PlanStep, state: WorldState) -> WorldState | None:
    """Where a re-run connector step aims from ``state``: its goal (None) if it was aimed at
    the goal, else the world it reached, with the objects it did not move left where
    ``state`` has them."""
    if step.target is None:
        return None
    return with_bystanders_of(step.target, moved_objects(step.result.start, step.target),
                              state)


# A step is reused as it is when the chain hands it the arm within this of where it began
# (radians, or metres for a jaw), and what it moves within MOVED_TOLERANCE_M of where it
# was.
_SAME_JOINTS = 1e-3


def _reused(step: PlanStep, state: WorldState) -> PlanStep | None:
    """``step`` itself, moved to start from ``state``, when nothing it depends on differs
    there: the same arm and jaws, the same held object, and each object it moves where it
    was. Its trajectory is open loop and begins at that arm, so it runs as before; what it
    leaves alone stays where ``state`` has it (the replay says whether that is in its way).
    None when it must be re-run."""
    before = step.result.start
    if state.grasped != before.grasped:
        return None
    joints = np.concatenate([state.q_arm - before.q_arm, state.q_gripper - before.q_gripper])
    if joints.size and float(np.max(np.abs(joints))) > _SAME_JOINTS:
        return None
    moved = moved_objects(before, step.result.end)
    if any(float(np.linalg.norm(state.X_WO[n][:3] - before.X_WO[n][:3])) > MOVED_TOLERANCE_M
           for n in moved if n in state.X_WO and n in before.X_WO):
        return None
    end = step.result.end
    result = replace(step.result, start=state,
                     end=None if end is None else with_bystanders_of(end, moved, state))
    return PlanStep(step.skill, step.role, result, step.target)


def _rerun_call(step: PlanStep, state: WorldState, position: int) -> SkillCall:
    # A seed of the step's skill and place: the same plan is shortened the same way.
    seed = zlib.crc32(f"{step.skill}:{position}".encode())
    if step.role == "generator":
        return SkillCall(step.skill, "generator", state, None, step.result.theta, seed)
    return SkillCall(step.skill, "connector", state, _retarget(step, state), step.result.theta,
                     seed)


def _admit_all(call: SkillCall) -> bool:
    return True


@dataclass
class _Shortcutter:
    evaluator: Evaluator
    deadline: float
    calls_left: int
    admits: Callable[[SkillCall], bool] = _admit_all

    def _result(self, call: SkillCall) -> SkillResult | None:
        """The call's successful result; None if it failed or its precheck refused it
        (then without a call)."""
        if not self.admits(call):
            return None
        self.calls_left -= 1
        result = self.evaluator.evaluate([call])[0]
        return result if result.ok else None

    def _call_s(self) -> float:
        """The mean wall time of one call so far: what the next will likely take."""
        stats = self.evaluator.stats
        return stats.evaluation_wall_s / max(1, stats.evaluations)

    def out_of_budget(self) -> bool:
        """No call left, or too little time for one more and the replay after it: the
        shortcut must not take the solve past its time limit."""
        return (self.calls_left <= 0
                or time.perf_counter() + 2.0 * self._call_s() >= self.deadline)

    def rerun(self, start: WorldState, head: list[PlanStep], tail: Sequence[PlanStep]
              ) -> list[PlanStep] | None:
        """``head`` followed by every step of ``tail`` re-run from where the chain is (the
        plan's ``start`` before any step)."""
        steps = list(head)
        for step in tail:
            if self.out_of_budget():
                return None
            state = steps[-1].result.end if steps else start
            if state is None:
                return None
            same = _reused(step, state)
            if same is not None:  # no call: the step does not depend on what changed
                steps.append(same)
                continue
            call = _rerun_call(step, state, len(steps))
            result = self._result(call)
            if result is None:
                return None
            steps.append(PlanStep(step.skill, step.role, result, call.target))
        return steps

    def merged(self, first: PlanStep, second: PlanStep) -> PlanStep | None:
        """One call of the connector from ``first``'s start to ``second``'s end."""
        if self.out_of_budget() or second.result.end is None:
            return None
        target = second.result.end
        call = SkillCall(first.skill, "connector", first.result.start, target,
                         first.result.theta, 0)
        result = self._result(call)
        return None if result is None else PlanStep(first.skill, "connector", result, target)


def prechecked(problem: Problem) -> Callable[[SkillCall], bool]:
    """Whether a connector's precheck admits a call towards its target (the goal when the
    call names none). A generator's call is always admitted: a skill that plays both roles
    may write its precheck for targets alone (a rearrangement asked to reach the state it
    starts from has nothing to do), so a generator is not asked."""
    def admits(call: SkillCall) -> bool:
        if call.role != "connector" or call.start is None:
            return True
        target = problem.goal if call.target is None else call.target
        return problem.skills[call.skill].precheck(call.start, target) is None
    return admits


def _verified(evaluator: Evaluator, steps: list[PlanStep]) -> Verification | None:
    verification = evaluator.verify(steps)
    return verification if verification.ok else None


def _truncated(steps: list[PlanStep], holds_at: int | None) -> list[PlanStep] | None:
    return None if holds_at is None or holds_at >= len(steps) - 1 else steps[:holds_at + 1]


def _progressed(goal: CompiledCondition, step: PlanStep) -> bool:
    """Whether a step makes more parts of the goal hold than before it (such a step is
    kept: dropping it would leave its part to a later step that does not do it)."""
    if step.result.end is None:
        return False
    return sum(goal.part_holds(step.result.end)) > sum(goal.part_holds(step.result.start))


def shortcut(evaluator: Evaluator, steps: list[PlanStep], verification: Verification,
             goal: CompiledCondition, *, deadline: float, max_calls: int,
             admits: Callable[[SkillCall], bool] = _admit_all
             ) -> tuple[list[PlanStep], Verification, list[Shortening]]:
    """Shorten a verified plan (see the module docstring).

    Args:
        evaluator: Runs the re-run calls and the replays (both counted).
        steps: The verified plan.
        verification: Its replay.
        goal: The goal (``holds`` and ``part_holds``).
        deadline: Stop trying at this ``time.perf_counter`` time.
        max_calls: Stop after this many skill calls.
        admits: Whether a re-run call might work (the skill's precheck); one it refuses
            fails without a call.

    Returns:
        The plan kept, its replay, and the changes made, in order.
    """
    holds = goal.holds
    worker = _Shortcutter(evaluator, deadline, max_calls, admits)
    changes: list[Shortening] = []

    def keep(kind: str, removed: Sequence[int], candidate: list[PlanStep] | None) -> bool:
        nonlocal steps, verification
        if candidate is None or _cost(candidate) >= _cost(steps):
            return False
        checked = _verified(evaluator, candidate)
        if checked is None:
            return False
        changes.append(Shortening(kind, tuple(i + 1 for i in removed),
                                  tuple(str(steps[i].skill) for i in removed), _cost(steps),
                                  _cost(candidate)))
        steps, verification = candidate, checked
        return True

    holds_at = next((i for i, s in enumerate(steps) if s.result.end is not None
                     and holds(s.result.end)), None)
    keep("truncate", range(holds_at + 1 if holds_at is not None else 0, len(steps)),
         _truncated(steps, holds_at))
    start = steps[0].result.start
    i = 0
    while i < len(steps) and len(steps) > 1 and not worker.out_of_budget():
        if not _progressed(goal, steps[i]) and keep(
                "drop", [i], worker.rerun(start, steps[:i], steps[i + 1:])):
            continue  # the step now at i is tried next
        i += 1
    i = 0
    while i + 1 < len(steps) and not worker.out_of_budget():
        first, second = steps[i], steps[i + 1]
        same = (first.skill == second.skill and first.role == second.role == "connector"
                and moved_objects(first.result.start, first.result.end)
                == moved_objects(second.result.start, second.result.end))
        if same:
            one = worker.merged(first, second)
            candidate = None if one is None else worker.rerun(start, [*steps[:i], one],
                                                              steps[i + 2:])
            if keep("merge", [i, i + 1], candidate):
                continue
        i += 1
    return steps, verification, changes
