"""What the baseline planners share: a budget clock, exact chains of results, and a finish.

* :class:`Clock` runs skill calls in chunks of ``evaluator.workers`` and stops between
  chunks when the time limit or the evaluation budget is spent, so that no planner
  overshoots its limit by more than one chunk of calls.
* :class:`ExactRoadmap` is a directed graph of skill results whose edges are exact:
  an edge's trajectory starts from the state its source node ends in. Nodes are
  generator results (and the start); edges are connector results or identity joins
  (two states that are equal). :meth:`ExactRoadmap.cheapest_chain` is Dijkstra from
  the start to the goal.
* :func:`finish` stamps the wall time and builds the :class:`PlanResult`.

None of this knows about MOSAIC's oracle; it is the bookkeeping any planner over
generators and connectors needs.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from mosaic_spec.planners.base import Budget, PlanResult, PlanStep, Verification
from mosaic_spec.planners.evaluator import Evaluator, SkillCall
from mosaic_spec.skills.base import SkillResult
from mosaic_spec.state import WorldState, state_distance

__all__ = ["GOAL", "START", "Clock", "ExactRoadmap", "RoadmapEdge", "RoadmapNode", "finish",
           "same_state"]

START = "start"
GOAL = "goal"

# Two states this close (state_distance) are the same world: a generator run from a
# state starts exactly there, so the distance is 0 up to float noise.
_SAME = 1e-9


def same_state(a: WorldState, b: WorldState) -> bool:
    """Whether two states are the same world (an identity join needs no trajectory)."""
    return state_distance(a, b) < _SAME


class Clock:
    """A solve's deadline and evaluation budget, and chunked evaluation under them.

    Args:
        evaluator: Where calls run.
        budget: The solve's budget; the clock starts when it is built.
    """

    def __init__(self, evaluator: Evaluator, budget: Budget) -> None:
        self.evaluator = evaluator
        self.budget = budget
        self.t_start = time.perf_counter()
        self.deadline = self.t_start + budget.time_limit_s

    def elapsed(self) -> float:
        """Seconds since the clock started."""
        return time.perf_counter() - self.t_start

    def spent(self) -> str | None:
        """Why the budget is spent ("time limit reached", ...), or None if it is not."""
        if time.perf_counter() > self.deadline:
            return "time limit reached"
        limit = self.budget.max_evaluations
        if limit is not None and self.evaluator.stats.evaluations >= limit:
            return "evaluation budget spent"
        return None

    def run(self, calls: Sequence[SkillCall]) -> list[SkillResult]:
        """Evaluate calls in order, ``workers`` at a time, while the budget lasts.

        Returns:
            The results of a prefix of ``calls``: all of them, or fewer when the budget ran
            out. A caller treats calls past the prefix as never made.
        """
        results: list[SkillResult] = []
        chunk = max(1, self.evaluator.workers)
        while len(results) < len(calls) and self.spent() is None:
            size = chunk
            limit = self.budget.max_evaluations
            if limit is not None:
                size = min(size, limit - self.evaluator.stats.evaluations)
            part = calls[len(results):len(results) + size]
            results.extend(self.evaluator.evaluate(list(part)))
        return results


@dataclass
class RoadmapNode:
    """A node: the start, or a generator result.

    Attributes:
        key: ``START`` or ``"r<i>"``.
        skill: The generator's name (None for the start).
        start: World the trajectory starts from.
        end: World it ends in.
        result: The generator's result (None for the start).
        island: Whether the generator chose its own start (``start=None``), so that the
            node is a target for connectors; a node re-run from a reached state is not.
        validates: Key of the island this node re-runs from a reached state, if any.
    """

    key: str
    skill: str | None
    start: WorldState
    end: WorldState
    result: SkillResult | None = None
    island: bool = False
    validates: str | None = None


@dataclass
class RoadmapEdge:
    """An edge: a connector result, or an identity join (``result`` None, cost 0)."""

    source: str
    target: str
    skill: str | None
    result: SkillResult | None

    @property
    def cost(self) -> float:
        """Trajectory cost; 0 for identity joins."""
        return 0.0 if self.result is None else float(self.result.cost)


@dataclass
class ExactRoadmap:
    """A directed graph of exact skill results, searched from the start to the goal.

    Args:
        start: The task's start state.
    """

    start: WorldState
    nodes: dict[str, RoadmapNode] = field(default_factory=dict)
    out_edges: dict[str, list[RoadmapEdge]] = field(default_factory=dict)
    _counter: itertools.count[int] = field(default_factory=itertools.count)

    def __post_init__(self) -> None:
        self.nodes[START] = RoadmapNode(START, None, self.start, self.start)
        self.out_edges[START] = []

    # -- growth ---------------------------------------------------------------------------

    def add_node(self, result: SkillResult, *, island: bool,
                 validates: str | None = None) -> str:
        """Add a successful generator result; join it to every node whose end it starts in."""
        if not result.ok or result.end is None:
            raise ValueError(f"only successful results become nodes ({result.skill}: "
                             f"{result.message})")
        key = f"r{next(self._counter)}"
        node = RoadmapNode(key, result.skill, result.start, result.end, result, island,
                           validates)
        self.nodes[key] = node
        self.out_edges[key] = []
        for other in self.nodes.values():
            if other.key != key and same_state(other.end, node.start):
                self.out_edges[other.key].append(RoadmapEdge(other.key, key, None, None))
        return key

    def add_edge(self, source: str, target: str, result: SkillResult) -> None:
        """Add a successful connector result from ``source``'s end to ``target`` or GOAL."""
        self.out_edges[source].append(RoadmapEdge(source, target, result.skill, result))

    def join_goal(self, key: str) -> None:
        """Mark a node whose end satisfies the goal (an identity edge to GOAL)."""
        if not any(e.target == GOAL for e in self.out_edges[key]):
            self.out_edges[key].append(RoadmapEdge(key, GOAL, None, None))

    def remove_edge(self, edge: RoadmapEdge) -> None:
        """Drop an edge (it failed the end-to-end replay)."""
        self.out_edges[edge.source] = [e for e in self.out_edges[edge.source] if e is not edge]

    def remove_node(self, key: str) -> None:
        """Drop a node and every edge into or out of it (it failed the replay)."""
        self.nodes.pop(key, None)
        self.out_edges.pop(key, None)
        for source, edges in self.out_edges.items():
            self.out_edges[source] = [e for e in edges if e.target != key]

    # -- queries --------------------------------------------------------------------------

    def islands(self) -> list[RoadmapNode]:
        """Generator nodes proposed with ``start=None``: connector targets."""
        return [n for n in self.nodes.values() if n.island]

    def reachable(self) -> list[str]:
        """Keys of nodes reachable from the start, in insertion order (GOAL excluded)."""
        seen = {START}
        stack = [START]
        while stack:
            for edge in self.out_edges.get(stack.pop(), []):
                if edge.target != GOAL and edge.target not in seen:
                    seen.add(edge.target)
                    stack.append(edge.target)
        return [k for k in self.nodes if k in seen]

    def cheapest_chain(self) -> list[RoadmapEdge] | None:
        """The minimum-cost edges from the start to the goal (Dijkstra), or None."""
        best: dict[str, float] = {START: 0.0}
        via: dict[str, RoadmapEdge] = {}
        tie = itertools.count()  # keeps the heap order deterministic for equal costs
        heap: list[tuple[float, int, str]] = [(0.0, next(tie), START)]
        done: set[str] = set()
        while heap:
            cost, _, key = heapq.heappop(heap)
            if key in done:
                continue
            done.add(key)
            if key == GOAL:
                break
            for edge in self.out_edges.get(key, []):
                c = cost + edge.cost
                if c < best.get(edge.target, float("inf")):
                    best[edge.target] = c
                    via[edge.target] = edge
                    heapq.heappush(heap, (c, next(tie), edge.target))
        if GOAL not in via:
            return None
        chain = []
        key = GOAL
        while key != START:
            chain.append(via[key])
            key = via[key].source
        return chain[::-1]

    def steps_of(self, chain: Sequence[RoadmapEdge]) -> tuple[list[PlanStep], list[Any]]:
        """The plan steps of a chain, and for each step the edge or node it came from."""
        steps: list[PlanStep] = []
        links: list[Any] = []
        for edge in chain:
            if edge.result is not None:
                steps.append(PlanStep(edge.skill or "", "connector", edge.result))
                links.append(edge)
            node = self.nodes.get(edge.target)
            if node is not None and node.result is not None:
                steps.append(PlanStep(node.skill or "", "generator", node.result))
                links.append(node)
        return steps, links

    @property
    def connector_edge_count(self) -> int:
        """Edges made by connectors (identity joins excluded)."""
        return sum(1 for edges in self.out_edges.values() for e in edges
                   if e.result is not None)

    def to_json(self) -> dict[str, Any]:
        """A JSON summary (nodes and edges), as plan files store it."""
        return {
            "nodes": [{"key": n.key, "skill": n.skill, "validates": n.validates,
                       "island": n.island,
                       "cost": None if n.result is None else n.result.cost}
                      for n in self.nodes.values()],
            "edges": [{"source": e.source, "target": e.target, "skill": e.skill,
                       "cost": e.cost} for edges in self.out_edges.values() for e in edges],
        }


def finish(evaluator: Evaluator, clock: Clock, *, solved: bool, message: str,
           steps: list[PlanStep] | None = None, verification: Verification | None = None,
           graph: Any = None, interrupted: bool = False) -> PlanResult:
    """Stamp the solve's wall time into the evaluator's statistics and build the result."""
    evaluator.stats.wall_time_s = time.perf_counter() - clock.t_start
    return PlanResult(solved, list(steps or []) if solved else [], evaluator.stats, message,
                      verification, graph, interrupted)
