"""The call trace and issue 20's oracle switches, on the fake line world (no Drake).

Each switch is shown by the calls it saves: the wasted call happens with the switch
off and not with it on, over a range of seeds (none is picked for its outcome).
"""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.planners.base import Budget, PlanResult
from mosaic_spec.planners.mosaic import Mosaic, MosaicOptions, OracleConfig
from mosaic_spec.planners.mosaic.graph import GOAL, MosaicGraph
from mosaic_spec.planners.mosaic.oracle import Arm, BoundaryPair, Oracle
from mosaic_spec.planners.trace import Spend, TracedCall, spending
from mosaic_spec.registry import PLANNERS
from mosaic_spec.results import SkillId

from .fakes import FakeEvaluator, ok, state

SEEDS = range(12)
# Every pairing switch off: the paper's oracle, against which each switch is measured.
PAPER = {name: False for name, f in OracleConfig.model_fields.items() if f.annotation is bool}


def solve_mosaic(seed: int, workers: int = 1, **switches: bool) -> PlanResult:
    """MOSAIC on the fake world with the paper's pairing, but for ``switches``."""
    evaluator = FakeEvaluator(workers=workers)
    planner = Mosaic(MosaicOptions(oracle=OracleConfig(**{**PAPER, **switches})))
    return planner.solve(evaluator.problem, evaluator, Budget(30.0, max_evaluations=300),
                         np.random.default_rng(seed))


@pytest.mark.parametrize("name", ["mosaic", "roadmap", "incremental_roadmap", "options",
                                  "cem"])
@pytest.mark.parametrize("workers", [1, 2])
def test_every_call_is_traced_once_and_the_kinds_add_up(name: str, workers: int):
    cls = PLANNERS.get(name)
    for seed in range(3):
        evaluator = FakeEvaluator(workers=workers)
        result = cls(cls.Options()).solve(evaluator.problem, evaluator,
                                          Budget(30.0, max_evaluations=120),
                                          np.random.default_rng(seed))
        trace = result.trace
        assert [c.index for c in trace] == list(range(result.stats.evaluations))
        assert [c.skill for c in trace] == [str(c.skill) for c in evaluator.calls]
        by_kind = spending(trace)
        assert sum(len(calls) for calls in by_kind.values()) == result.stats.evaluations
        on_path = by_kind[Spend.ON_PATH]
        assert len(on_path) == len(result.steps)
        assert [c.skill for c in on_path] == [str(s.skill) for s in result.steps]


def test_a_mosaic_trace_names_boundaries_objects_and_nodes():
    result = solve_mosaic(0)
    first = result.trace[0]
    assert first.purpose == "island" and first.skill == "pick" and first.node == "n0"
    assert first.object == "plate" and first.xy_start is not None
    connections = [c for c in result.trace if c.purpose == "connect"]
    assert connections and all(c.source is not None and c.target is not None
                               for c in connections)
    assert any(c.target == GOAL for c in connections)
    revalidated = [c for c in result.trace if c.purpose == "revalidate" and c.ok]
    assert revalidated and all(c.node is not None and c.target is not None
                               for c in revalidated)
    assert result.graph is not None
    keys = {n["key"] for n in result.graph.to_json()["nodes"]}
    assert {c.node for c in result.trace if c.node} <= keys


def test_the_kinds_follow_their_definitions():
    def call(index: int, **fields: object) -> TracedCall:
        base = {"index": index, "skill": "push", "role": "connector", "ok": False,
                "wall_s": 1.0, "purpose": "connect", "source": "start", "target": "n0",
                "source_reached": True}
        return TracedCall.model_validate({**base, **fields})

    trace = [
        call(0, skill="pick", role="generator", purpose="island", source=None, target=None,
             ok=True, node="n0"),
        call(1, reason="trajopt_failed"),                     # first failure of the pair
        call(2, reason="trajopt_failed"),                     # repeats it
        call(3, skill="transport", source="n0", target="goal", source_reached=False,
             ok=True),
        call(4, skill="pick", role="generator", purpose="island", source=None, target=None,
             reason="not_applicable"),
        call(5, ok=True),
        call(6, skill="pick", role="generator", purpose="revalidate", ok=True, node="n1"),
        call(7, skill="pick", role="generator", purpose="island", source=None, target=None,
             ok=True, node="n2"),
    ]
    kinds = {c.index: kind for kind, calls in spending(trace).items() for c in calls}
    assert kinds == {0: Spend.UNUSED, 1: Spend.FAILED_CONNECTION, 2: Spend.REPEATED_PAIR,
                     3: Spend.UNREACHED_SOURCE, 4: Spend.NOT_APPLICABLE, 5: Spend.UNUSED,
                     6: Spend.REVALIDATION, 7: Spend.UNCONNECTED_ISLAND}


# -- the switches ---------------------------------------------------------------------------


def _spent(switch: str, on: bool, kind: Spend) -> int:
    return sum(len(spending(solve_mosaic(seed, **{switch: on}).trace)[kind])
               for seed in SEEDS)


def test_reachable_sources_first_spends_no_call_out_of_an_unreached_island():
    assert _spent("reachable_sources_first", False, Spend.UNREACHED_SOURCE) > 0
    assert _spent("reachable_sources_first", True, Spend.UNREACHED_SOURCE) == 0


def test_reachable_sources_first_drops_pairs_only_while_a_reachable_one_exists():
    oracle = Oracle(OracleConfig.paper(reachable_sources_first=True), [], lambda s: 0.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(SkillId("pick"), ok("pick", state(1.0), state(1.0, True), {}))
    to_goal = BoundaryPair("n0", GOAL)
    focused = oracle.focus_pairs(graph, {"push": [BoundaryPair("start", "n0")],
                                         "transport": [to_goal]})
    assert focused == {"push": [BoundaryPair("start", "n0")], "transport": []}
    assert oracle.focus_pairs(graph, {"push": [], "transport": [to_goal]}) == {
        "push": [], "transport": [to_goal]}


def test_reachable_sources_only_never_connects_out_of_an_unreached_node():
    assert _spent("reachable_sources_only", False, Spend.UNREACHED_SOURCE) > 0
    assert _spent("reachable_sources_only", True, Spend.UNREACHED_SOURCE) == 0
    oracle = Oracle(OracleConfig.paper(), [], lambda s: 0.0)
    strict = Oracle(OracleConfig(reachable_sources_only=True), [], lambda s: 0.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(SkillId("pick"), ok("pick", state(1.0), state(1.0, True), {}))
    only_unreached = {"push": [], "transport": [BoundaryPair("n0", GOAL)]}
    assert oracle.focus_pairs(graph, only_unreached) == only_unreached
    assert strict.focus_pairs(graph, only_unreached) == {"push": [], "transport": []}


def test_untried_pairs_first_keeps_a_failed_pair_until_nothing_new_is_left():
    oracle = Oracle(OracleConfig.paper(untried_pairs_first=True), [], lambda s: 0.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(SkillId("pick"), ok("pick", state(1.0), state(1.0, True), {}))
    graph.add_node(SkillId("pick"), ok("pick", state(1.1), state(1.1, True), {}))
    failed, untried = BoundaryPair("start", "n0"), BoundaryPair("start", "n1")
    graph.record_pair_failure("start", "n0")
    assert oracle.focus_pairs(graph, {"push": [failed, untried]}) == {"push": [untried]}
    assert oracle.focus_pairs(graph, {"push": [failed]}) == {"push": [failed]}
    # Across connectors too: a pair failed by one is not offered to another while an
    # untried one is left (a pair is its two boundaries).
    assert oracle.focus_pairs(graph, {"push": [failed], "transport": [untried]}) == {
        "push": [], "transport": [untried]}


def test_islands_need_a_way_in_counts_an_island_no_connector_can_enter_as_a_failure():
    # On the line, a pick island starts with the plate free at x in [1.0, 1.2), which a
    # push from the start can enter; one that starts with the plate held, none can.
    from mosaic_spec.planners.mosaic.planner import _SolveState

    evaluator = FakeEvaluator()
    problem = evaluator.problem
    config = OracleConfig.paper(islands_need_a_way_in=True)
    arms = [Arm(name, kind) for name, skill in problem.skills.items() for kind in skill.roles]
    oracle = Oracle(config, arms, problem.goal.distance, problem.goal.part_holds)
    graph = MosaicGraph(problem.start)
    solve = _SolveState(problem, evaluator, None, oracle, graph,  # type: ignore[arg-type]
                        np.random.default_rng(0))
    enterable = graph.add_node(SkillId("pick"), ok("pick", state(1.1), state(1.1, True), {}))
    assert solve._has_way_in(enterable)
    # An island that starts with the plate held: push refuses a held target, and
    # transport a state target, so no reached node admits a way in.
    sealed = graph.add_node(SkillId("pick"), ok("pick", state(1.1, True), state(1.1, True),
                                                 {}))
    assert not solve._has_way_in(sealed)
    # The start reaches an island that starts where the start is (an identity join).
    joined = graph.add_node(SkillId("pick"), ok("pick", problem.start, state(0.0, True), {}))
    assert solve._has_way_in(joined)


@pytest.mark.parametrize("switch", [True, False])
def test_a_sealed_island_is_no_success_of_its_generator_with_the_switch_on(switch: bool):
    from mosaic_spec.planners.base import SkillCall
    from mosaic_spec.planners.budget import Clock
    from mosaic_spec.planners.mosaic.planner import _Proposal, _SolveState
    from mosaic_spec.planners.trace import CallPurpose

    evaluator = FakeEvaluator()
    problem = evaluator.problem
    arms = [Arm(name, kind) for name, skill in problem.skills.items() for kind in skill.roles]
    oracle = Oracle(OracleConfig.paper(islands_need_a_way_in=switch), arms,
                    problem.goal.distance, problem.goal.part_holds)
    clock = Clock(evaluator, evaluator.budget(), problem.start)  # type: ignore[arg-type]
    solve = _SolveState(problem, evaluator, clock, oracle,  # type: ignore[arg-type]
                        MosaicGraph(problem.start), np.random.default_rng(0))
    pick = SkillId("pick")

    def fold(start: object) -> None:
        call = SkillCall(pick, "generator", None, None, {"x": 1.1}, 0)
        result = ok("pick", start, state(1.1, True), {"x": 1.1})  # type: ignore[arg-type]
        solve._fold(_Proposal(call, "generator", None, CallPurpose("island")), result, [])

    fold(state(1.1, True))   # starts held: no connector can enter it
    fold(state(1.1))         # starts free at the edge: a push from the start can
    [arm] = [a for a in oracle.arms if a.skill == pick and a.kind == "generator"]
    assert arm.calls == 2 and arm.successes == (1 if switch else 2)
    assert len(solve.graph.islands()) == 2  # the sealed island stays, a target for later


def _reconnections(result: PlanResult) -> int:
    """Connections into an island after a connection from the start had reached it."""
    reached: set[str] = set()
    count = 0
    for call in result.trace:
        if call.purpose == "connect" and call.target in reached:
            count += 1
        if call.purpose == "revalidate" and call.ok and call.source_reached:
            assert call.target is not None
            reached.add(call.target)
    return count


def test_retire_reached_islands_stops_connecting_into_an_island_already_reached():
    off = sum(_reconnections(solve_mosaic(seed)) for seed in SEEDS)
    on = sum(_reconnections(solve_mosaic(seed, retire_reached_islands=True))
             for seed in SEEDS)
    assert off > 0 and on == 0


def _goal_side_edges_while_a_bridge_exists(result: PlanResult) -> int:
    """Connections to the goal from unreached islands after an island already reached
    the goal (so that joining the start to that island was possible)."""
    joined = False
    count = 0
    for call in result.trace:
        if call.purpose != "connect" or call.target != GOAL:
            continue
        if call.source_reached is False:
            count += joined
            joined = joined or call.ok
    return count


def test_bridge_components_joins_the_start_to_the_goal_side_instead_of_growing_it():
    off = sum(_goal_side_edges_while_a_bridge_exists(solve_mosaic(seed)) for seed in SEEDS)
    on = sum(_goal_side_edges_while_a_bridge_exists(solve_mosaic(seed, bridge_components=True))
             for seed in SEEDS)
    assert off > 0 and on == 0


def test_bridge_components_prefers_the_island_that_reaches_the_goal():
    oracle = Oracle(OracleConfig(bridge_components=True), [Arm(SkillId("push"), "connector")],
                    lambda s: 0.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(SkillId("pick"), ok("pick", state(1.0), state(1.0, True), {}))
    graph.add_node(SkillId("pick"), ok("pick", state(1.1), state(1.1, True), {}))
    graph.add_edge("n1", GOAL, SkillId("transport"),
                   ok("transport", state(1.1, True), state(5.0), {}))
    pairs = {"push": [BoundaryPair("start", "n0"), BoundaryPair("start", "n1")],
             "transport": [BoundaryPair("n0", GOAL)]}
    assert oracle.focus_pairs(graph, pairs) == {"push": [BoundaryPair("start", "n1")],
                                                "transport": []}
    assert graph.reaching_goal() == {"n1", GOAL}


@pytest.mark.parametrize("switch", ["bridge_components", "reachable_sources_first",
                                    "retire_reached_islands", "reachable_sources_only",
                                    "islands_need_a_way_in", "untried_pairs_first"])
def test_each_switch_still_solves_with_a_verified_plan(switch: str):
    for seed in SEEDS:
        for workers in (1, 2):
            result = solve_mosaic(seed, workers, **{switch: True})
            assert result.solved and result.verification is not None
            assert [str(s.skill) for s in result.steps] == ["push", "pick", "transport"]


def test_the_pruning_switches_are_on_by_default_and_each_can_be_switched_off():
    config = OracleConfig()
    assert config.reachable_sources_first and config.retire_reached_islands
    assert not config.bridge_components
    options = MosaicOptions.model_validate(
        {"oracle": {"bridge_components": True, "reachable_sources_first": False,
                    "retire_reached_islands": False}})
    assert options.oracle.bridge_components
    assert not (options.oracle.reachable_sources_first or options.oracle.retire_reached_islands)
