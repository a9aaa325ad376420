"""Verdicts of the same skill calls with every object free and with sleeping bodies.

    python tests/perf/compare_sleeping.py tasks/plate_transport.yaml ... [--samples 5] [--seed 0]

For each task, the calls of ``mosaic skills bench`` (generators from their own islands,
connectors between the start, the generators' ends and starts, and the goal) are drawn
once; each call is then run twice in the same process with the same seed: first with every
object free (``Simulation.sleeping = False``), then with sleeping bodies. Connectors start
from the free runs' generator ends, so both runs of a call get the same input. Prints, per
task, how many verdicts agree (success or failure, and the failure's reason), the calls
that differ with both messages and what slept and woke, the largest end-state difference
of the calls both passed, and how often a sleeper was woken (each wake re-runs the
rollout). A connector call whose verdicts differ is run free three more times with its
sleepers moved by 1, 2 and 3 micrometres, to show how the free model's own verdict moves.
No timing: the two runs of a call share a process on a machine whose load varies;
``bench_physics.py`` and ``mosaic skills bench`` measure the cost.
"""

from __future__ import annotations

import argparse
import os
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np


@dataclass
class _Trace:
    """What the rollouts of one call did about sleeping."""

    asleep: set[str] = field(default_factory=set)
    woken: list[str] = field(default_factory=list)
    resimulated_s: float = 0.0


def _traced(sim) -> list[_Trace]:
    """Record the sleepers of every rollout of ``sim`` into the last trace of the list."""
    traces: list[_Trace] = [_Trace()]
    for name in ("run", "run_closed_loop"):
        original = getattr(sim, name)

        def wrapped(*a, _original=original, **k):
            rollout = _original(*a, **k)
            traces[-1].asleep |= set(rollout.asleep)
            traces[-1].woken += list(rollout.woken)
            traces[-1].resimulated_s += rollout.resimulated_s
            return rollout
        setattr(sim, name, wrapped)
    return traces


def _verdict(result) -> str:
    return "ok" if result.ok else str(result.reason)


def _compare(path: str, samples: int, seed: int) -> dict:
    from mosaic_spec.runtime.task import TaskRef, open_task
    from mosaic_spec.sdk import Connector, Generator
    from mosaic_spec.state import WorldState, state_distance

    task = open_task(TaskRef.of(path))
    sim = task.context.sim
    traces = _traced(sim)
    rng = np.random.default_rng(seed)
    rows = []

    def both(label: str, fn: Callable[[np.random.Generator], object], call_seed: int,
             nudged: Callable[[WorldState], Callable] | None = None, source=None):
        out = {}
        for mode in ("free", "sleeping"):
            sim.sleeping = mode == "sleeping"
            traces.append(_Trace())
            result = fn(np.random.default_rng(call_seed))
            out[mode] = (result, traces[-1])
        if _verdict(out["free"][0]) != _verdict(out["sleeping"][0]) and nudged is not None:
            # The free model again, with each sleeper a micrometre or three from where it
            # was: what the free model's own verdict does when nothing near the robot moves.
            sim.sleeping = False
            again = []
            for um in (1, 2, 3):
                moved = source.with_objects(**{
                    n: source.X_WO[n] + np.array([um * 1e-6, 0, 0, 0, 0, 0, 0])
                    for n in out["sleeping"][1].asleep})
                again.append(_verdict(nudged(moved)(np.random.default_rng(call_seed))))
            out["nudged"] = again
        rows.append((label, out))
        return out["free"][0]

    starts, ends = [], [task.start]
    for name, skill in task.skills.items():
        if not (isinstance(skill, Generator) and skill.is_generator):
            continue
        for _ in range(samples):
            theta = skill.sample_theta(rng)
            s = int(rng.integers(2**31))
            result = both(f"{name} generator", lambda r, sk=skill, th=theta: sk.generate(
                None, th, r), s)
            if result.ok and result.end is not None:
                starts.append(result.start)
                ends.append(result.end)
    targets = [*starts, task.goal]
    for name, skill in task.skills.items():
        if not (isinstance(skill, Connector) and skill.is_connector):
            continue
        pairs = [(s, t) for s in ends for t in targets if skill.precheck(s, t) is None]
        for _ in range(samples if pairs else 0):
            source, target = pairs[int(rng.integers(len(pairs)))]
            theta = skill.sample_theta(rng)
            s = int(rng.integers(2**31))
            both(f"{name} connector", lambda r, sk=skill, so=source, ta=target, th=theta:
                 sk.connect(so, ta, th, r), s,
                 nudged=lambda st, sk=skill, ta=target, th=theta:
                 lambda r: sk.connect(st, ta, th, r), source=source)
    agree = sum(_verdict(o["free"][0]) == _verdict(o["sleeping"][0]) for _, o in rows)
    ends_diff = [state_distance(o["free"][0].end, o["sleeping"][0].end) for _, o in rows
                 if o["free"][0].ok and o["sleeping"][0].ok]
    slept = sum(bool(o["sleeping"][1].asleep) for _, o in rows)
    woken = Counter(w for _, o in rows for w in o["sleeping"][1].woken)
    return {"task": path, "rows": rows, "agree": agree, "ends": ends_diff, "slept": slept,
            "woken": woken,
            "resimulated": sum(o["sleeping"][1].resimulated_s for _, o in rows)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", nargs="+")
    parser.add_argument("--samples", type=int, default=5, help="calls per skill and role")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print(f"1-minute load {os.getloadavg()[0]:.2f} at the start")
    total = agreed = 0
    for path in args.tasks:
        out = _compare(path, args.samples, args.seed)
        rows = out["rows"]
        total += len(rows)
        agreed += out["agree"]
        ends = out["ends"]
        print(f"\n{path}: {out['agree']} of {len(rows)} verdicts agree; "
              f"{out['slept']} calls had sleepers; woken: "
              f"{dict(out['woken']) or 'none'} ({out['resimulated']:.1f} s simulated again)")
        print(f"  end states of the calls both passed: largest state_distance "
              f"{max(ends, default=0.0):.4f}, median {float(np.median(ends)) if ends else 0:.4f}")
        for label, o in rows:
            (f, _), (s, trace) = o["free"], o["sleeping"]
            mark = "" if _verdict(f) == _verdict(s) else "   DIFFERS"
            print(f"    {label:22s} free {_verdict(f):15s} sleeping {_verdict(s):15s} "
                  f"asleep {sorted(trace.asleep)} woken {trace.woken}{mark}")
            if mark:
                print(f"      free: {f.message}\n      sleeping: {s.message}")
                if "nudged" in o:
                    print(f"      free again, the sleepers moved by 1, 2, 3 micrometres: "
                          f"{', '.join(o['nudged'])}")
    print(f"\nall tasks: {agreed} of {total} verdicts agree "
          f"(1-minute load {os.getloadavg()[0]:.2f} at the end)")


if __name__ == "__main__":
    main()
