"""MOSAIC-Roadmap: a PRM-style batch roadmap of skill trajectories, built without an oracle.

A batch (Kavraki et al. 1996, with generators as the sampler and connectors as the
local planners):

1. *Sample.* Every generator proposes ``nodes_per_generator`` islands
   (``start=None``); the successes are the roadmap's island nodes.
2. *Connect.* Every node reachable from the start tries every connector toward the
   goal and toward its ``neighbours`` nearest islands (``state_distance`` from its end
   to their starts), and every island is tried from its ``neighbours`` nearest
   reachable nodes, the undirected k-nearest rule of a PRM made directed; nodes with
   equal states count once, as duplicate samples do in a PRM. A pair is
   tried only if the connector's precheck admits it, and ``attempts_per_pair`` times at
   most. A connector that reaches an island's start re-runs the island's generator
   from the state it actually reached, and that re-run is the node the edge enters,
   so that every edge is exact. The re-runs are new reachable nodes, so connecting
   repeats until no pair is left to try.
3. *Search.* Dijkstra from the start to the goal over the roadmap; the cheapest chain
   is replayed end to end (``evaluator.verify``); a failing step is dropped and the
   search repeats.

If the batch holds no verified path, another batch of the same size is added to
the same roadmap. Unlike MOSAIC there is no oracle: no skill statistics, no
exploration bonus, no failure penalties and no choice between growing nodes and
edges; the schedule is fixed. The incremental variant (``incremental_roadmap``)
shares this roadmap and searches online, after every chunk of calls.
"""

from __future__ import annotations

from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import Field

from mosaic_spec.planners.base import (
    Budget,
    Evaluator,
    Planner,
    PlannerOptions,
    PlanResult,
    Problem,
    Progress,
    ProgressCallback,
    SkillCall,
    SolveStopped,
)
from mosaic_spec.planners.budget import Clock, finish, finish_stopped
from mosaic_spec.planners.graph import (
    GOAL,
    START,
    GraphEdge,
    GraphLink,
    GraphNode,
    SkillGraph,
    same_state,
)
from mosaic_spec.planners.trace import CallPurpose
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId, SkillResult, Target
from mosaic_spec.state import WorldState, state_distance

__all__ = ["Roadmap", "RoadmapOptions"]


class RoadmapOptions(PlannerOptions):
    """Options of the ``roadmap`` planner."""

    nodes_per_generator: int = Field(6, ge=1)
    """Islands each generator proposes per batch."""
    neighbours: int = Field(4, ge=1)
    """k of the k-nearest connection rule, per connector."""
    attempts_per_pair: int = Field(1, ge=1)
    """Tries of one connector between one source and one target."""
    max_verifications: int = Field(5, ge=1)
    """Give up after this many candidate paths fail the end-to-end replay."""


@dataclass
class _Job:
    """A call and what it is for: an island, a connection, or the re-run behind an edge."""

    call: SkillCall
    kind: str  # "island", "connect", "rerun"
    source: str = ""
    target: str = ""
    edge: tuple[SkillId, SkillResult] | None = None
    """For a re-run: the connector and its result that reached the island."""

    def purpose(self) -> CallPurpose:
        """What the job is for, as the trace records it; a roadmap connects only nodes
        the start reaches."""
        if self.kind == "island":
            return CallPurpose("island")
        return CallPurpose("connect" if self.kind == "connect" else "revalidate",
                           self.source, self.target, True)


@PLANNERS.register("roadmap")
class Roadmap(Planner[RoadmapOptions]):
    """A PRM-style batch roadmap over generators and connectors, searched after each batch."""

    Options: ClassVar[type[PlannerOptions]] = RoadmapOptions
    online: ClassVar[bool] = False
    """Whether the roadmap is searched after every chunk of calls (the incremental
    variant) rather than once a batch is fully connected."""

    def solve(self, problem: Problem, evaluator: Evaluator, budget: Budget,
              rng: np.random.Generator,
              progress: ProgressCallback | None = None) -> PlanResult:
        """Add batches to the roadmap until it holds a verified path or the budget ends."""
        clock = Clock(evaluator, budget, problem.start)
        graph = SkillGraph(problem.start, key_prefix="r")
        builder = _Builder(problem, self.options, graph, evaluator, clock, rng, progress,
                           self.online)
        try:
            if problem.goal.holds(problem.start):
                graph.join_goal(START)
            while True:
                outcome = builder.search()
                if outcome is not None:
                    return outcome
                spent = clock.spent()
                if spent is not None:
                    return finish(evaluator, clock, solved=False, message=spent, graph=graph)
                outcome = builder.batch()
                if outcome is not None:
                    return outcome
        except SolveStopped as stop:  # a skill raised; an interrupt is the clock's token
            return finish_stopped(evaluator, clock, stop, graph)


def _distinct(nodes: list[GraphNode],
              state_of: Callable[[GraphNode], WorldState]) -> list[GraphNode]:
    """The first node of each group whose states (``state_of``) are the same world."""
    kept: list[GraphNode] = []
    for node in nodes:
        if not any(same_state(state_of(node), state_of(k)) for k in kept):
            kept.append(node)
    return kept


class _Builder:
    """Samples, connects and searches one roadmap."""

    def __init__(self, problem: Problem, options: RoadmapOptions, graph: SkillGraph,
                 evaluator: Evaluator, clock: Clock, rng: np.random.Generator,
                 progress: ProgressCallback | None, online: bool) -> None:
        self.problem, self.o, self.graph = problem, options, graph
        self.evaluator, self.clock, self.rng = evaluator, clock, rng
        self.progress, self.online = progress, online
        self.generators = [n for n, s in problem.skills.items() if "generator" in s.roles]
        self.connectors = [n for n, s in problem.skills.items() if "connector" in s.roles]
        self.tried: Counter[tuple[str, str, SkillId]] = Counter()
        self.queue: deque[_Job] = deque()

    def _seed(self) -> int:
        return int(self.rng.integers(2**31 - 1))

    # -- one batch --------------------------------------------------------------------------

    def batch(self) -> PlanResult | None:
        """Sample islands, then connect until no pair is left; a result if one is final."""
        for _ in range(self.o.nodes_per_generator):
            for name in self.generators:
                theta = self.problem.skills[name].sample_theta(self.rng)
                self.queue.append(_Job(SkillCall(name, "generator", None, None, theta,
                                                 self._seed()), "island"))
        outcome = self._drain()
        while outcome is None and self.clock.spent() is None:
            jobs = self._connections()
            if not jobs:
                break
            self.queue.extend(jobs)
            outcome = self._drain()
        return outcome

    def _admits(self, connector: SkillId, source: GraphNode, target: Target) -> bool:
        return self.problem.skills[connector].precheck(source.end, target) is None

    def _connections(self) -> list[_Job]:
        """Every connection the k-nearest rule asks for that has not been tried enough."""
        graph, goal, k = self.graph, self.problem.goal, self.o.neighbours
        # Equal states are one roadmap vertex, as duplicate samples are in a PRM: a source
        # whose end (a target whose start) equals an earlier one's adds nothing to try.
        sources = _distinct([graph.nodes[key] for key in graph.reachable()
                             if not goal.holds(graph.nodes[key].end)], lambda n: n.end)
        islands = _distinct(graph.islands(), lambda n: n.start)
        wanted: list[tuple[str, str, SkillId]] = []
        for connector in self.connectors:
            admissible: dict[str, list[tuple[float, str]]] = {s.key: [] for s in sources}
            for source in sources:
                if self._admits(connector, source, goal):
                    wanted.append((source.key, GOAL, connector))
                for island in islands:
                    if island.key == source.key or same_state(source.end, island.start):
                        continue
                    if self._admits(connector, source, island.start):
                        d = state_distance(source.end, island.start)
                        admissible[source.key].append((d, island.key))
            pairs: set[tuple[str, str]] = set()
            for source_key, targets in admissible.items():
                pairs.update((source_key, t) for _, t in sorted(targets)[:k])
            for island in islands:  # the other direction: an island's nearest sources
                near = sorted((d, s) for s, targets in admissible.items()
                              for d, t in targets if t == island.key)
                pairs.update((s, island.key) for _, s in near[:k])
            order = {key: i for i, key in enumerate(graph.nodes)}
            wanted += [(s, t, connector) for s, t in
                       sorted(pairs, key=lambda p: (order[p[0]], order[p[1]]))]
        jobs = []
        for source_key, target_key, connector in wanted:
            triple = (source_key, target_key, connector)
            if self.tried[triple] >= self.o.attempts_per_pair:
                continue
            self.tried[triple] += 1
            start = graph.nodes[source_key].end
            end = None if target_key == GOAL else graph.nodes[target_key].start
            theta = self.problem.skills[connector].sample_theta(self.rng)
            jobs.append(_Job(SkillCall(connector, "connector", start, end, theta, self._seed()),
                             "connect", source_key, target_key))
        return jobs

    def _drain(self) -> PlanResult | None:
        """Run queued jobs, ``workers`` at a time; re-runs go to the front of the queue."""
        while self.queue:
            if self.clock.spent() is not None:
                self.queue.clear()
                return None
            chunk = [self.queue.popleft()
                     for _ in range(min(len(self.queue), max(1, self.evaluator.workers)))]
            results = self.clock.run([j.call for j in chunk], [j.purpose() for j in chunk])
            reruns = []
            for job, result in zip(chunk, results, strict=False):
                rerun = self._fold(job, result)
                if rerun is not None:
                    reruns.append(rerun)
            self.queue.extendleft(reversed(reruns))
            if self.progress is not None:
                self.progress(Progress(self.clock.elapsed(), len(self.graph.nodes),
                                       self.graph.connector_edge_count,
                                       self.evaluator.stats.evaluations, {}, None))
            if self.online:
                outcome = self.search()
                if outcome is not None:
                    self.queue.clear()
                    return outcome
        return None

    def _fold(self, job: _Job, result: SkillResult) -> _Job | None:
        graph, goal = self.graph, self.problem.goal
        if not result.ok or result.end is None:
            return None
        if job.kind == "island":
            key = graph.add_node(job.call.skill, result)
            self.clock.trace.made_node(result, key)
        elif job.kind == "rerun":
            assert job.edge is not None
            key = graph.add_node(job.call.skill, result, validates=job.target)
            self.clock.trace.made_node(result, key)
            graph.add_edge(job.source, key, *job.edge)
        elif job.target == GOAL:
            # A part of a goal over several objects ends in a waypoint, a new source.
            graph.reach_goal(job.source, job.call.skill, result, goal)
            return None
        else:
            island = graph.nodes.get(job.target)
            if island is None or island.result is None or island.skill is None:
                return None  # the island was dropped after a failed replay
            call = SkillCall(island.skill, "generator", result.end, None,
                             dict(island.result.theta), self._seed())
            return _Job(call, "rerun", job.source, job.target, (job.call.skill, result))
        if goal.holds(graph.nodes[key].end):
            graph.join_goal(key)
        return None

    # -- search -----------------------------------------------------------------------------

    def search(self) -> PlanResult | None:
        """Replay the cheapest start-to-goal chains until one holds; None if none does."""
        stats = self.evaluator.stats
        while (chain := self.graph.cheapest_chain()) is not None:
            steps, links = self.graph.steps_of(chain)
            verification = self.evaluator.verify(steps)
            if verification.ok:
                return finish(self.evaluator, self.clock, solved=True, message="solved",
                              steps=steps, verification=verification, graph=self.graph)
            stats.verification_failures.append(verification.message)
            self._drop(chain, links, verification.weak_link)
            if len(stats.verification_failures) >= self.o.max_verifications:
                return finish(self.evaluator, self.clock, solved=False,
                              message="too many candidate paths failed the end-to-end replay",
                              graph=self.graph)
        return None

    def _drop(self, chain: list[GraphEdge], links: list[GraphLink], weak: int | None) -> None:
        """Remove the step that broke the replay (the last one when it is not known)."""
        if not links:
            self.graph.remove_edge(chain[-1])
            return
        link = links[len(links) - 1 if weak is None else min(weak, len(links) - 1)]
        if isinstance(link, GraphEdge):
            self.graph.remove_edge(link)
        else:
            self.graph.remove_node(link.key)
