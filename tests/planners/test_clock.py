"""The clock starts calls until the deadline and none after it (issue 28, item 5); a call
still running then is stopped (tests/runtime/test_call_deadline.py)."""

from __future__ import annotations

import time

from mosaic_spec.planners.budget import Clock
from tests.planners.fakes import FakeEvaluator


def test_calls_start_until_the_deadline_and_not_after() -> None:
    evaluator = FakeEvaluator()
    clock = Clock(evaluator, evaluator.budget(time_limit_s=0.3))
    assert clock.can_submit() and clock.spent() is None
    time.sleep(0.35)
    assert not clock.can_submit()
    assert clock.spent() == "time limit reached"  # so every planner's loop ends here
