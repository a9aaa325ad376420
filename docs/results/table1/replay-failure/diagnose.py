"""Why a MOSAIC path failed the end-to-end replay: re-run a trial's solve, keep every chain
that failed verification, and replay its weak link alone from its own recorded start, with
the bodies the sleep planner would put to sleep and with every body free.

    flock /tmp/mosaic-heavy.lock python docs/results/table1/replay-failure/diagnose.py \\
        tasks/plate_transport_clutter.yaml 101 plate

The last argument names the objects the weak link's call may touch (comma-separated), so
that the sleep planner chooses the sleepers it chose in the call.

Run it from a worktree at the sweep's commit (with that worktree first on PYTHONPATH) to
diagnose a trial of the sweep. It prints, for each failed chain, how far each step's replay
ended from its promise, and for the weak link the two replays alone. A heavy job: one solve
and a few rollouts.
"""

from __future__ import annotations

import sys

import numpy as np

from mosaic_spec.planners.base import PlanStep
from mosaic_spec.runtime import evaluator as evaluator_module
from mosaic_spec.runtime.solve import SolveSettings, solve
from mosaic_spec.runtime.task import TaskRef, open_task
from mosaic_spec.sim.rollout import ContactRules, Simulation
from mosaic_spec.state import WorldState
from mosaic_spec.verification import Verification


def _moved_m(a: WorldState, b: WorldState) -> dict[str, float]:
    """How far apart each object is in two states, metres."""
    return {name: round(float(np.linalg.norm(np.asarray(a.X_WO[name][:3])
                                             - np.asarray(b.X_WO[name][:3]))), 4)
            for name in a.X_WO if name in b.X_WO}


def main(task_path: str, seed: int, touched: tuple[str, ...]) -> None:
    failed: list[tuple[list[PlanStep], Verification]] = []
    verify = evaluator_module.TaskEvaluator.verify

    def keeping_failures(self: evaluator_module.TaskEvaluator,
                         steps: list[PlanStep]) -> Verification:
        verdict = verify(self, steps)
        if not verdict.ok:
            failed.append((list(steps), verdict))
        return verdict

    evaluator_module.TaskEvaluator.verify = keeping_failures  # type: ignore[method-assign,assignment]
    ref = TaskRef.of(task_path)
    result, _ = solve(ref, SolveSettings(planner="mosaic", seed=seed))
    print(f"solved {result.solved} in {result.stats.evaluations} calls; "
          f"{len(failed)} paths failed the replay")
    task = open_task(ref)
    for steps, verdict in failed:
        print(f"\n{verdict.message} (weak link: step {verdict.weak_link})")
        for index, (step, reached) in enumerate(zip(steps, verdict.step_ends, strict=False)):
            if reached is not None and step.result.end is not None:
                print(f"  step {index} {step.result.skill}: replay vs promise, m: "
                      f"{_moved_m(reached, step.result.end)}")
        if verdict.weak_link is None:
            continue
        weak = steps[verdict.weak_link].result
        assert weak.trajectory is not None and weak.end is not None
        for label, free in (("as in its call", False), ("every body free", True)):
            touch = tuple(weak.start.X_WO) if free else touched
            rollout = Simulation(task.scene).run(
                weak.start, weak.trajectory, rules=ContactRules(robot_may_touch=touch),
                sleeping=not free, wall_time_limit_s=600.0)
            gap = _moved_m(rollout.end, weak.end)
            print(f"  weak link alone, {label} ({len(rollout.asleep)} asleep): "
                  f"{'ok' if rollout.ok else rollout.message}; replay vs promise, m: {gap}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), tuple(sys.argv[3].split(",")))
