"""How a chain of steps stands against a goal: the one judgement of a replay.

A goal over several objects is met in parts (``CompiledCondition.parts``). Two rules
read the parts, and both rest on :func:`first_undone`, a part that held and no longer
does:

* while planning, a connection towards the goal is progress when it makes a part hold
  and undoes none (:func:`makes_progress`);
* after a replay, :func:`judge_replay` gives the verdict from the state the replay
  reached at each step's end (``Verification.step_ends``): a replay that ran and ends
  where the goal holds still fails when a step undid a part placed before it; one that
  did not run or misses the goal names its weak link, the first step whose replayed end
  strays from the end its own rollout promised.
"""

from __future__ import annotations

from collections.abc import Sequence

from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState, state_distance

__all__ = ["first_undone", "judge_replay", "makes_progress"]


def first_undone(before: Sequence[bool], after: Sequence[bool]) -> int | None:
    """The index of the first part that held ``before`` and does not ``after``; None if
    every part that held still does."""
    return next((i for i, (b, a) in enumerate(zip(before, after, strict=True)) if b and not a),
                None)


def makes_progress(goal: CompiledCondition, start: WorldState, end: WorldState) -> bool:
    """Whether a step from ``start`` to ``end`` is progress towards a goal over several
    parts: some part that did not hold now holds, and every part that held still does
    (an object already put where the goal wants it stays there)."""
    before, after = goal.part_holds(start), goal.part_holds(end)
    return first_undone(before, after) is None and sum(after) > sum(before)


def judge_replay(goal: CompiledCondition, *, ran: bool, message: str, end: WorldState,
                 step_ends: Sequence[WorldState | None],
                 promised_ends: Sequence[WorldState | None],
                 tolerance: float) -> tuple[str, int] | None:
    """Why a replayed chain fails, and the step to blame; None when it passes.

    Args:
        goal: The task's goal.
        ran: Whether the replay's simulation ran to its end cleanly.
        message: The simulation's own message when it did not.
        end: The replayed world at the end.
        step_ends: The replayed world at each step's end, first to last; None for a step
            the replay did not reach.
        promised_ends: The end each step's own rollout promised, in the same order.
        tolerance: A step whose replayed end is farther than this (``state_distance``)
            from its promised end is the weak link of a replay that misses the goal.

    Returns:
        The message and the index of the weak step, or None.
    """
    if ran and goal.holds(end):
        return _placed_then_undone(goal, step_ends, end)
    why = message or f"the goal does not hold after the replay (distance {goal.distance(end):.3f})"
    return why, _weak_link(step_ends, promised_ends, tolerance)


def _weak_link(step_ends: Sequence[WorldState | None],
               promised_ends: Sequence[WorldState | None], tolerance: float) -> int:
    """The first step whose replayed end is missing or farther than ``tolerance`` from its
    promised end; the last step when every one is near."""
    for i, (reached, promised) in enumerate(zip(step_ends, promised_ends, strict=True)):
        if promised is None or reached is None or state_distance(reached, promised) > tolerance:
            return i
    return len(step_ends) - 1


def _placed_then_undone(goal: CompiledCondition, step_ends: Sequence[WorldState | None],
                        end: WorldState) -> tuple[str, int] | None:
    """The first step that takes an object out of where the goal puts it after an earlier
    step had put it there, with the words for it; None if none does.

    The goal need only hold at the end, so a plan whose last step knocks the plate back out
    of the bin already fails; this names, for a goal that places several objects, the step
    that disturbed an object placed before and then put it back by luck, or the step that
    moved it at all.
    """
    parts = [p for p in goal.parts if p.places]
    if len(parts) < 2 or not step_ends:
        return None
    since: dict[int, int] = {}  # part -> the step after which it has held since
    before = [False] * len(parts)
    for step, reached in enumerate(step_ends):
        state = end if reached is None else reached
        after = [part.holds(state) for part in parts]
        undone = first_undone(before, after)
        if undone is not None:
            return (f"the replay's step {step + 1} undid '{parts[undone].text}', which held "
                    f"after step {since[undone] + 1}", step)
        for index, holds in enumerate(after):
            if holds:
                since.setdefault(index, step)
        before = after
    return None
