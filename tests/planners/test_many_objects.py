"""Goals of k parts on a fake world (no Drake): calls grow with k, and islands of one
object stay targets while another moves.

k objects lie at x = 0 and the goal wants each at x >= 5. ``carry[o]`` carries object o
to the goal, but fails one call in four (seeded by the call); ``nudge`` is a generator
that moves one object a little, an island that no part of the goal needs (as a
rearrange generator's cleared world is, when nothing blocks).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest

from mosaic_spec.planners.base import Budget, SkillCall
from mosaic_spec.planners.graph import START
from mosaic_spec.planners.mosaic.graph import MosaicGraph
from mosaic_spec.planners.mosaic.oracle import OracleConfig
from mosaic_spec.planners.mosaic.planner import Mosaic, MosaicOptions
from mosaic_spec.reasons import Reason
from mosaic_spec.results import SkillId, SkillResult
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState

from .fakes import FakeEvaluator, fail, ok
from .test_multi_object import Carry

Q = np.zeros(1)
NUDGE, CARRY_O0, CARRY_O1 = SkillId("nudge"), SkillId("carry", "o0"), SkillId("carry", "o1")


def names(k: int) -> tuple[str, ...]:
    return tuple(f"o{i}" for i in range(k))


def world(k: int, **x: float) -> WorldState:
    return WorldState(Q, Q, {n: np.array([x.get(n, 0.0), 0, 0, 1, 0, 0, 0]) for n in names(k)})


def goal_of(k: int) -> CompiledCondition:
    def part(name: str) -> CompiledCondition:
        return CompiledCondition(lambda s: s.position(name)[0] >= 5.0,
                                 lambda s: max(0.0, 5.0 - s.position(name)[0]),
                                 f"{name} placed", frozenset({name}), frozenset({name}))

    parts = tuple(part(n) for n in names(k))
    return CompiledCondition(lambda s: all(p.holds(s) for p in parts),
                             lambda s: sum(p.distance(s) for p in parts), "all placed",
                             frozenset(names(k)), frozenset(names(k)), parts)


@dataclass
class Skill(Carry):
    """The two-object world's carry (its theta), over k objects and a generator."""

    def precheck(self, start: WorldState, target: object) -> tuple[Reason, str] | None:
        obj = self.id.object
        if obj is not None and (isinstance(target, WorldState)
                                or start.position(obj)[0] >= 5.0):
            return Reason.NOT_APPLICABLE, "carries an object not there yet to the goal"
        return None


@dataclass
class KProblem:
    k: int
    skills: dict[SkillId, Skill] = field(default_factory=dict)
    start: WorldState = field(init=False)
    goal: CompiledCondition = field(init=False)

    def __post_init__(self) -> None:
        self.skills = {SkillId("carry", n): Skill(SkillId("carry", n), ("connector",))
                       for n in names(self.k)}
        self.skills[NUDGE] = Skill(NUDGE, ("generator",))
        self.start, self.goal = world(self.k), goal_of(self.k)


def run(call: SkillCall, k: int, fail_rate: float = 0.25) -> SkillResult:
    start = call.start or world(k)
    if call.skill == NUDGE:
        moved = names(k)[int(call.theta["h"] * k) % k]
        return ok("nudge", start, start.with_objects(**{moved: np.array(
            [0.3, 0, 0, 1, 0, 0, 0])}), call.theta)
    if np.random.default_rng(call.seed).uniform() < fail_rate:
        return fail(str(call.skill), start, Reason.TARGET_MISSED, call.theta)
    obj = call.skill.object
    assert obj is not None
    placed = start.with_objects(**{obj: np.array([5.0, 0, 0, 1, 0, 0, 0])})
    return ok(str(call.skill), start, placed, call.theta)


@dataclass
class KEvaluator(FakeEvaluator):
    k: int = 1
    fail_rate: float = 0.25

    def __post_init__(self) -> None:
        self.problem = KProblem(self.k)  # type: ignore[assignment]

    def evaluate(self, calls: list[SkillCall]) -> list[SkillResult]:
        self.calls.extend(calls)
        results = [run(c, self.k, self.fail_rate) for c in calls]
        for r in results:
            self.stats.record(r)
        return results


def _calls(k: int, seed: int, **switches: bool) -> int:
    evaluator = KEvaluator(k=k)
    planner = Mosaic(MosaicOptions(oracle=OracleConfig(**switches)))
    result = planner.solve(evaluator.problem, evaluator, Budget(30.0, max_evaluations=400),
                           np.random.default_rng(seed))
    assert result.solved, result.message
    return result.stats.evaluations


@pytest.mark.parametrize("k", [2, 4])
def test_calls_go_to_the_parts_that_do_not_hold_yet(k: int) -> None:
    seeds = range(6)
    first = [_calls(k, s) for s in seeds]
    paper = [_calls(k, s, goal_parts_first=False) for s in seeds]
    # One generator call opens the search; then about k / 0.75 connections, one per part
    # (a quarter of them fail and are tried again).
    assert float(np.median(first)) <= 1 + 2 * k
    assert sum(first) < sum(paper)


def test_the_cost_grows_about_linearly_in_the_parts() -> None:
    medians = [float(np.median([_calls(k, s) for s in range(6)])) for k in (1, 2, 4)]
    per_part = [m / k for m, k in zip(medians, (1, 2, 4), strict=True)]
    assert max(per_part) <= 2.5 * min(per_part), medians


def test_an_island_of_one_object_is_aimed_at_with_the_others_where_the_source_has_them():
    graph = MosaicGraph(world(2))
    island = graph.add_node(SkillId("lift", "o0"),
                            ok("lift[o0]", world(2, o0=1.0), world(2, o0=2.0), {}))
    moved = ok("carry[o1]", world(2), world(2, o1=5.0), {})
    source = graph.add_node(CARRY_O1, moved)
    aim = graph.aimed_start(source, island)
    assert aim.position("o0")[0] == 1.0  # the island's own object where the island starts
    assert aim.position("o1")[0] == 5.0  # the other where the source left it
    assert graph.nodes[START].end.position("o1")[0] == 0.0


def test_a_path_through_an_island_pays_for_the_island() -> None:
    from mosaic_spec.planners.graph import GOAL

    graph = MosaicGraph(world(1))
    aside = ok("nudge", world(1), world(1, o0=0.3), {})
    aside.cost = 5.0
    island = graph.add_node(NUDGE, aside)  # joined to the start at no cost
    via = ok("carry[o0]", world(1, o0=0.3), world(1, o0=5.0), {})
    direct = ok("carry[o0]", world(1), world(1, o0=5.0), {})
    via.cost, direct.cost = 1.0, 3.0
    graph.add_edge(island, GOAL, CARRY_O0, via)
    graph.add_edge(START, GOAL, CARRY_O0, direct)
    chain = graph.cheapest_chain()
    assert chain is not None and [e.source for e in chain] == [START]


@dataclass
class _Hand(Skill):
    """``grab``: a generator that lifts the plate ``p`` where it can be lifted (an island of
    the plate alone); ``reach``: a connector to world states that slides the plate to where
    the target has it; ``carry[p]``: carries the held plate to the goal. The cans'
    carries refuse while the plate is held, as rearrange does."""

    def precheck(self, start: WorldState, target: object) -> tuple[Reason, str] | None:
        if self.name == "reach":
            return None if isinstance(target, WorldState) else (Reason.NOT_APPLICABLE, "")
        if self.name == "carry[p]":
            ok_ = start.grasped == "p" and not isinstance(target, WorldState)
            return None if ok_ else (Reason.NOT_APPLICABLE, "needs the plate held")
        if start.grasped is not None:
            return Reason.NOT_APPLICABLE, "holding the plate"
        return super().precheck(start, target)


def _plate_world(k: int) -> WorldState:
    base = world(k)
    return base.with_objects(p=np.array([0.0, 0, 0, 1, 0, 0, 0]))


@dataclass
class PlateEvaluator(FakeEvaluator):
    k: int = 2

    def __post_init__(self) -> None:
        problem = KProblem(self.k)
        hands = [_Hand(n, s.roles) for n, s in problem.skills.items() if n != NUDGE]
        hands += [_Hand(SkillId("grab"), ("generator",)), _Hand(SkillId("reach"), ("connector",)),
                  _Hand(SkillId("carry", "p"), ("connector",))]
        problem.skills = {hand.id: hand for hand in hands}
        problem.start = _plate_world(self.k)
        parts = (*goal_of(self.k).parts, CompiledCondition(
            lambda s: s.position("p")[0] >= 5.0 and s.grasped is None,
            lambda s: max(0.0, 5.0 - s.position("p")[0]), "p placed", frozenset({"p"}),
            frozenset({"p"})))
        problem.goal = CompiledCondition(lambda s: all(q.holds(s) for q in parts),
                                         lambda s: sum(q.distance(s) for q in parts),
                                         "all placed", frozenset(), frozenset(), parts)
        self.problem = problem  # type: ignore[assignment]

    def evaluate(self, calls: list[SkillCall]) -> list[SkillResult]:
        self.calls.extend(calls)
        results = [self._run(c) for c in calls]
        for r in results:
            self.stats.record(r)
        return results

    def _run(self, call: SkillCall) -> SkillResult:
        # An island of its own choosing starts with the plate where it can be lifted, as
        # a pick's overhang island does.
        start = call.start or self.problem.start.with_objects(
            p=np.array([1.0, 0, 0, 1, 0, 0, 0]))
        if call.skill == SkillId("grab"):
            if start.position("p")[0] != 1.0:
                return fail("grab", start, Reason.NOT_APPLICABLE, call.theta)
            return ok("grab", start, WorldState(Q, Q, dict(start.X_WO), "p"), call.theta)
        if call.skill == SkillId("reach"):  # slides the plate to where the target has it
            assert call.target is not None
            return ok("reach", start, start.with_objects(p=call.target.X_WO["p"]), call.theta)
        if call.skill == SkillId("carry", "p"):
            end = WorldState(Q, Q, dict(start.X_WO), None).with_objects(
                p=np.array([5.0, 0, 0, 1, 0, 0, 0]))
            return ok("carry[p]", start, end, call.theta)
        return run(call, self.k)


def _plate_calls(seed: int, **switches: bool) -> int:
    evaluator = PlateEvaluator(k=2)
    planner = Mosaic(MosaicOptions(oracle=OracleConfig(**switches)))
    result = planner.solve(evaluator.problem, evaluator, Budget(30.0, max_evaluations=120),
                           np.random.default_rng(seed))
    assert result.solved, result.message
    return len(evaluator.calls)


def test_a_part_the_furthest_node_cannot_serve_falls_back_to_islands() -> None:
    # Once the cans are placed, no connection towards the goal is left from there: the
    # plate needs its island, reached from there. Progress from nodes where fewer parts
    # hold would only place the cans again elsewhere in the graph; the fallback is the
    # paper's oracle, and the calls that went first still count.
    seeds = range(8)
    first = [_plate_calls(s) for s in seeds]
    paper = [_plate_calls(s, goal_parts_first=False) for s in seeds]
    assert min(first) == 7  # two cans, then reach, grab and carry: the plan's five + 2
    # Connections go on from where the cans are placed (8 over 8 seeds; 32.5 without).
    assert float(np.median(first)) <= 9 < float(np.median(paper))


def test_an_island_that_starts_where_it_is_given_grows_from_the_furthest_node() -> None:
    # nudge, called without a start, begins at the task's start: once a part holds, its
    # islands are grown from where the most parts hold, and carry what is done (the
    # paper's pairing, so that islands are grown between the connections).
    grown = []
    for seed in range(6):
        evaluator = KEvaluator(k=4)
        planner = Mosaic(MosaicOptions(oracle=OracleConfig(goal_parts_first=False)))
        planner.solve(evaluator.problem, evaluator, Budget(30.0, max_evaluations=400),
                      np.random.default_rng(seed))
        grown += [c for c in evaluator.calls if c.skill == NUDGE and c.start is not None]
    assert grown, "no island was grown from a node where a part holds"
    assert all(any(c.start.position(n)[0] >= 5.0 for n in names(4)) for c in grown)
