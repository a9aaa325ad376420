"""Prints skill evaluations per second of a MOSAIC solve with 1 and with 2 workers.

Both runs use the same task, seed and a fixed number of evaluations (the
planner stops when it is spent, or when it solves), and exclude the one-off
start-up of the worker processes. The rate is counted over the time spent
evaluating skills (the final end-to-end verification runs in the main process
either way), and the whole solve's rate is printed too.

``--fixed-batch N`` also times a fixed workload: N generator calls, the same list with 1
and with 2 workers, run through the evaluator with a new call starting as soon as a
worker is free. On a 2-core machine with the other core idle the target is 1.8x.

    python tests/perf/bench_workers.py [TASK] [--evaluations N] [--fixed-batch N]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from mosaic_spec.runtime.solve import SolveSettings, make_executor, solve
from mosaic_spec.runtime.task import TaskRef

REPO = Path(__file__).resolve().parents[2]


def fixed_batch(ref: TaskRef, calls: int, seed: int) -> None:
    """The same list of generator calls (every generator of the library in turn, seeded
    thetas) through the evaluator with 1 and with 2 workers: a like-for-like rate."""
    from mosaic_spec.planners.base import SkillCall
    from mosaic_spec.runtime.evaluator import TaskEvaluator
    from mosaic_spec.runtime.task import open_task

    world = open_task(ref)
    rng = np.random.default_rng(seed)
    names = [n for n, s in world.skills.items() if "generator" in s.roles]
    batch = [SkillCall(names[i % len(names)], "generator", None, None,
                       world.skills[names[i % len(names)]].sample_theta(rng), i)
             for i in range(calls)]
    rates = {}
    for workers in (1, 2):
        executor = make_executor(ref, workers)
        try:
            evaluator = TaskEvaluator(ref, executor)
            t0 = time.perf_counter()
            evaluator.evaluate(batch)
            wall = time.perf_counter() - t0
        finally:
            executor.close()
        rates[workers] = calls / wall
        ok = sum(s.successes for s in evaluator.stats.per_skill.values())
        print(f"fixed batch, workers={workers}: {calls} calls ({ok} ok) in {wall:.1f} s "
              f"= {rates[workers]:.2f}/s")
    print(f"fixed-batch speed-up: {rates[2] / rates[1]:.2f}x")


def main() -> None:
    """Run the two solves and print their rates."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("task", nargs="?", default=str(REPO / "tasks" / "plate_transport.yaml"))
    parser.add_argument("--evaluations", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--fixed-batch", type=int, default=0, metavar="N",
                        help="Also time N identical generator calls with 1 and 2 workers.")
    args = parser.parse_args()
    ref = TaskRef.of(args.task)
    if args.fixed_batch:
        fixed_batch(ref, args.fixed_batch, args.seed)
    rates = {}
    for workers in (1, 2):
        executor = make_executor(ref, workers)  # workers compile here, outside the timing
        try:
            t0 = time.perf_counter()
            result, _ = solve(ref, SolveSettings(seed=args.seed, time_limit_s=1e9,
                                                 max_evaluations=args.evaluations,
                                                 workers=workers), executor=executor)
            wall = time.perf_counter() - t0
        finally:
            executor.close()
        n = result.stats.evaluations
        busy = result.stats.evaluation_wall_s
        rates[workers] = n / busy
        print(f"workers={workers}: {n} evaluations, {busy:.1f} s evaluating "
              f"= {rates[workers]:.2f}/s; whole solve {wall:.1f} s = {n / wall:.2f}/s "
              f"(solved: {result.solved})")
    print(f"speed-up in evaluations per second of evaluation: {rates[2] / rates[1]:.2f}x")


if __name__ == "__main__":
    main()
