"""The skill graph every planner grows: exact skill results between the start and the goal.

Nodes are generator results ("islands of competence") plus the start state; each
node has the world it starts from and the world it ends in, and a :class:`NodeKind`.
An island is a generator's proposal, a target for connectors; a re-run is that generator
run again from the state a connector reached; a waypoint is where a connection towards
a goal of several parts achieved one. Edges are connector
results from one node's end to another node's start, or to the goal. Edges are
exact: a connector starts from its source's end, and a target node is re-run
from the state the connector actually reached before the edge is added (the
re-run is a node that ``validates`` the island). Identity edges (cost 0, no
trajectory) join a node whose start *is* another node's end.

A goal over several objects is reached in parts: a connector towards the goal that
achieves one object's part of it (the plate in the bin, the can still on the table)
ends in a *waypoint*, a node with no trajectory of its own, from which connectors go
on (:meth:`SkillGraph.reach_goal`, :func:`makes_progress`).

MOSAIC (:class:`~mosaic_spec.planners.mosaic.graph.MosaicGraph`) extends this graph
with counts of failed boundary pairs; the baselines use it as it is.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np

from mosaic_spec.planners.base import PlanStep
from mosaic_spec.results import SkillId, SkillResult
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.spec.goal_progress import makes_progress
from mosaic_spec.state import WorldState, state_distance

__all__ = [
    "GOAL",
    "MOVED_TOLERANCE_M",
    "START",
    "GraphEdge",
    "GraphNode",
    "NodeKind",
    "SkillGraph",
    "makes_progress",
    "moved_objects",
    "same_state",
    "with_bystanders_of",
]

START = "start"
GOAL = "goal"

# Two states this close (state_distance) are the same world: a generator run from a
# state starts exactly there, so the distance is 0 up to float noise.
_SAME_STATE_DISTANCE = 1e-9


def same_state(a: WorldState, b: WorldState) -> bool:
    """Whether two states are the same world (an identity join needs no trajectory)."""
    return state_distance(a, b) < _SAME_STATE_DISTANCE


# An object whose position changes by more than this in a step was moved by it, metres:
# above the 1-2 mm a resting object creeps in a rollout.
MOVED_TOLERANCE_M = 0.01


def moved_objects(start: WorldState, end: WorldState | None) -> tuple[str, ...]:
    """The objects a trajectory from ``start`` to ``end`` moved (by more than 1 cm), and the
    one it ends holding; in ``start``'s order."""
    if end is None:
        return ()
    moved = [name for name, X in start.X_WO.items() if name in end.X_WO
             and float(np.linalg.norm(end.X_WO[name][:3] - X[:3])) > MOVED_TOLERANCE_M]
    if end.grasped is not None and end.grasped not in moved:
        moved.append(end.grasped)
    return tuple(moved)


def with_bystanders_of(aim: WorldState, acted_on: Sequence[str], world: WorldState
                       ) -> WorldState:
    """``aim`` with every object but ``acted_on`` where ``world`` has it.

    An island is a trajectory about the objects its generator moved; the others only stood
    where the task's start had them. A connection into the island need not put them back:
    it aims at the island's start for its own objects and leaves the rest where the
    connection's source has them, and the island, re-run from the state reached, says
    whether they are in its way (the re-run is exact, as every node is)."""
    kept = {name: X for name, X in world.X_WO.items() if name not in acted_on}
    return aim.with_objects(**kept)


class NodeKind(StrEnum):
    """What a node of the graph is."""

    START = "start"
    """The task's start state."""
    ISLAND = "island"
    """A generator's proposal (from a start it chose, or one the planner gave it): a target
    for connectors."""
    RERUN = "rerun"
    """An island's generator re-run from the state a connection into the island reached
    (the node that ``validates`` it); the connection's edge leads into it, and it is no
    target of its own."""
    WAYPOINT = "waypoint"
    """Where a connection towards a goal of several parts achieved one of them: no
    trajectory of its own (the connector's edge leads into it), a source for more."""


@dataclass
class GraphNode:
    """A node: the start state, a generator result, or a waypoint.

    Attributes:
        key: ``START`` or the graph's prefix and a counter (``"n0"``, ``"n1"``, ...).
        skill: The generator (None for the start and for waypoints).
        start: World the trajectory starts from.
        end: World it ends in.
        kind: What the node is.
        result: The generator's result (None for the start and for waypoints).
        validates: For a re-run, the key of the island it re-runs.
    """

    key: str
    skill: SkillId | None
    start: WorldState
    end: WorldState
    kind: NodeKind
    result: SkillResult | None = None
    validates: str | None = None


@dataclass
class GraphEdge:
    """An edge: a connector result, or an identity join (``result`` None, cost 0)."""

    source: str
    target: str
    skill: SkillId | None
    result: SkillResult | None

    @property
    def cost(self) -> float:
        """Trajectory cost; 0 for identity joins."""
        return 0.0 if self.result is None else float(self.result.cost)


GraphLink = GraphNode | GraphEdge
"""A node or an edge of a chain: each stands for one plan step when it has a result."""


class SkillGraph:
    """A directed multigraph of exact skill results, searched from the start to the goal.

    Args:
        start: The task's start state.
        key_prefix: Prefix of generated node keys.
    """

    def __init__(self, start: WorldState, key_prefix: str = "n") -> None:
        self.nodes: dict[str, GraphNode] = {
            START: GraphNode(START, None, start, start, NodeKind.START)}
        self.out_edges: dict[str, list[GraphEdge]] = {START: []}
        self._prefix = key_prefix
        self._counter = itertools.count()

    # -- growth ---------------------------------------------------------------------------

    def add_node(self, skill: SkillId, result: SkillResult, *,
                 validates: str | None = None) -> str:
        """Add a successful result of generator ``skill``, an island, or the re-run of the
        island ``validates``; join it to every node whose end it starts in.

        Raises:
            ValueError: If the result failed (a planner bug: only successes become nodes).
        """
        if not result.ok or result.end is None:
            raise ValueError(f"only successful results become nodes ({result.skill}: "
                             f"{result.message})")
        key = f"{self._prefix}{next(self._counter)}"
        kind = NodeKind.ISLAND if validates is None else NodeKind.RERUN
        node = GraphNode(key, skill, result.start, result.end, kind, result, validates)
        self.nodes[key] = node
        self.out_edges[key] = []
        for other in list(self.nodes.values()):
            if other.key != key and same_state(other.end, node.start):
                self.out_edges[other.key].append(GraphEdge(other.key, key, None, None))
        return key

    def add_edge(self, source: str, target: str, skill: SkillId, result: SkillResult) -> None:
        """Add a successful result of connector ``skill`` from ``source``'s end to ``target``
        or GOAL."""
        self.out_edges[source].append(GraphEdge(source, target, skill, result))

    def reach_goal(self, source: str, skill: SkillId, result: SkillResult,
                   goal: CompiledCondition) -> str | None:
        """Fold a successful connection from ``source`` towards the goal: an edge to
        ``GOAL`` where the goal holds at its end, a waypoint where it achieved a part of
        the goal without undoing another (:func:`makes_progress`).

        Returns:
            ``GOAL``, the waypoint's key, or None when the result is neither (the skill
            met its own part, but that undid another).
        """
        if result.end is None:
            return None
        if goal.holds(result.end):
            self.add_edge(source, GOAL, skill, result)
            return GOAL
        if not makes_progress(goal, self.nodes[source].end, result.end):
            return None
        key = f"{self._prefix}{next(self._counter)}"
        self.nodes[key] = GraphNode(key, None, result.end, result.end, NodeKind.WAYPOINT)
        self.out_edges[key] = []
        self.add_edge(source, key, skill, result)
        return key

    def join_goal(self, key: str) -> None:
        """Mark a node whose end satisfies the goal (an identity edge to GOAL)."""
        if not self.has_edge(key, GOAL):
            self.out_edges[key].append(GraphEdge(key, GOAL, None, None))

    def remove_edge(self, edge: GraphEdge) -> None:
        """Drop an edge (it failed the end-to-end replay)."""
        self.out_edges[edge.source] = [e for e in self.out_edges[edge.source] if e is not edge]

    def remove_node(self, key: str) -> None:
        """Drop a node and every edge into or out of it (it failed the replay)."""
        self.nodes.pop(key, None)
        self.out_edges.pop(key, None)
        for source, edges in self.out_edges.items():
            self.out_edges[source] = [e for e in edges if e.target != key]

    # -- queries --------------------------------------------------------------------------

    def has_edge(self, source: str, target: str) -> bool:
        """Whether any edge joins ``source`` to ``target``."""
        return any(e.target == target for e in self.out_edges.get(source, []))

    def edges_from(self, key: str) -> Iterator[GraphEdge]:
        """The edges out of a node, grouped by target in the order each target was first
        joined (parallel edges stay in insertion order)."""
        edges = self.out_edges.get(key, [])
        targets = dict.fromkeys(e.target for e in edges)
        for target in targets:
            yield from (e for e in edges if e.target == target)

    def edges(self) -> Iterator[GraphEdge]:
        """Every edge, by source in node order."""
        for key in self.nodes:
            yield from self.edges_from(key)

    @property
    def node_count(self) -> int:
        """Nodes, the start included."""
        return len(self.nodes)

    @property
    def connector_edge_count(self) -> int:
        """Edges made by connectors (identity joins excluded)."""
        return sum(1 for e in self.edges() if e.result is not None)

    def islands(self) -> list[GraphNode]:
        """The islands (:attr:`NodeKind.ISLAND`), connector targets, in node order."""
        return [n for n in self.nodes.values() if n.kind is NodeKind.ISLAND]

    def generator_nodes(self) -> Iterator[GraphNode]:
        """Every node a generator made: islands and re-runs, in node order."""
        return (n for n in self.nodes.values()
                if n.kind in (NodeKind.ISLAND, NodeKind.RERUN))

    def reachable(self) -> list[str]:
        """Keys of nodes reachable from the start (the start included), in node order."""
        seen = {START}
        stack = [START]
        while stack:
            for edge in self.out_edges.get(stack.pop(), []):
                if edge.target != GOAL and edge.target not in seen:
                    seen.add(edge.target)
                    stack.append(edge.target)
        return [k for k in self.nodes if k in seen]

    def step_cost(self, edge: GraphEdge) -> float:
        """What taking ``edge`` adds to a plan: its trajectory, and the trajectory of the
        generator node it leads into, if any."""
        node = self.nodes.get(edge.target)
        own = 0.0 if node is None or node.result is None else float(node.result.cost)
        return edge.cost + own

    # The two searches below are Dijkstra over heapq, written here rather than taken from
    # networkx: a plan is the cheapest chain, and between chains of equal cost the one
    # found first, the heap ordered by a counter in push order; the same seed must give
    # the same plan, and networkx leaves its order among equal costs undocumented. Both
    # run on every progress snapshot, on a graph that changes between calls, where a
    # networkx graph would be rebuilt each time.

    def costs_from_start(self) -> dict[str, float]:
        """The cheapest path cost from the start to every node it reaches (Dijkstra over
        :meth:`step_cost`; the goal left out)."""
        best: dict[str, float] = {START: 0.0}
        tie = itertools.count()
        heap: list[tuple[float, int, str]] = [(0.0, next(tie), START)]
        while heap:
            cost, _, key = heapq.heappop(heap)
            if cost > best.get(key, float("inf")):
                continue
            for edge in self.out_edges.get(key, []):
                if edge.target == GOAL:
                    continue
                total = cost + self.step_cost(edge)
                if total < best.get(edge.target, float("inf")):
                    best[edge.target] = total
                    heapq.heappush(heap, (total, next(tie), edge.target))
        return best

    def has_path(self) -> bool:
        """Whether the goal is reachable from the start."""
        return any(self.has_edge(key, GOAL) for key in self.reachable())

    def cheapest_chain(self) -> list[GraphEdge] | None:
        """The minimum-cost edges from the start to the goal (Dijkstra), or None.

        A path costs what its plan would: each edge's trajectory and each generator node's
        it passes through (an island joined at no cost is still a step of the plan, so a
        path through an island nothing needs is dearer than one without it). Ties go to
        the path found first: edges are relaxed in :meth:`edges_from` order, and a later
        path replaces an earlier one only when it is strictly cheaper.
        """
        best: dict[str, float] = {START: 0.0}
        via: dict[str, GraphEdge] = {}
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
            for edge in self.edges_from(key):
                total = cost + self.step_cost(edge)
                if edge.target not in done and total < best.get(edge.target, float("inf")):
                    best[edge.target] = total
                    via[edge.target] = edge
                    heapq.heappush(heap, (total, next(tie), edge.target))
        if GOAL not in via:
            return None
        chain = []
        key = GOAL
        while key != START:
            chain.append(via[key])
            key = via[key].source
        return chain[::-1]

    def steps_of(self, chain: Sequence[GraphEdge]) -> tuple[list[PlanStep], list[GraphLink]]:
        """The plan steps of a chain, and for each step the edge or node it came from."""
        steps: list[PlanStep] = []
        links: list[GraphLink] = []
        for edge in chain:
            node = self.nodes.get(edge.target)
            if edge.result is not None and edge.skill is not None:
                steps.append(PlanStep(edge.skill, "connector", edge.result,
                                      self._aimed_at(edge.source, node)))
                links.append(edge)
            if node is not None and node.result is not None and node.skill is not None:
                steps.append(PlanStep(node.skill, "generator", node.result))
                links.append(node)
        return steps, links

    def aimed_start(self, source: str, island: str) -> WorldState:
        """What a connection from ``source``'s end into ``island`` aims at: the island's
        start for the objects its generator moved, the source's world for the rest
        (:func:`with_bystanders_of`)."""
        node = self.nodes[island]
        return with_bystanders_of(node.start, moved_objects(node.start, node.end),
                                  self.nodes[source].end)

    def _aimed_at(self, source: str, node: GraphNode | None) -> WorldState | None:
        """The world state a connector from ``source`` into ``node`` aims at (for the
        shortcut's re-runs): :meth:`aimed_start` of the island the node re-validates; None
        for the goal or a waypoint of it."""
        if node is None or node.kind is NodeKind.WAYPOINT:
            return None
        island = node.validates if node.validates is not None else node.key
        if island not in self.nodes or source not in self.nodes:
            return None
        return self.aimed_start(source, island)

    def to_json(self) -> dict[str, Any]:
        """A JSON summary (nodes and edges), as plan files store it."""
        return {
            "nodes": [{"key": n.key, "skill": _spelt(n.skill), "validates": n.validates,
                       "island": n.kind is NodeKind.ISLAND,
                       "cost": None if n.result is None else n.result.cost,
                       **({"waypoint": True} if n.kind is NodeKind.WAYPOINT else {})}
                      for n in self.nodes.values()],
            "edges": [{"source": e.source, "target": e.target, "skill": _spelt(e.skill),
                       "cost": e.cost} for e in self.edges()],
        }


def _spelt(skill: SkillId | None) -> str | None:
    """A skill's spelling in a plan file's graph (``transport[can]``), None for none."""
    return None if skill is None else str(skill)
