"""Goals over several objects on a fake world (no Drake): waypoints, progress, the replay's
check that a placed object stays placed.

Two objects lie at x = 0 and the goal wants both at x >= 5. ``carry[plate]`` and
``carry[can]`` are one connector type acting on each object (as the runtime builds one
instance per object when each call chooses it). Carrying the can knocks a plate already at
the goal back to x = 4, so the only plan carries the can first: the planner must take the
can's part as progress (a waypoint) and must not take a carry that undoes the plate's.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest

from mosaic_spec.planners.base import Budget, SkillCall
from mosaic_spec.planners.graph import GOAL, START, NodeKind, SkillGraph, makes_progress
from mosaic_spec.planners.mosaic.graph import MosaicGraph
from mosaic_spec.planners.mosaic.oracle import Arm, BoundaryPair, Oracle, OracleConfig
from mosaic_spec.reasons import Reason
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId, SkillResult, ThetaRange
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.spec.goal_progress import judge_replay
from mosaic_spec.state import WorldState

from .fakes import FakeEvaluator, ok

Q = np.zeros(1)
OBJECTS = ("plate", "can")
CARRY_CAN = SkillId("carry", "can")


def world(**x: float) -> WorldState:
    return WorldState(Q, Q, {n: np.array([x.get(n, 0.0), 0, 0, 1, 0, 0, 0]) for n in OBJECTS})


def _placed(name: str) -> CompiledCondition:
    return CompiledCondition(lambda s: s.position(name)[0] >= 5.0,
                             lambda s: max(0.0, 5.0 - s.position(name)[0]), f"{name} placed",
                             frozenset({name}), frozenset({name}))


PARTS = tuple(_placed(n) for n in OBJECTS)
GOAL_CONDITION = CompiledCondition(lambda s: all(p.holds(s) for p in PARTS),
                                   lambda s: sum(p.distance(s) for p in PARTS),
                                   "both placed", frozenset(OBJECTS), frozenset(OBJECTS), PARTS)


@dataclass
class Carry:
    id: SkillId
    roles: tuple[str, ...] = ("connector",)

    @property
    def name(self) -> str:
        return str(self.id)

    def sample_theta(self, rng: np.random.Generator) -> dict[str, float]:
        return {"h": float(rng.uniform())}

    def theta_space(self) -> dict[str, ThetaRange]:
        return {"h": ThetaRange(0.0, 1.0)}

    def precheck(self, start: WorldState, target: object) -> tuple[Reason, str] | None:
        obj = self.id.object
        assert obj is not None
        if isinstance(target, WorldState) or start.position(obj)[0] >= 5.0:
            return Reason.NOT_APPLICABLE, "carries to the goal, an object not there yet"
        return None


def run(call: SkillCall) -> SkillResult:
    assert call.start is not None and call.target is None
    obj = call.skill.object
    assert obj is not None
    x = {n: float(call.start.position(n)[0]) for n in OBJECTS}
    if obj == "can" and x["plate"] >= 5.0:
        x["plate"] = 4.0  # the can lands on the plate and knocks it out
    x[obj] = 5.0
    return ok(str(call.skill), call.start, world(**x), call.theta)


@dataclass
class TwoObjectProblem:
    skills: dict[SkillId, Carry] = field(default_factory=lambda: {
        SkillId("carry", n): Carry(SkillId("carry", n)) for n in OBJECTS})
    start: WorldState = field(default_factory=world)
    goal: CompiledCondition = GOAL_CONDITION


@dataclass
class TwoObjectEvaluator(FakeEvaluator):
    problem: TwoObjectProblem = field(default_factory=TwoObjectProblem)  # type: ignore[assignment]

    def evaluate(self, calls: list[SkillCall]) -> list[SkillResult]:
        self.calls.extend(calls)
        results = [run(c) for c in calls]
        for r in results:
            self.stats.record(r)
        return results


@pytest.mark.parametrize("planner", ["mosaic", "roadmap", "incremental_roadmap"])
def test_a_part_of_the_goal_is_a_waypoint_on_the_way(planner: str) -> None:
    cls = PLANNERS.get(planner)
    evaluator = TwoObjectEvaluator()
    result = cls(cls.Options()).solve(evaluator.problem, evaluator,
                                      Budget(30.0, max_evaluations=60), np.random.default_rng(0))
    assert result.solved, result.message
    assert [str(s.skill) for s in result.steps] == ["carry[can]", "carry[plate]"]
    assert result.graph is not None  # every planner here keeps the graph it searched
    assert any(n.get("waypoint") for n in result.graph.to_json()["nodes"])


def test_progress_needs_a_new_part_and_keeps_the_old_ones() -> None:
    assert makes_progress(GOAL_CONDITION, world(), world(can=5.0))
    assert not makes_progress(GOAL_CONDITION, world(plate=5.0), world(can=5.0, plate=4.0))
    assert not makes_progress(GOAL_CONDITION, world(can=5.0), world(can=5.0))


def test_a_connection_that_undoes_a_part_is_neither_goal_nor_waypoint() -> None:
    graph = SkillGraph(world(plate=5.0))
    undone = ok("carry[can]", world(plate=5.0), world(can=5.0, plate=4.0), {})
    assert graph.reach_goal(START, CARRY_CAN, undone, GOAL_CONDITION) is None
    assert graph.node_count == 1
    done = ok("carry[can]", world(plate=5.0), world(can=5.0, plate=5.0), {})
    assert graph.reach_goal(START, CARRY_CAN, done, GOAL_CONDITION) == GOAL


def test_the_nearest_pairing_to_the_goal_prefers_the_waypoint() -> None:
    graph = MosaicGraph(world())
    key = graph.reach_goal(START, CARRY_CAN, ok("carry[can]", world(), world(can=5.0), {}),
                           GOAL_CONDITION)
    assert key is not None and graph.nodes[key].kind is NodeKind.WAYPOINT
    oracle = Oracle(OracleConfig(nearest_neighbour_prob=1.0),
                    [Arm(SkillId("carry", "plate"), "connector")], GOAL_CONDITION.distance)
    pairs = [BoundaryPair(START, GOAL), BoundaryPair(key, GOAL)]
    assert oracle.choose_boundaries(graph, pairs, np.random.default_rng(0)) == pairs[1]
    # A waypoint is a source, never a target, and not an island.
    assert graph.island_count == 1
    assert all(p.target != key for p in oracle.candidate_pairs(graph, lambda p: True))


def _judged(ends: list[WorldState], ran: bool = True) -> tuple[str, int] | None:
    return judge_replay(GOAL_CONDITION, ran=ran, message="" if ran else "diverged",
                        end=ends[-1], step_ends=ends, promised_ends=ends, tolerance=0.05)


def test_the_replay_names_the_step_that_undid_a_placed_object() -> None:
    ends = [world(plate=5.0), world(plate=4.0, can=5.0), world(plate=5.0, can=5.0)]
    assert _judged(ends) == (
        "the replay's step 2 undid 'plate placed', which held after step 1", 1)
    assert _judged([world(can=5.0), world(plate=5.0, can=5.0)]) is None


def test_a_replay_that_misses_the_goal_blames_the_first_step_off_its_promise() -> None:
    promised = [world(can=5.0), world(plate=5.0, can=5.0)]
    reached = [world(can=5.0), world(plate=4.0, can=5.0)]
    assert judge_replay(GOAL_CONDITION, ran=True, message="", end=reached[-1],
                        step_ends=reached, promised_ends=promised, tolerance=0.05) == (
        "the goal does not hold after the replay (distance 1.000)", 1)
    # A step the replay never reached is the weak link, and the simulation's words stand.
    assert judge_replay(GOAL_CONDITION, ran=False, message="diverged", end=promised[0],
                        step_ends=[promised[0], None], promised_ends=promised,
                        tolerance=0.05) == ("diverged", 1)


def test_a_goal_over_one_object_adds_no_waypoints() -> None:
    # The scenario (a) fake: one object, so every goal connection is a goal edge or nothing.
    from mosaic_spec.planners.mosaic import Mosaic, MosaicOptions

    evaluator = FakeEvaluator()
    result = Mosaic(MosaicOptions()).solve(evaluator.problem, evaluator,
                                           Budget(30.0, max_evaluations=300),
                                           np.random.default_rng(0))
    assert result.solved
    assert not any(n.get("waypoint") for n in result.graph.to_json()["nodes"])
