"""The shortcut after a search: needless steps dropped, each change verified (no Drake: the
fake line world of ``fakes.py``, where the plate must be pushed to x >= 1, picked and
carried to x = 5)."""

from __future__ import annotations

import time
from dataclasses import dataclass

from mosaic_spec.planners.base import PlanStep, Verification
from mosaic_spec.planners.shortcut import moved_objects, prechecked, shortcut
from mosaic_spec.results import SkillId

from .fakes import FakeEvaluator, ok, state


def _plan() -> list[PlanStep]:
    """Push half-way, push to the edge, pick, carry: the first push is needless."""
    a, b, c = state(0.0), state(0.5), state(1.1)
    held, goal = state(1.1, grasped=True), state(5.0)
    return [PlanStep(SkillId("push"), "connector", ok("push", a, b, {"x": 0.5}), b),
            PlanStep(SkillId("push"), "connector", ok("push", b, c, {"x": 1.1}), c),
            PlanStep(SkillId("pick"), "generator", ok("pick", c, held, {"x": 1.1})),
            PlanStep(SkillId("transport"), "connector", ok("transport", held, goal, {"x": 1.0}))]


def _shortcut(evaluator: FakeEvaluator, steps: list[PlanStep], prechecks: bool = False):
    first = evaluator.verify(steps)
    assert first.ok
    admits = prechecked(evaluator.problem) if prechecks else (lambda call: True)
    return shortcut(evaluator, steps, first, evaluator.problem.goal,
                    deadline=time.perf_counter() + 10, max_calls=3 * len(steps), admits=admits)


def test_a_needless_step_is_dropped_and_the_rest_re_run_from_where_the_chain_is() -> None:
    evaluator = FakeEvaluator()
    steps, verification, changes = _shortcut(evaluator, _plan())
    assert [str(s.skill) for s in steps] == ["push", "pick", "transport"]
    assert verification.ok
    assert steps[0].result.start.position("plate")[0] == 0.0  # from the start itself
    assert [(c.kind, c.steps, c.skills) for c in changes] == [("drop", (1,), ("push",))]
    assert changes[0].cost_after < changes[0].cost_before
    # Every call it made went through the evaluator, so the solve counts it.
    assert evaluator.stats.evaluations == len(evaluator.calls) > 0


def test_a_re_run_that_its_skill_s_precheck_refuses_costs_no_call() -> None:
    # After the needless push is gone, dropping the other push asks a pick of the plate
    # where it starts (a generator: called, and it fails) and dropping the pick a
    # transport of nothing held, which the transport's precheck refuses without a call.
    unchecked, checked = FakeEvaluator(), FakeEvaluator()
    plain, _, plain_changes = _shortcut(unchecked, _plan())
    steps, verification, changes = _shortcut(checked, _plan(), prechecks=True)
    assert [str(c.skill) for c in unchecked.calls] == ["push", "pick", "transport"]
    assert [str(c.skill) for c in checked.calls] == ["push", "pick"]
    assert [str(s.skill) for s in steps] == [str(s.skill) for s in plain]
    assert verification.ok and changes == plain_changes


def test_a_plan_is_cut_where_the_goal_already_holds() -> None:
    plan = _plan()
    extra = ok("push", state(5.0), state(5.0), {"x": 1.0})
    evaluator = FakeEvaluator()
    steps, _, changes = _shortcut(evaluator, [*plan, PlanStep(SkillId("push"), "connector", extra)])
    assert changes[0].kind == "truncate" and changes[0].steps == (5,)
    assert len(steps) == 3  # the needless first push goes too


@dataclass
class _StrictReplay(FakeEvaluator):
    """A replay that refuses every chain but the one found (as a world where the shorter
    chain would knock something over)."""

    def verify(self, steps):  # type: ignore[override]
        self.stats.verifications += 1
        found = len(steps) == 4
        return Verification(found, "" if found else "the replay misses", steps[-1].result.end,
                            0.0 if found else 1.0)


def test_a_change_that_does_not_verify_is_not_kept() -> None:
    evaluator = _StrictReplay()
    steps, verification, changes = _shortcut(evaluator, _plan())
    assert len(steps) == 4 and verification.ok and changes == []


def test_a_step_names_what_it_moved() -> None:
    plan = _plan()
    assert moved_objects(plan[0].result.start, plan[0].result.end) == ("plate",)
    assert moved_objects(plan[2].result.start, plan[2].result.end) == ("plate",)  # held


def test_a_step_that_does_not_depend_on_the_dropped_one_is_reused_without_a_call() -> None:
    from .test_many_objects import KEvaluator, world

    aside = world(2, o1=0.3)
    placed = world(2, o0=5.0, o1=0.3)
    plan = [PlanStep(SkillId("nudge"), "generator", ok("nudge", world(2), aside, {"h": 0.9})),
            PlanStep(SkillId("carry", "o0"), "connector",
                     ok("carry[o0]", aside, placed, {"h": 0.1})),
            PlanStep(SkillId("carry", "o1"), "connector",
                     ok("carry[o1]", placed, world(2, o0=5.0, o1=5.0), {"h": 0.2}))]
    evaluator = KEvaluator(k=2, fail_rate=0.0)
    steps, verification, _ = _shortcut(evaluator, plan)
    assert [str(s.skill) for s in steps] == ["carry[o0]", "carry[o1]"] and verification.ok
    # carry[o0] moves o0 alone, from the same arm: it runs as it was, from the start.
    assert steps[0].result.trajectory is plan[1].result.trajectory
    assert steps[0].result.start.position("o1")[0] == 0.0
    assert [str(c.skill) for c in evaluator.calls] == ["carry[o1]"]  # o1 is elsewhere: re-run
