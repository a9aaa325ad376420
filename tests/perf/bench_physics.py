"""Cost of the physics per simulated second: a resting scene at the task's time step.

    python tests/perf/bench_physics.py tasks/plate_transport.yaml [--ring 24]

Times ``Simulator.AdvanceTo`` over 1 s of the task's start (the arm holding its home pose,
the objects resting), five times, interleaved with the same scene with the objects moved
out of reach (the robot alone). ``--ring N`` also builds the scene with a cylinder's
support spheres as the former ring of N per face (no inner triangle), to compare.
Prints the fastest and the median of the five, in ms of wall time per simulated second.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np


def _ring_of(n: int, shipped: Callable) -> Callable:
    from pydrake.geometry import Sphere
    from pydrake.math import RigidTransform

    def spheres(body):
        if body.cylinder is None:
            return shipped(body)
        r, h = body.cylinder.radius, body.cylinder.length
        radius = min(0.004, h / 4)
        z = h / 2 - radius
        return [(RigidTransform([0.9 * r * np.cos(a), 0.9 * r * np.sin(a), side * z]),
                 Sphere(radius))
                for a in np.linspace(0, 2 * np.pi, n, endpoint=False) for side in (-1, 1)]
    return spheres


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task")
    parser.add_argument("--ring", type=int, default=0, help="also time a ring of N spheres")
    args = parser.parse_args()
    import mosaic_spec.scene._plant as plant_module
    from mosaic_spec.sdk import SkillContext
    from mosaic_spec.spec.loader import load_task

    shipped = plant_module.support_spheres
    scenes = {"shipped supports": SkillContext.for_task(load_task(args.task))}
    if args.ring:
        plant_module.support_spheres = _ring_of(args.ring, shipped)
        scenes[f"ring of {args.ring}"] = SkillContext.for_task(load_task(args.task))
        plant_module.support_spheres = shipped
    times: dict[str, list[float]] = {}
    for _ in range(5):
        for name, context in scenes.items():
            for alone in (False, True) if name == "shipped supports" else (False,):
                start = context.scene.start_state()
                if alone:
                    start = start.with_objects(**{n: np.array([5.0 + 3 * i, 5, 5, 1, 0, 0, 0])
                                                  for i, n in enumerate(start.X_WO)})
                # Hold the home pose: the command is the start's joints.
                q = np.concatenate([start.q_arm, start.q_gripper])
                from mosaic_spec.trajectory import JointTrajectory
                context.sim._set_command(JointTrajectory(np.array([0.0, 2.0]),
                                                         np.vstack([q, q]), len(start.q_arm)))
                simulator = context.sim._simulator
                root = simulator.get_mutable_context()
                root.SetTime(0.0)
                context.scene.write_state(root, start)
                simulator.Initialize()
                t0 = time.perf_counter()
                simulator.AdvanceTo(1.0)
                key = "robot alone" if alone else name
                times.setdefault(key, []).append(time.perf_counter() - t0)
    step = scenes["shipped supports"].scene.loaded.task.scene.physics.time_step_s
    print(f"{args.task}, time step {step * 1000:.0f} ms: wall ms per simulated s")
    for name, values in times.items():
        print(f"  {name:18s} fastest {1000 * min(values):6.0f}   median "
              f"{1000 * float(np.median(values)):6.0f}")


if __name__ == "__main__":
    main()
