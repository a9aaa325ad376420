"""The MOSAIC oracle: which skill to try next, and between which boundaries.

* The graph's node-to-edge ratio chooses between growing a generator node
  (low ratio) and a connector edge (high ratio).
* Each skill of that kind is scored by the paper's
  ``U(s_i) = alpha * s_i + (1 - alpha) * sqrt(ln(sum_j (t_j + 1) / (t_i + 1))) + n``,
  with ``s_i`` its success rate, ``t_i`` its invocation count, ``n ~ N(0, noise_std^2)``.
* Connector boundaries are paired at random (exploration) or by nearest
  neighbour (exploitation); pairs that failed before are pushed away by a
  penalty and dropped after ``max_pair_failures``.

No task-specific tuning: everything here depends only on the graph and the
skills' statistics.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from mosaic_spec.planners.mosaic.graph import GOAL, START, MosaicGraph
from mosaic_spec.results import SkillId
from mosaic_spec.state import WorldState, state_distance

__all__ = ["Arm", "BoundaryPair", "Oracle", "OracleConfig", "ucb_score"]


class OracleConfig(BaseModel):
    """The MOSAIC oracle (``planner.options.oracle``), the same for every task (nothing
    here is tuned per task).

    The numbers (``alpha`` to ``max_pair_failures``) are the paper's oracle: its score
    U(sigma), its node-to-edge rule and its boundary pairing. The switches after them are
    this implementation's changes to the pairing, eight of the nine on by default, so the
    defaults are *not* the paper's oracle: :meth:`paper` is, every switch off.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)

    alpha: Annotated[float, Field(ge=0, le=1)] = 0.5
    """Weight of a skill's success rate against its exploration bonus in U(sigma)."""
    noise_std: Annotated[float, Field(ge=0)] = 1.0
    """Standard deviation of the noise n ~ N(0, sigma^2) added to U(sigma); 1 in the paper."""
    node_edge_ratio: Annotated[float, Field(gt=0)] = 1.0
    """Above this nodes-to-edges ratio the oracle adds connector edges; below it, generator
    nodes."""
    nearest_neighbour_prob: Annotated[float, Field(ge=0, le=1)] = 0.5
    """Probability of nearest-neighbour (exploitation) rather than random boundary pairing."""
    pair_failure_penalty: Annotated[float, Field(ge=0)] = 1.0
    """Added to a pair's pairing distance per previous failure, so repeated failures fade."""
    max_pair_failures: Annotated[int, Field(ge=1)] = 3
    """A boundary pair that failed this often is not proposed again."""
    # The switches below are changes to the pairing inside the paper's oracle (its arms,
    # and its ratio rule are untouched; islands_need_a_way_in changes what counts as a
    # generator's success in its score). Each is tested by showing the call it saves and
    # can be switched off. On by default: the ones that only drop calls which cannot join
    # a path here (reachable_sources_first, reachable_sources_only, retire_reached_islands,
    # islands_need_a_way_in, untried_pairs_first) and the three for goals over several
    # objects (goal_parts_first, islands_from_progress, bystanders_stay); off:
    # bridge_components, which narrows the search further.
    bridge_components: bool = False
    """Prefer pairs that join the start's component to the goal's: from a node the start
    reaches to the goal, or to an island that already reaches the goal. When any connector
    admits such a pair, only such pairs are proposed (the skill is still chosen by U among
    the connectors that admit one); otherwise pairing is as the paper's. Off by default:
    the paper's oracle pairs without regard to the components."""
    reachable_sources_first: bool = True
    """Connect out of nodes the start reaches while any connector admits such a pair.
    An edge out of an island the start does not reach is never on a path here: a
    connection into an island re-runs its generator from the state reached, and that
    re-run is a new node without the island's out-edges (seen: 7 of 8 Transport calls of
    scenario (d) seed 0 were from such islands). On by default; off, the oracle pairs any
    node's end with any target, as the paper's did."""
    goal_parts_first: bool = True
    """For a goal over several objects: while a connector admits a pair towards the goal
    from a node the start reaches where the most parts of the goal hold (of all the nodes
    it reaches), that pair is proposed first, before any island is grown, so each
    object's part is worked on from where the others already are and calls go to the
    parts that do not hold yet (a goal of k parts takes k such calls when each
    succeeds). When no such pair is left (each failed too often, or no connector admits
    one), the oracle is the paper's, but for its connections: while any connector admits
    a pair out of such a furthest node (into an island), only those are proposed. No
    effect on a goal of one part."""
    islands_from_progress: bool = True
    """For a goal over several objects: a generator whose islands start where it is given
    (one that, called without a start, began at the task's start) is called from the
    furthest node instead, the reached node where the most parts hold (the cheapest of
    them), once that is not the start: its island then carries the parts already done,
    where one grown from the start would need them all done again. No effect on a goal of
    one part, or before any part holds."""
    bystanders_stay: bool = True
    """A connection into an island aims at the island's start for the objects the island
    moves, and leaves every other object where its source has it (the island is then
    re-run from the state reached, which says whether they are in its way). So an island
    of one object stays a target while other objects move: a plate's pick island is not
    left behind once a can is in its tray. Off, a connection aims at the island's whole
    start, every other object back where the island found it, as the paper's single-object
    tasks need no more."""
    retire_reached_islands: bool = True
    """Stop offering an island as a connector target once a connection reached it (its
    re-validated copy is in the graph and the start reaches that copy). On by default;
    off, the island is offered again, so that a second connection into it from the start
    can repeat the first one."""
    reachable_sources_only: bool = True
    """Never connect out of a node the start does not reach: ``reachable_sources_first``
    without its fallback. When no connector admits a pair out of a reached node, the
    oracle grows a generator node instead. Such an edge can never be on a path (see
    ``reachable_sources_first``), so the fallback only spent calls (seen: 46 of MOSAIC's
    230 calls on scenario (d), transports to the goal out of pick islands nothing
    reached). Off, the fallback pairs any node's end, as the paper's did."""
    islands_need_a_way_in: bool = True
    """An island counts as a success of its generator, in U(sigma)'s s_i, only when the
    start reaches it, or some connector's precheck admits a pair into it from a node the
    start reaches. An island that no connector can enter is, for now, no use to the
    search, so the generator that keeps making such islands is chosen less. The island
    stays in the graph, a target once a reached node admits a way in. Off, every island
    the rollout validated is a success, as in the paper."""
    untried_pairs_first: bool = True
    """A pair that failed once is proposed again only when no connector admits an
    untried pair, so that a repeat from the same two states waits until there is
    nothing new to try (the paper retries a failed pair, pushed away by
    ``pair_failure_penalty``, up to ``max_pair_failures`` times). A pair is the two
    boundaries, whichever connector failed on it. It applies to the connections the
    ratio rule proposes; the progress pairs of ``goal_parts_first`` (towards the goal
    from the furthest nodes) keep the paper's retries."""

    @classmethod
    def paper(cls, **numbers: float) -> OracleConfig:
        """The paper's oracle: every switch off (``numbers`` may set ``alpha`` and the
        other numbers)."""
        switches = {name: False for name, field in cls.model_fields.items()
                    if field.annotation is bool}
        return cls.model_validate({**switches, **numbers})

Kind = Literal["generator", "connector"]


def ucb_score(success_rate: float, calls: int, total: int, alpha: float, noise: float) -> float:
    """The paper's U(sigma_i) for one skill.

    Args:
        success_rate: s_i.
        calls: t_i.
        total: sum over skills j of (t_j + 1).
        alpha: Weight of the success rate.
        noise: The sampled n.
    """
    return alpha * success_rate + (1 - alpha) * math.sqrt(math.log(total / (calls + 1))) + noise


@dataclass
class Arm:
    """A (skill, role) pair the oracle chooses among, with its statistics."""

    skill: SkillId
    kind: Kind
    calls: int = 0
    successes: int = 0

    @property
    def success_rate(self) -> float:
        """s_i (0 before the first call)."""
        return self.successes / self.calls if self.calls else 0.0


@dataclass(frozen=True)
class BoundaryPair:
    """A connector's boundaries: a node whose end it starts from, and a node or the goal."""

    source: str
    target: str


@dataclass
class Oracle:
    """Chooses the next skill and boundaries.

    Args:
        config: The oracle's settings.
        arms: The skills with their roles.
        goal_distance: The goal condition's distance function.
    """

    config: OracleConfig
    arms: list[Arm]
    goal_distance: Callable[[WorldState], float]
    part_holds: Callable[[WorldState], tuple[bool, ...]] | None = None
    _by_key: dict[tuple[SkillId, Kind], Arm] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._by_key = {(a.skill, a.kind): a for a in self.arms}

    def kinds(self) -> set[Kind]:
        """Which kinds of skill exist."""
        return {a.kind for a in self.arms}

    def choose_kind(self, graph: MosaicGraph) -> Kind:
        """Connector when nodes outnumber edges by more than the ratio, else generator.

        Nodes are counted as islands: every successful connection to a node re-validates
        it as a new node, so counting those would hold the ratio above 1 for ever and
        starve the generators (seen: 140 pushes, one pick, no solution).
        """
        available = self.kinds()
        if len(available) == 1:
            return next(iter(available))
        ratio = graph.island_count / max(1, graph.connector_edge_count)
        return "connector" if ratio > self.config.node_edge_ratio else "generator"

    def choose_skill(self, kind: Kind, rng: np.random.Generator,
                     exclude: Sequence[SkillId] = ()) -> Arm | None:
        """The arm of ``kind`` with the highest U, or None if there is none."""
        candidates = [a for a in self.arms if a.kind == kind and a.skill not in exclude]
        if not candidates:
            return None
        total = sum(a.calls + 1 for a in self.arms)
        scores = [ucb_score(a.success_rate, a.calls, total, self.config.alpha,
                            float(rng.normal(0.0, self.config.noise_std)))
                  for a in candidates]
        return candidates[int(np.argmax(scores))]

    def record(self, skill: SkillId, kind: Kind, ok: bool) -> None:
        """Count one call of a skill in a role."""
        arm = self._by_key[(skill, kind)]
        arm.calls += 1
        arm.successes += int(ok)

    def aim(self, graph: MosaicGraph, pair: BoundaryPair) -> WorldState | None:
        """The world state a connection of ``pair`` aims at; None for the goal."""
        if pair.target == GOAL:
            return None
        if self.config.bystanders_stay:
            return graph.aimed_start(pair.source, pair.target)
        return graph.nodes[pair.target].start

    def pair_distance(self, graph: MosaicGraph, pair: BoundaryPair) -> float:
        """How far apart a pair's boundaries are, plus the failure penalty."""
        source = graph.nodes[pair.source].end
        aim = self.aim(graph, pair)
        d = self.goal_distance(source) if aim is None else state_distance(source, aim)
        return d + self.config.pair_failure_penalty * graph.pair_failures[
            (pair.source, pair.target)]

    def candidate_pairs(self, graph: MosaicGraph,
                        admissible: Callable[[BoundaryPair], bool]) -> list[BoundaryPair]:
        """Every pair a connector could try: any node's end to an island's start or the
        goal, not yet failed too often, and that the connector's precheck admits.

        Targets are islands the start does not reach yet. A re-validated node starts where
        a connection already arrived, and an island the start reaches needs no second way
        in; offering them anyway let easy, useless connections crowd out the ones that
        extend the reachable part of the graph (seen: 63 pushes, no path, in 300 s).
        """
        limit = self.config.max_pair_failures
        reached = graph.reachable_from_start()
        retired = reached
        if self.config.retire_reached_islands:
            retired = reached | {n.validates for n in graph.generator_nodes()
                                 if n.validates is not None and n.key in reached}
        targets = [n.key for n in graph.islands() if n.key not in retired] + [GOAL]
        pairs = []
        for source in graph.nodes:
            if graph.has_edge(source, GOAL):
                continue  # already at the goal
            for target in targets:
                if target in (source, START):
                    continue
                pair = BoundaryPair(source, target)
                if graph.pair_failures[(source, target)] >= limit:
                    continue
                if graph.has_edge(source, target):
                    continue
                if admissible(pair):
                    pairs.append(pair)
        return pairs

    @property
    def focuses_pairs(self) -> bool:
        """Whether a switch narrows the pairs across connectors (:meth:`focus_pairs`)."""
        config = self.config
        return (config.bridge_components or config.reachable_sources_first
                or config.reachable_sources_only or config.goal_parts_first
                or config.untried_pairs_first)

    def focus_pairs(self, graph: MosaicGraph, pairs_of: dict[SkillId, list[BoundaryPair]]
                    ) -> dict[SkillId, list[BoundaryPair]]:
        """The candidate pairs of every connector, narrowed by the switches that are on.

        Each switch keeps, for every connector, only the pairs it prefers, and only when
        some connector has one; when none has, it leaves the pairs as they are. The one
        exception is ``reachable_sources_only``, which drops every pair out of a node the
        start does not reach, whatever is left. ``untried_pairs_first`` comes last, so it
        prefers untried pairs among those the others kept.

        Args:
            graph: The graph.
            pairs_of: Each connector's candidate pairs (:meth:`candidate_pairs`).
        """
        reached = graph.reachable_from_start()
        if self.config.reachable_sources_only:
            pairs_of = {skill: [p for p in pairs if p.source in reached]
                        for skill, pairs in pairs_of.items()}
        elif self.config.reachable_sources_first:
            pairs_of = _keep_if_any(pairs_of, lambda p: p.source in reached)
        if self.config.bridge_components:
            joined = graph.reaching_goal()
            pairs_of = _keep_if_any(pairs_of,
                                    lambda p: p.source in reached and p.target in joined)
        furthest = self.furthest_nodes(graph)
        if furthest:
            pairs_of = _keep_if_any(pairs_of, lambda p: p.source in furthest)
        if self.config.untried_pairs_first:
            pairs_of = _keep_if_any(
                pairs_of, lambda p: graph.pair_failures[(p.source, p.target)] == 0)
        return pairs_of

    def furthest_nodes(self, graph: MosaicGraph) -> set[str]:
        """With ``goal_parts_first`` and a goal of several parts of which some hold at a
        reached node: every reached node where the most hold (connections go on from
        there, to an island or towards the goal); else the empty set."""
        if not self.config.goal_parts_first or self.part_holds is None:
            return set()
        if len(self.part_holds(graph.nodes[START].end)) < 2:
            return set()
        met = {key: sum(self.part_holds(graph.nodes[key].end))
               for key in graph.reachable_from_start()}
        most = max(met.values())
        return set() if most == met[START] else {k for k, m in met.items() if m == most}

    def furthest(self, graph: MosaicGraph) -> str | None:
        """With ``islands_from_progress`` and a goal of several parts: the cheapest reached
        node where the most parts hold, if any holds there; else None."""
        if not self.config.islands_from_progress or self.part_holds is None:
            return None
        if len(self.part_holds(graph.nodes[START].end)) < 2:
            return None
        cost = graph.costs_from_start()
        met = {key: sum(self.part_holds(graph.nodes[key].end)) for key in cost}
        most = max(met.values())
        if most == 0 or most == met[START]:
            return None
        return min((cost[key], key) for key in cost if met[key] == most)[1]

    def progress_pairs(self, graph: MosaicGraph, pairs_of: dict[SkillId, list[BoundaryPair]]
                       ) -> dict[SkillId, list[BoundaryPair]]:
        """With ``goal_parts_first`` and a goal of several parts: every connector's pairs
        towards the goal from the reached nodes where the most parts hold; empty lists
        otherwise (see :attr:`OracleConfig.goal_parts_first`)."""
        if not self.config.goal_parts_first or self.part_holds is None:
            return {skill: [] for skill in pairs_of}
        if len(self.part_holds(graph.nodes[START].end)) < 2:
            return {skill: [] for skill in pairs_of}
        cost = graph.costs_from_start()
        met = {key: sum(self.part_holds(graph.nodes[key].end)) for key in cost}
        # The most parts held anywhere the start reaches: a connection from a node with
        # fewer is no progress (it repeats a part done elsewhere), so when the furthest
        # nodes admit none, this proposes nothing and the oracle is the paper's.
        most = max(met.values())
        sources = {p.source for pairs in pairs_of.values() for p in pairs
                   if p.target == GOAL and met.get(p.source) == most}
        if not sources:
            return {skill: [] for skill in pairs_of}
        # Of the sources where the most parts hold, the cheapest to reach (a failed pair
        # costs its penalty): a path through an island nothing needed would carry a
        # needless step into the plan.
        penalty = self.config.pair_failure_penalty

        def price(source: str) -> float:
            return cost[source] + penalty * graph.pair_failures[(source, GOAL)]

        cheapest = min(price(s) for s in sources)
        keep = {s for s in sources if price(s) <= cheapest + 1e-9}
        return {skill: [p for p in pairs if p.target == GOAL and p.source in keep]
                for skill, pairs in pairs_of.items()}

    def choose_boundaries(self, graph: MosaicGraph, pairs: Sequence[BoundaryPair],
                          rng: np.random.Generator) -> BoundaryPair | None:
        """Nearest neighbour with probability ``nearest_neighbour_prob``, else random."""
        if not pairs:
            return None
        if rng.uniform() < self.config.nearest_neighbour_prob:
            distances = [self.pair_distance(graph, p) for p in pairs]
            return pairs[int(np.argmin(distances))]
        return pairs[int(rng.integers(len(pairs)))]


def _keep_if_any(pairs_of: dict[SkillId, list[BoundaryPair]],
                 keep: Callable[[BoundaryPair], bool]) -> dict[SkillId, list[BoundaryPair]]:
    """Every connector's pairs that ``keep`` admits, if any connector has one; else all."""
    kept = {skill: [p for p in pairs if keep(p)] for skill, pairs in pairs_of.items()}
    return kept if any(kept.values()) else pairs_of
