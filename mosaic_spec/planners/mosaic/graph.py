"""The mosaic graph: a directed multigraph of skill trajectories (networkx).

Nodes are generator trajectories ("islands of competence") plus the start
state; each node has the world it starts from and the world it ends in.
Edges are connector trajectories from one node's end to another node's start,
or to the goal. Edges are exact: a connector starts from its source's end, and
a target node is re-validated from the state the connector actually reached
before the edge is added. Identity edges (cost 0, no trajectory) join a node
whose start *is* another node's end, e.g. a generator run from that state.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import networkx as nx

from mosaic_spec.skills.base import SkillResult
from mosaic_spec.state import WorldState, state_distance

__all__ = ["GOAL", "START", "GraphEdge", "GraphNode", "MosaicGraph"]

START = "start"
GOAL = "goal"


@dataclass
class GraphNode:
    """A node: the start state, or a generator trajectory.

    Attributes:
        key: Graph key (``START`` or ``"n<i>"``).
        skill: Generator skill name (None for the start).
        start: World the trajectory starts from.
        end: World it ends in.
        result: The generator's result (None for the start).
        validates: Key of the node this one re-validates from a reached state, if any.
    """

    key: str
    skill: str | None
    start: WorldState
    end: WorldState
    result: SkillResult | None = None
    validates: str | None = None


@dataclass
class GraphEdge:
    """An edge: a connector trajectory, or an identity join (``result`` None, cost 0)."""

    source: str
    target: str
    skill: str | None
    result: SkillResult | None

    @property
    def cost(self) -> float:
        """Trajectory cost; 0 for identity joins."""
        return 0.0 if self.result is None else self.result.cost


class MosaicGraph:
    """The growing multigraph, with the bookkeeping the oracle needs.

    Args:
        start: The task's start state.
    """

    def __init__(self, start: WorldState) -> None:
        self.g: nx.MultiDiGraph = nx.MultiDiGraph()
        self.nodes: dict[str, GraphNode] = {}
        self.pair_failures: Counter[tuple[str, str]] = Counter()
        self._next = 0
        self._add(GraphNode(START, None, start, start))
        self.g.add_node(GOAL)

    # -- growth ---------------------------------------------------------------------------

    def _add(self, node: GraphNode) -> str:
        self.nodes[node.key] = node
        self.g.add_node(node.key)
        return node.key

    def add_node(self, result: SkillResult, validates: str | None = None) -> str:
        """Add a successful generator result; identity edges join it to equal states."""
        assert result.ok and result.end is not None
        key = f"n{self._next}"
        self._next += 1
        self._add(GraphNode(key, result.skill, result.start, result.end, result, validates))
        for other in list(self.nodes.values()):
            if other.key != key and state_distance(other.end, result.start) < 1e-9:
                self._add_edge(GraphEdge(other.key, key, None, None))
        return key

    def add_edge(self, source: str, target: str, result: SkillResult) -> None:
        """Add a successful connector result from ``source``'s end to ``target`` or GOAL."""
        self._add_edge(GraphEdge(source, target, result.skill, result))

    def add_goal_join(self, source: str) -> None:
        """Mark a node whose end already satisfies the goal."""
        if not self.g.has_edge(source, GOAL):
            self._add_edge(GraphEdge(source, GOAL, None, None))

    def _add_edge(self, edge: GraphEdge) -> None:
        self.g.add_edge(edge.source, edge.target, edge=edge, weight=edge.cost)

    def remove_edge(self, edge: GraphEdge) -> None:
        """Drop an edge that failed verification."""
        for key, data in list(self.g.get_edge_data(edge.source, edge.target, default={}).items()):
            if data["edge"] is edge:
                self.g.remove_edge(edge.source, edge.target, key)

    def record_pair_failure(self, source: str, target: str) -> None:
        """Count a failed connection attempt between two boundaries."""
        self.pair_failures[(source, target)] += 1

    # -- queries --------------------------------------------------------------------------

    @property
    def node_count(self) -> int:
        """Nodes, the start included."""
        return len(self.nodes)

    @property
    def island_count(self) -> int:
        """Nodes the oracle grew (the start and generator proposals); re-validations of a
        node from a reached state are continuations, not new islands."""
        return sum(1 for n in self.nodes.values() if n.validates is None)

    @property
    def connector_edge_count(self) -> int:
        """Edges made by connectors (identity joins excluded)."""
        return sum(1 for _, _, d in self.g.edges(data=True) if d["edge"].result is not None)

    def generator_nodes(self) -> Iterator[GraphNode]:
        """Every node but the start."""
        return (n for n in self.nodes.values() if n.key != START)

    def reachable_from_start(self) -> set[str]:
        """Keys of the nodes a path from the start reaches (the start included)."""
        return {START, *nx.descendants(self.g, START)}

    def has_path(self) -> bool:
        """Whether the goal is reachable from the start."""
        return bool(nx.has_path(self.g, START, GOAL))

    def best_path(self) -> list[GraphNode | GraphEdge] | None:
        """The minimum-cost alternation of edges and nodes from the start to the goal."""
        if not self.has_path():
            return None
        keys = nx.shortest_path(self.g, START, GOAL, weight="weight")
        chain: list[GraphNode | GraphEdge] = []
        for u, v in itertools.pairwise(keys):
            parallel = self.g.get_edge_data(u, v)
            edge = min((d["edge"] for d in parallel.values()), key=lambda e: e.cost)
            chain.append(edge)
            if v != GOAL:
                chain.append(self.nodes[v])
        return chain

    def to_json(self) -> dict[str, Any]:
        """A JSON summary (nodes, edges, failures) for partial results and drawings."""
        return {
            "nodes": [{"key": n.key, "skill": n.skill, "validates": n.validates,
                       "cost": None if n.result is None else n.result.cost}
                      for n in self.nodes.values()],
            "edges": [{"source": u, "target": v, "skill": d["edge"].skill,
                       "cost": d["edge"].cost} for u, v, d in self.g.edges(data=True)],
            "pair_failures": [{"source": s, "target": t, "count": c}
                              for (s, t), c in sorted(self.pair_failures.items())],
        }
