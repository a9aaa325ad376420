"""The clock starts no call that would carry a solve past its limit (issue 28, item 5)."""

from __future__ import annotations

from mosaic_spec.planners.budget import OVERRUN_S, Clock
from tests.planners.fakes import FakeEvaluator


def test_a_call_as_long_as_the_longest_so_far_must_end_in_time() -> None:
    evaluator = FakeEvaluator()
    clock = Clock(evaluator, evaluator.budget(time_limit_s=5.0))
    assert clock.can_submit()  # nothing measured yet: the first call always starts
    evaluator.stats.longest_wait_s = 5.0 + OVERRUN_S - 0.5
    assert clock.can_submit()  # would end within the overrun allowed
    evaluator.stats.longest_wait_s = 5.0 + OVERRUN_S + 0.5
    assert not clock.can_submit()  # would end past it: not started
    assert clock.spent() == "time limit reached"  # so every planner's loop ends here
