"""MOSAIC's graph, oracle and loop on a fake world (no Drake)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mosaic_spec.planners.mosaic import Mosaic, MosaicOptions, ucb_score
from mosaic_spec.planners.mosaic.graph import MosaicGraph
from mosaic_spec.planners.mosaic.oracle import Arm, Oracle, OracleConfig
from mosaic_spec.results import SkillId

from .fakes import FakeEvaluator, ok, state

G, C = SkillId("g"), SkillId("c")


def solve(seed: int = 0, **kw):
    evaluator = FakeEvaluator(**kw)
    planner = Mosaic(MosaicOptions())
    result = planner.solve(evaluator.problem, evaluator, evaluator.budget(),
                           np.random.default_rng(seed))
    return result, evaluator


def test_ucb_is_the_papers_formula():
    # alpha s + (1 - alpha) sqrt(ln(sum_j (t_j + 1) / (t_i + 1))) + n
    assert ucb_score(0.5, 3, 10, 0.5, 0.0) == pytest.approx(0.25 + 0.5 * math.sqrt(math.log(2.5)))
    assert ucb_score(0.0, 9, 10, 0.5, 0.2) == pytest.approx(0.2)


def test_oracle_prefers_connectors_when_nodes_outnumber_edges():
    oracle = Oracle(OracleConfig(), [Arm(G, "generator"), Arm(C, "connector")],
                    lambda s: 0.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(G, ok("g", state(1.0), state(1.0, True), {}))
    assert oracle.choose_kind(graph) == "connector"
    graph.add_edge("start", "n0", C, ok("c", state(0.0), state(1.0), {}))
    graph.add_node(G, ok("g", state(2.0), state(2.0, True), {}))
    graph.add_edge("n0", "n1", C, ok("c", state(1.0), state(2.0), {}))
    graph.add_edge("n1", "goal", C, ok("c", state(1.0), state(2.0), {}))
    assert oracle.choose_kind(graph) == "generator"


def test_failed_pairs_are_penalised_then_dropped():
    oracle = Oracle(OracleConfig(max_pair_failures=2), [Arm(C, "connector")], lambda s: 1.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(G, ok("g", state(1.0), state(1.0, True), {}))
    pairs = oracle.candidate_pairs(graph, lambda p: True)
    base = {p: oracle.pair_distance(graph, p) for p in pairs}
    graph.record_pair_failure("start", "n0")
    pair = next(p for p in pairs if p.target == "n0" and p.source == "start")
    assert oracle.pair_distance(graph, pair) == pytest.approx(base[pair] + 1.0)
    graph.record_pair_failure("start", "n0")
    assert pair not in oracle.candidate_pairs(graph, lambda p: True)


def test_mosaic_finds_the_push_before_the_pick():
    result, evaluator = solve()
    assert result.solved, result.message
    assert [str(s.skill) for s in result.steps] == ["push", "pick", "transport"]
    assert result.verification is not None and result.verification.ok
    assert evaluator.stats.verifications >= 1


def test_the_same_seed_gives_the_same_graph():
    a, _ = solve(seed=3)
    b, _ = solve(seed=3)
    assert a.graph.to_json() == b.graph.to_json()
    c, _ = solve(seed=4)
    assert c.solved


def test_two_workers_batch_proposals_deterministically():
    a, ev = solve(seed=1, workers=2)
    b, _ = solve(seed=1, workers=2)
    assert a.solved and a.graph.to_json() == b.graph.to_json()
    assert len(ev.calls) >= 2


@pytest.mark.parametrize("workers", [1, 2])
def test_interrupt_returns_the_partial_graph(workers):
    # The stop token, tripped after the third call (as Ctrl-C trips it): no fourth call.
    result, evaluator = solve(stop_after=3, workers=workers)
    assert not result.solved and result.interrupted and result.error is None
    assert result.message == "interrupted"
    assert result.graph.node_count >= 2
    assert result.stats.evaluations == len(evaluator.calls) == 3


def test_revalidated_nodes_do_not_count_as_islands():
    oracle = Oracle(OracleConfig(), [Arm(G, "generator"), Arm(C, "connector")],
                    lambda s: 0.0)
    graph = MosaicGraph(state(0.0))
    graph.add_node(G, ok("g", state(1.0), state(1.0, True), {}))
    graph.add_edge("start", "n0", C, ok("c", state(0.0), state(1.0), {}))
    for _ in range(3):  # each connection brings a re-validated copy of its target
        key = graph.add_node(G, ok("g", state(1.0), state(1.0, True), {}),
                             validates="n0")
        graph.add_edge("start", key, C, ok("c", state(0.0), state(1.0), {}))
    assert graph.node_count == 5 and graph.island_count == 2
    assert oracle.choose_kind(graph) == "generator"


def test_the_default_oracle_is_not_the_papers_and_paper_is():
    switches = [n for n, f in OracleConfig.model_fields.items() if f.annotation is bool]
    assert len(switches) == 9
    on = {n for n in switches if getattr(OracleConfig(), n)}
    assert on == {"reachable_sources_first", "retire_reached_islands", "goal_parts_first",
                  "islands_from_progress", "bystanders_stay", "reachable_sources_only",
                  "islands_need_a_way_in", "untried_pairs_first"}
    paper = OracleConfig.paper(alpha=0.3)
    assert not any(getattr(paper, n) for n in switches) and paper.alpha == 0.3
    assert paper.noise_std == OracleConfig().noise_std


def test_between_chains_of_equal_cost_the_one_found_first_is_the_plan():
    # Two islands, each one connection from the start and one from the goal, at equal cost.
    for first, second in (("a", "b"), ("b", "a")):
        graph = MosaicGraph(state(0.0))
        keys = {}
        for name in (first, second):
            keys[name] = graph.add_node(SkillId(name), ok(name, state(1.0), state(1.0, True), {}))
        for name in (first, second):
            graph.add_edge("start", keys[name], C, ok("c", state(0.0), state(1.0), {}))
            graph.add_edge(keys[name], "goal", C, ok("c", state(1.0, True), state(5.0), {}))
        chain = graph.cheapest_chain()
        assert chain is not None and chain[0].target == keys[first]
        assert graph.costs_from_start()[keys[first]] == graph.costs_from_start()[keys[second]]
