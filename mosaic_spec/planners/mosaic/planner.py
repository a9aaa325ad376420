"""MOSAIC (Algorithm 1): grow the mosaic graph under the oracle until a verified path exists.

1. The graph holds the start state; every generator is called once (lines 1-7).
2. Until a start-to-goal path exists (lines 8-22): the oracle picks a kind, a
   skill and, for connectors, a boundary pair; the call is simulated; successes
   become nodes or edges. A connector that reaches a node re-validates it from
   the state actually reached, so that every edge is exact.
3. The shortest path is re-simulated end to end; if that fails, its weak link
   is removed and penalised and the search goes on.

A connection towards a goal over several objects that achieves one object's part
ends in a waypoint (``SkillGraph.reach_goal``), a source for further connectors; the
oracle's nearest-neighbour pairing towards the goal ranks sources by the composed
goal's distance, so a waypoint, nearer the goal, is tried first.

With ``workers > 1``, that many calls are kept in flight (a sliding window): the
oldest result is folded into the graph, a new proposal is drawn from the graph as
it then is, and so on, so that a seed and a worker count give the same graph
whatever the timing.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import Field

from mosaic_spec.errors import ConfigError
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
from mosaic_spec.planners.graph import GraphEdge, GraphNode, same_state
from mosaic_spec.planners.mosaic.graph import GOAL, START, MosaicGraph
from mosaic_spec.planners.mosaic.oracle import Arm, BoundaryPair, Oracle, OracleConfig
from mosaic_spec.planners.trace import CallPurpose
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId, SkillResult
from mosaic_spec.verification import Verification

__all__ = ["Mosaic", "MosaicOptions"]


class MosaicOptions(PlannerOptions):
    """Options of the ``mosaic`` planner (the oracle's own settings are `planner.oracle`)."""

    max_verifications: int = Field(5, ge=1)
    """Give up re-simulating candidate paths after this many fail."""
    oracle: OracleConfig = OracleConfig()
    """The oracle's settings, the same for every task: the paper's numbers, and eight of
    its nine switches on (``OracleConfig.paper()`` is the paper's oracle)."""


@dataclass
class _Proposal:
    call: SkillCall
    kind: str
    pair: BoundaryPair | None
    # What the call is for, as the trace records it.
    purpose: CallPurpose
    # For a re-validation: the node re-run, and the connector and its result that reached it.
    validates: GraphNode | None = None
    edge_skill: SkillId | None = None
    edge_result: SkillResult | None = None
    # Whether this is one of Algorithm 1's first calls (every generator once).
    seed: bool = False


@PLANNERS.register("mosaic")
class Mosaic(Planner[MosaicOptions]):
    """The MOSAIC planner: oracle-guided growth of a multigraph of skill trajectories."""

    Options: ClassVar[type[PlannerOptions]] = MosaicOptions

    def solve(self, problem: Problem, evaluator: Evaluator, budget: Budget,
              rng: np.random.Generator,
              progress: ProgressCallback | None = None) -> PlanResult:
        """Run Algorithm 1 until a verified path exists or the budget is spent."""
        clock = Clock(evaluator, budget, problem.start)
        arms = [Arm(name, kind) for name, skill in problem.skills.items()
                for kind in skill.roles]
        oracle = Oracle(self.options.oracle, arms, problem.goal.distance,
                        problem.goal.part_holds)
        graph = MosaicGraph(problem.start)
        if problem.goal.holds(problem.start):
            graph.join_goal(START)
        state = _SolveState(problem, evaluator, clock, oracle, graph, rng)
        message = "time limit reached"
        try:
            state.queue_seed_generators()
            while (spent := clock.spent()) is None:
                if not state.seeding and graph.has_path():
                    verified = state.verify_best()
                    if verified is not None:
                        evaluator.abandon()
                        steps, verification = verified
                        return finish(evaluator, clock, solved=True, message="solved",
                                      steps=steps, verification=verification, graph=graph)
                    failures = len(evaluator.stats.verification_failures)
                    if failures >= self.options.max_verifications:
                        message = "too many candidate paths failed the end-to-end replay"
                        break
                    continue
                if not state.advance():
                    message = clock.spent() or message  # interrupted, or out of budget
                    break
                if progress is not None and not state.seeding:
                    progress(state.progress(clock.elapsed()))
            else:
                message = spent
        except SolveStopped as stop:  # a skill raised; an interrupt is the clock's token
            evaluator.abandon()
            return finish_stopped(evaluator, clock, stop, graph)
        evaluator.abandon()
        return finish(evaluator, clock, solved=False, message=message, graph=graph)


class _SolveState:
    """The mutable state of one solve, kept out of the planner object."""

    def __init__(self, problem: Problem, evaluator: Evaluator, clock: Clock, oracle: Oracle,
                 graph: MosaicGraph, rng: np.random.Generator) -> None:
        self.problem = problem
        self.evaluator = evaluator
        self.clock = clock
        self.oracle = oracle
        self.graph = graph
        self.rng = rng
        # Algorithm 1's first calls, one per generator, before the loop proper.
        self.seeds: deque[_Proposal] = deque()
        # Re-validations owed by successful connections; they are submitted before any
        # new proposal, since each completes an edge the graph is waiting for.
        self.pending: list[_Proposal] = []
        # Proposals submitted and not folded yet, oldest first (the evaluator's order).
        self.in_flight: deque[_Proposal] = deque()
        # Generators seen to start an island where they are given (the task's start when
        # given none), which may grow islands from the furthest node instead.
        self.anchored: set[SkillId] = set()

    @property
    def seeding(self) -> bool:
        """Whether Algorithm 1's first calls (every generator once) are still running."""
        return bool(self.seeds) or any(p.seed for p in self.in_flight)

    def _seed(self) -> int:
        return int(self.rng.integers(2**31 - 1))

    def _generator_call(self, name: SkillId) -> _Proposal:
        skill = self.problem.skills[name]
        theta = skill.sample_theta(self.rng)
        start = None
        if name in self.anchored:  # its islands start where it is given: from the furthest
            furthest = self.oracle.furthest(self.graph)
            start = None if furthest is None else self.graph.nodes[furthest].end
        return _Proposal(SkillCall(name, "generator", start, None, theta, self._seed()),
                         "generator", None, CallPurpose("island"))

    def queue_seed_generators(self) -> None:
        """Algorithm 1, lines 2-7: one call of every generator, drawn now, run first."""
        for arm in self.oracle.arms:
            if arm.kind == "generator":
                proposal = self._generator_call(arm.skill)
                proposal.seed = True
                self.seeds.append(proposal)

    def _admissible(self, skill_name: SkillId) -> Callable[[BoundaryPair], bool]:
        skill = self.problem.skills[skill_name]
        graph, goal = self.graph, self.problem.goal

        def admissible(pair: BoundaryPair) -> bool:
            if pair.target == GOAL and (pair.source, skill_name) in graph.progressed:
                return False
            source = graph.nodes[pair.source].end
            aim = self.oracle.aim(graph, pair)
            return skill.precheck(source, goal if aim is None else aim) is None

        return admissible

    def _pairs(self, skill: SkillId, taken: set[BoundaryPair]) -> list[BoundaryPair]:
        return [p for p in self.oracle.candidate_pairs(self.graph, self._admissible(skill))
                if p not in taken]

    def _connection(self, arm: Arm, pair: BoundaryPair) -> _Proposal:
        source = self.graph.nodes[pair.source].end
        target = self.oracle.aim(self.graph, pair)
        theta = self.problem.skills[arm.skill].sample_theta(self.rng)
        call = SkillCall(arm.skill, "connector", source, target, theta, self._seed())
        reached = pair.source in self.graph.reachable_from_start()
        return _Proposal(call, "connector", pair,
                         CallPurpose("connect", pair.source, pair.target, reached))

    def _propose_connection(self, taken: set[BoundaryPair]) -> _Proposal | None:
        """The paper's choice: the connector with the highest U that has a pair, and its
        pair; connectors without one are passed over in turn."""
        tried: list[SkillId] = []
        while True:
            arm = self.oracle.choose_skill("connector", self.rng, exclude=tried)
            if arm is None:
                return None
            pair = self.oracle.choose_boundaries(self.graph, self._pairs(arm.skill, taken),
                                                 self.rng)
            if pair is not None:
                taken.add(pair)
                return self._connection(arm, pair)
            tried.append(arm.skill)

    def _propose_focused_connection(self, taken: set[BoundaryPair]) -> _Proposal | None:
        """With a pair-narrowing switch on: every connector's pairs first, narrowed across
        connectors (:meth:`Oracle.focus_pairs`), then the connector with the highest U
        among those left a pair."""
        arms = [a for a in self.oracle.arms if a.kind == "connector"]
        pairs_of = self.oracle.focus_pairs(
            self.graph, {a.skill: self._pairs(a.skill, taken) for a in arms})
        return self._connection_among(arms, pairs_of, taken)

    def _connection_among(self, arms: list[Arm], pairs_of: dict[SkillId, list[BoundaryPair]],
                          taken: set[BoundaryPair]) -> _Proposal | None:
        """The connector with the highest U among ``arms`` that ``pairs_of`` leaves a pair,
        and its pair (nearest or random); None if none has one."""
        arm = self.oracle.choose_skill("connector", self.rng,
                                       exclude=[a.skill for a in arms if not pairs_of[a.skill]])
        if arm is None:
            return None
        pair = self.oracle.choose_boundaries(self.graph, pairs_of[arm.skill], self.rng)
        assert pair is not None  # the arm was chosen among those with a pair
        taken.add(pair)
        return self._connection(arm, pair)

    def _propose_progress(self, taken: set[BoundaryPair]) -> _Proposal | None:
        """A connection towards a goal of several parts from where the most of them hold,
        by the connector with the highest U among those that admit one, if any does
        (:attr:`OracleConfig.goal_parts_first`)."""
        arms = [a for a in self.oracle.arms if a.kind == "connector"]
        if not arms or not self.oracle.config.goal_parts_first:
            return None
        pairs_of = self.oracle.progress_pairs(
            self.graph, {a.skill: self._pairs(a.skill, taken) for a in arms})
        return self._connection_among(arms, pairs_of, taken)

    def _propose(self, taken: set[BoundaryPair]) -> _Proposal | None:
        progress = self._propose_progress(taken)
        if progress is not None:
            return progress
        if self.oracle.choose_kind(self.graph) == "connector":
            proposal = (self._propose_focused_connection(taken) if self.oracle.focuses_pairs
                        else self._propose_connection(taken))
            if proposal is not None:
                return proposal
        arm = self.oracle.choose_skill("generator", self.rng)
        return None if arm is None else self._generator_call(arm.skill)

    def _next_proposal(self) -> _Proposal | None:
        if self.seeds:
            return self.seeds.popleft()
        if self.pending:
            return self.pending.pop(0)
        taken = {p.pair for p in self.in_flight if p.pair is not None}
        return self._propose(taken)

    def advance(self) -> bool:
        """Algorithm 1, lines 9-21, as a sliding window: keep ``workers`` calls in flight,
        then fold the oldest one's result into the graph.

        Results are folded in proposal order and each new proposal is drawn right after a
        fold, so that a seed and a worker count give the same graph whatever the timing.

        Returns:
            False if the deadline passed first (the calls in flight are abandoned).

        Raises:
            ConfigError: If nothing can be proposed and nothing is running: the library has
                no generator and no connector admits any pair.
        """
        while self.clock.can_submit():
            proposal = self._next_proposal()
            if proposal is None:
                break
            self.clock.submit(proposal.call, proposal.purpose)
            self.in_flight.append(proposal)
        if not self.in_flight:
            if self.clock.spent() is not None:
                return False
            raise ConfigError("the skill library has no generator and no admissible pair",
                              code="no_generator")
        got = self.clock.next_result()
        if got is None:
            self.in_flight.clear()
            return False
        # Validation calls count as generator evaluations: they are physics rollouts.
        self._fold(self.in_flight.popleft(), got[1], self.pending)
        return True

    def _fold(self, proposal: _Proposal, result: SkillResult,
              revalidate: list[_Proposal]) -> None:
        graph, call = self.graph, proposal.call
        if proposal.validates is not None:
            assert proposal.pair is not None
            self.oracle.record(call.skill, "generator", result.ok)
            if result.ok:
                key = graph.add_node(call.skill, result, validates=proposal.validates.key)
                self.clock.trace.made_node(result, key)
                self._join_goal(key)
                assert proposal.edge_skill is not None and proposal.edge_result is not None
                graph.add_edge(proposal.pair.source, key, proposal.edge_skill,
                               proposal.edge_result)
            else:
                graph.record_pair_failure(proposal.pair.source, proposal.pair.target)
            return
        if proposal.kind == "generator":
            if not result.ok:
                self.oracle.record(call.skill, "generator", False)
                return
            if call.start is None and same_state(result.start, self.problem.start):
                self.anchored.add(call.skill)
            key = graph.add_node(call.skill, result)
            self.clock.trace.made_node(result, key)
            self._join_goal(key)
            useful = not self.oracle.config.islands_need_a_way_in or self._has_way_in(key)
            self.oracle.record(call.skill, "generator", useful)
            return
        self.oracle.record(call.skill, "connector", result.ok)
        assert proposal.pair is not None
        if not result.ok:
            graph.record_pair_failure(proposal.pair.source, proposal.pair.target)
            return
        if proposal.pair.target == GOAL:
            reached = graph.reach_goal(proposal.pair.source, call.skill, result,
                                       self.problem.goal)
            if reached is None:
                graph.record_pair_failure(proposal.pair.source, GOAL)
            elif reached != GOAL:
                # A part of a goal over several objects: connectors go on from here.
                graph.progressed.add((proposal.pair.source, call.skill))
                self._join_goal(reached)
            return
        node = graph.nodes[proposal.pair.target]
        assert node.skill is not None and node.result is not None and result.end is not None
        purpose = CallPurpose("revalidate", proposal.pair.source, node.key,
                              proposal.pair.source in graph.reachable_from_start())
        revalidate.append(_Proposal(SkillCall(node.skill, "generator", result.end, None,
                                              node.result.theta, self._seed()),
                                    "generator", proposal.pair, purpose, validates=node,
                                    edge_skill=call.skill, edge_result=result))

    def _has_way_in(self, island: str) -> bool:
        """Whether the start reaches ``island``, or some connector's precheck admits a pair
        into it from a node the start reaches (:attr:`OracleConfig.islands_need_a_way_in`).
        Prechecks are cheap tests with no physics, so asking them all costs no call."""
        reached = self.graph.reachable_from_start()
        if island in reached:
            return True
        connectors = [a.skill for a in self.oracle.arms if a.kind == "connector"]
        return any(self._admissible(skill)(BoundaryPair(source, island))
                   for skill in connectors for source in reached)

    def _join_goal(self, key: str) -> None:
        if self.problem.goal.holds(self.graph.nodes[key].end):
            self.graph.join_goal(key)

    def verify_best(self) -> tuple[list[PlanStep], Verification] | None:
        """Re-simulate the best path; on failure drop its weak link and return None."""
        chain = self.graph.cheapest_chain()
        assert chain is not None
        steps, links = self.graph.steps_of(chain)
        stats = self.evaluator.stats
        verification = self.evaluator.verify(steps)
        if verification.ok:
            return steps, verification
        stats.verification_failures.append(verification.message)
        weak = links[verification.weak_link or 0] if links else None
        if isinstance(weak, GraphEdge):
            self.graph.remove_edge(weak)
            self.graph.record_pair_failure(weak.source, weak.target)
        else:
            # A weak node: drop the edge into it, so that the path through it is gone.
            into = next((e for e in chain if isinstance(weak, GraphNode)
                         and e.target == weak.key), chain[0])
            self.graph.remove_edge(into)
            self.graph.record_pair_failure(into.source, into.target)
        return None

    def progress(self, elapsed_s: float) -> Progress:
        """A snapshot for the live display."""
        chain = self.graph.cheapest_chain()
        best = None if chain is None else [
            str(name) for _, name in _chain_skills(self.graph, chain)]
        rates = {f"{a.skill}/{a.kind[:3]}": a.success_rate for a in self.oracle.arms}
        parts = self.problem.goal.part_holds
        met = max(sum(parts(self.graph.nodes[key].end))
                  for key in self.graph.reachable_from_start())
        return Progress(elapsed_s, self.graph.node_count,
                        self.graph.connector_edge_count, self.evaluator.stats.evaluations,
                        rates, best, (met, len(parts(self.problem.start))))


def _chain_skills(graph: MosaicGraph, chain: list[GraphEdge]) -> list[tuple[str, SkillId]]:
    """(kind, skill) of every edge and node along a chain that a skill made."""
    out: list[tuple[str, SkillId]] = []
    for edge in chain:
        if edge.skill is not None:
            out.append(("connector", edge.skill))
        node = graph.nodes.get(edge.target)
        if node is not None and node.skill is not None:
            out.append(("generator", node.skill))
    return out
