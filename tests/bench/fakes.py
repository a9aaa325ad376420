"""Trial functions for sweep tests: the fake push-first world instead of Drake.

They are module-level functions, so that spawned processes and Ray actors can
import them by name.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from mosaic_spec.bench.sweep import TrialSpec, trial_record
from mosaic_spec.planners.base import Budget
from mosaic_spec.registry import PLANNERS
from tests.planners.fakes import FakeEvaluator


def fake_trial(spec: TrialSpec) -> dict[str, Any]:
    """One trial on the fake world, recorded like a real one."""
    t0 = time.perf_counter()
    cls: Any = PLANNERS.get(spec.planner)
    planner = cls(cls.Options())
    evaluator = FakeEvaluator()
    result = planner.solve(evaluator.problem, evaluator,
                           Budget(spec.time_limit_s, spec.max_evaluations),
                           np.random.default_rng(spec.seed))
    return trial_record(spec, result, time.perf_counter() - t0)


def fake_name(ref: Any) -> str:
    """The task name of a fake trial: the file's stem (the file need not exist)."""
    return Path(ref.path).stem


def killing_trial(spec: TrialSpec) -> dict[str, Any]:
    """A fake trial whose worker process is killed (SIGKILL): always for seed 1, and the
    first time only for seed 2 (a marker file beside the task says it happened)."""
    import os
    import signal

    marker = Path(spec.task.path).with_suffix(f".killed-{spec.planner}-{spec.seed}")
    if spec.seed == 1 or (spec.seed == 2 and not marker.exists()):
        marker.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return fake_trial(spec)
