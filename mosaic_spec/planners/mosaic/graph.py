"""The mosaic graph: the shared skill graph plus what the oracle learns from failures.

MOSAIC grows the same exact graph as every planner
(:class:`~mosaic_spec.planners.graph.SkillGraph`); what it adds is a count of failed
connection attempts per boundary pair, which the oracle turns into a pairing penalty
and, past a limit, into a pair it no longer proposes.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from mosaic_spec.planners.graph import GOAL, START, GraphEdge, GraphNode, SkillGraph
from mosaic_spec.results import SkillId
from mosaic_spec.state import WorldState

__all__ = ["GOAL", "START", "GraphEdge", "GraphNode", "MosaicGraph"]


class MosaicGraph(SkillGraph):
    """The growing multigraph, with the failure counts the oracle needs.

    Args:
        start: The task's start state.
    """

    def __init__(self, start: WorldState) -> None:
        super().__init__(start, key_prefix="n")
        self.pair_failures: Counter[tuple[str, str]] = Counter()
        # (source, connector) pairs whose connection towards the goal made a waypoint:
        # that connector has achieved its part from there, and repeating it adds nothing.
        self.progressed: set[tuple[str, SkillId]] = set()

    def record_pair_failure(self, source: str, target: str) -> None:
        """Count a failed connection attempt between two boundaries."""
        self.pair_failures[(source, target)] += 1

    @property
    def island_count(self) -> int:
        """The islands and the start, the first place the graph grows from (re-runs and
        waypoints are continuations, not new islands)."""
        return 1 + len(self.islands())

    def reachable_from_start(self) -> set[str]:
        """Keys of the nodes a path from the start reaches (the start included)."""
        return set(self.reachable())

    def reaching_goal(self) -> set[str]:
        """Keys of the nodes from which a path reaches the goal, and ``GOAL`` itself."""
        into: dict[str, list[str]] = {}
        for edge in self.edges():
            into.setdefault(edge.target, []).append(edge.source)
        seen = {GOAL}
        stack = [GOAL]
        while stack:
            for source in into.get(stack.pop(), []):
                if source not in seen:
                    seen.add(source)
                    stack.append(source)
        return seen

    def to_json(self) -> dict[str, Any]:
        """A JSON summary (nodes, edges, failures) for partial results and drawings."""
        summary = super().to_json()
        # MOSAIC's plan files have always left "island" out: a node that validates nothing
        # is one, which "validates" already says.
        for node in summary["nodes"]:
            node.pop("island")
        summary["pair_failures"] = [{"source": s, "target": t, "count": c}
                                    for (s, t), c in sorted(self.pair_failures.items())]
        return summary
