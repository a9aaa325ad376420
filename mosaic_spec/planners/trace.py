"""A trace of every skill call a solve made, and what each one bought.

Every planner takes its results through the one
:class:`~mosaic_spec.planners.budget.Clock`, and the clock records each result it hands
over in a :class:`CallTrace`, in the order the planner folds them: the skill and role,
the object it acted on, its outcome, reason and wall time. A planner that grows a graph
also says, when it submits a call, what the call is for (a :class:`CallPurpose`: an
island, a connection between two boundaries, a re-validation), and which node a
successful generator call became. When the solve ends, the calls whose results are
steps of the returned plan are marked ``on_path``.

:func:`spending` sorts the calls into what they were spent on, one kind per call, so
that the kinds add up to the solve's call count; ``mosaic explain`` prints them.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict

from mosaic_spec.reasons import Reason
from mosaic_spec.results import SkillResult
from mosaic_spec.state import WorldState

if TYPE_CHECKING:
    from mosaic_spec.planners.base import PlanStep, SkillCall

__all__ = ["GOAL_BOUNDARY", "CallPurpose", "CallTrace", "Spend", "TracedCall", "acted_on",
           "spending"]

GOAL_BOUNDARY = "goal"
"""The boundary name of the goal condition (the graph's ``GOAL`` key)."""

# An object that moved less than this between two states (metres) was not acted on: the
# settling of a resting plate in simulation is well under a millimetre.
_MOVED_M = 1e-3

Purpose = Literal["island", "connect", "revalidate"]


@dataclass(frozen=True)
class CallPurpose:
    """What a graph planner asked a call for.

    Attributes:
        kind: ``island`` (a generator proposes a node from a state it chooses),
            ``connect`` (a connector from ``source``'s end towards ``target``) or
            ``revalidate`` (``target``'s generator re-run from where a connection from
            ``source`` arrived).
        source: Key of the node whose end the call starts from (connect, revalidate).
        target: Key of the island aimed at, or ``"goal"`` (connect, revalidate).
        source_reached: Whether a path from the start reached ``source`` when the call
            was proposed.
    """

    kind: Purpose
    source: str | None = None
    target: str | None = None
    source_reached: bool | None = None


class TracedCall(BaseModel):
    """One skill call of a solve, in the order the planner used its result."""

    model_config = ConfigDict(extra="forbid", use_attribute_docstrings=True)

    index: int
    """Position in the trace, from 0."""
    skill: str
    """Skill name in the library."""
    role: Literal["generator", "connector"]
    """The role it was called in."""
    purpose: Purpose | None = None
    """What the planner asked for (graph planners): island, connect or revalidate."""
    object: str | None = None
    """The object the call acted on: the one its skill instance is for (`transport[can]`),
    else the one that moved most between the call's start and its end (or the state it
    aimed at), else the one held; None when nothing moved."""
    source: str | None = None
    """The node the call started from (a node key, or `start`), for connections."""
    target: str | None = None
    """The island it aimed at (a node key), or `goal`, for connections."""
    source_reached: bool | None = None
    """Whether the start reached `source` when the call was proposed."""
    node: str | None = None
    """The node a successful generator call became."""
    ok: bool
    """Whether the skill succeeded."""
    reason: str | None = None
    """Why not, when it failed."""
    wall_s: float
    """Seconds from the call's submission to its result (with several workers, waiting
    for a free worker included)."""
    xy_start: tuple[float, float] | None = None
    """World x, y of `object` at the call's start, metres."""
    xy_end: tuple[float, float] | None = None
    """World x, y of `object` at the call's end, metres (None when nothing was simulated)."""
    on_path: bool = False
    """Whether the call's result is a step of the returned plan."""


def acted_on(start: WorldState, other: WorldState | None) -> str | None:
    """The object that moved most from ``start`` to ``other``, else the one held."""
    best, moved = None, _MOVED_M
    if other is not None:
        for name, X in start.X_WO.items():
            X_other = other.X_WO.get(name)
            if X_other is None:
                continue
            d = float(np.linalg.norm(X[:3] - X_other[:3]))
            if d > moved:
                best, moved = name, d
    if best is None:
        best = start.grasped or (other.grasped if other is not None else None)
    return best


def _xy(state: WorldState | None, name: str | None) -> tuple[float, float] | None:
    if state is None or name is None or name not in state.X_WO:
        return None
    x, y = state.position(name)[:2]
    return float(x), float(y)


class CallTrace:
    """The calls of one solve, recorded as the clock hands their results over.

    Args:
        origin: The task's start state: an island's generator chooses its own start, and
            what it moved is found against this state when the call simulated nothing.
    """

    def __init__(self, origin: WorldState | None = None) -> None:
        self.origin = origin
        self.calls: list[TracedCall] = []
        self._waiting: deque[tuple[CallPurpose | None, float]] = deque()
        self._index_of: dict[int, int] = {}  # id(result) -> index, for marking the path

    def submitted(self, purpose: CallPurpose | None) -> None:
        """Note a call just submitted (results come back in submission order)."""
        self._waiting.append((purpose, time.perf_counter()))

    def abandoned(self) -> None:
        """Forget the calls in flight: their results will never be taken."""
        self._waiting.clear()

    def taken(self, call: SkillCall, result: SkillResult) -> TracedCall:
        """Record the result of the oldest call submitted."""
        purpose, t_submit = self._waiting.popleft() if self._waiting else (None, None)
        wall = 0.0 if t_submit is None else time.perf_counter() - t_submit
        other = result.end
        if other is None:
            other = call.target if call.target is not None else (
                self.origin if call.start is None else None)
        # A skill whose calls choose their object names it (``transport[can]``).
        name = call.skill.object or acted_on(result.start, other)
        entry = TracedCall(
            index=len(self.calls), skill=str(call.skill), role=call.role,
            purpose=None if purpose is None else purpose.kind, object=name,
            source=None if purpose is None else purpose.source,
            target=None if purpose is None else purpose.target,
            source_reached=None if purpose is None else purpose.source_reached,
            ok=result.ok, reason=None if result.reason is None else str(result.reason),
            wall_s=round(wall, 4), xy_start=_xy(result.start, name),
            xy_end=_xy(result.end, name))
        self.calls.append(entry)
        self._index_of[id(result)] = entry.index
        return entry

    def made_node(self, result: SkillResult, key: str) -> None:
        """Note the node a traced generator result became."""
        index = self._index_of.get(id(result))
        if index is not None:
            self.calls[index].node = key

    def mark_path(self, steps: Sequence[PlanStep]) -> None:
        """Mark the calls whose results are the plan's steps."""
        for step in steps:
            index = self._index_of.get(id(step.result))
            if index is not None:
                self.calls[index].on_path = True


class Spend(StrEnum):
    """What a call was spent on; :func:`spending` gives each call the first that fits."""

    ON_PATH = "on the path"
    REVALIDATION = "re-validations off the path"
    NOT_APPLICABLE = "not-applicable proposals"
    UNREACHED_SOURCE = "connectors from a source the start did not reach"
    REPEATED_PAIR = "connectors failing again on a failed pair"
    UNCONNECTED_ISLAND = "islands no connector reached"
    FAILED_ISLAND = "island proposals that failed"
    FAILED_CONNECTION = "other failed connections"
    UNUSED = "successes off the path"


def _connected_islands(calls: Iterable[TracedCall]) -> set[str]:
    """Islands some connector reached, or that became part of a path some other way."""
    joined = set()
    for call in calls:
        if call.purpose == "connect" and call.ok and call.target is not None:
            joined.add(call.target)
        if call.on_path and call.node is not None:
            joined.add(call.node)
    return joined


def spending(calls: Sequence[TracedCall]) -> dict[Spend, list[TracedCall]]:
    """The calls of a trace by what they were spent on (every kind, maybe empty).

    Each call gets the first kind of :class:`Spend` that fits, so the kinds add up to the
    number of calls. A connection that fails is a repeat when an earlier connection, or
    the re-validation after one, between the same two boundaries failed; one that
    succeeds on a pair that failed before was worth repeating and is not counted so.
    """
    out: dict[Spend, list[TracedCall]] = {kind: [] for kind in Spend}
    connected = _connected_islands(calls)
    failed_pairs: set[tuple[str | None, str | None]] = set()
    for call in calls:
        pair = (call.source, call.target)
        out[_kind_of(call, pair in failed_pairs, connected)].append(call)
        if call.purpose in ("connect", "revalidate") and not call.ok:
            failed_pairs.add(pair)
    return out


def _kind_of(call: TracedCall, repeats_failure: bool, connected: set[str]) -> Spend:
    if call.on_path:
        return Spend.ON_PATH
    if call.purpose == "revalidate":
        return Spend.REVALIDATION
    if call.reason == Reason.NOT_APPLICABLE:
        return Spend.NOT_APPLICABLE
    if call.role == "connector" and call.source_reached is False:
        return Spend.UNREACHED_SOURCE
    if call.purpose == "connect" and repeats_failure and not call.ok:
        return Spend.REPEATED_PAIR
    if call.role == "generator":
        if not call.ok:
            return Spend.FAILED_ISLAND
        if call.purpose == "island" and call.node not in connected:
            return Spend.UNCONNECTED_ISLAND
        return Spend.UNUSED
    return Spend.UNUSED if call.ok else Spend.FAILED_CONNECTION
