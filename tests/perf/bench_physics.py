"""Cost of the physics per simulated second: a resting scene at the task's time step.

    python tests/perf/bench_physics.py tasks/plate_transport.yaml [--ring 24] [--awake NAME]

Times ``Simulator.AdvanceTo`` over 1 s of the task's start (the arm holding its home pose,
the objects resting), five times, interleaved, in these scenes:

* ``before``: every object free, and the contact pairs that cannot happen not filtered
  (the plant as it was before issue 23);
* ``all free``: every object free, the pairs filtered (``scene/_pairs.py``);
* ``sleeping``: the first object of the task (or ``--awake NAME``) free, every other one
  asleep, welded where it lies (``sim/sleeping.py``): what a rollout that acts on that
  object simulates;
* ``robot alone``: the objects moved out of reach.

``--ring N`` also builds the scene with a cylinder's support spheres as the former ring of
N per face (no inner triangle), to compare. Prints the fastest and the median of the five,
in ms of wall time per simulated second, and per scene the contact pairs: the geometry
pairs left unfiltered (what the broad phase may pair), the candidate pairs per step (the
bounding boxes that overlap: what the narrow phase tests) and the point contacts per step
(what the contact solver gets), the last two averaged over 20 samples of the second.
"""

from __future__ import annotations

import argparse
import os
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


def _hold(sim, scene, start, counts: dict | None) -> float:
    """1 s of ``start`` held still on ``scene`` (a simulation engine); wall seconds."""
    from mosaic_spec.trajectory import JointTrajectory

    q = np.concatenate([start.q_arm, start.q_gripper])
    sim._set_command(JointTrajectory(np.array([0.0, 2.0]), np.vstack([q, q]),
                                     len(start.q_arm)))
    simulator = sim._simulator
    root = simulator.get_mutable_context()
    root.SetTime(0.0)
    scene.write_state(root, start)
    simulator.Initialize()
    if counts is not None:
        sg = scene.scene_graph
        candidates, contacts = [], []
        for k in range(1, 21):
            simulator.AdvanceTo(k * 0.05)
            query = sg.get_query_output_port().Eval(sg.GetMyContextFromRoot(root))
            candidates.append(len(query.FindCollisionCandidates()))
            results = scene.plant.get_contact_results_output_port().Eval(
                scene.plant_context(root))
            contacts.append(results.num_point_pair_contacts())
        counts.update(pairs=len(sg.model_inspector().GetCollisionCandidates()),
                      candidates=float(np.mean(candidates)), contacts=float(np.mean(contacts)))
        return 0.0
    t0 = time.perf_counter()
    simulator.AdvanceTo(1.0)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task")
    parser.add_argument("--ring", type=int, default=0, help="also time a ring of N spheres")
    parser.add_argument("--awake", help="the object left free in the sleeping scene "
                                        "(default: the task's first)")
    args = parser.parse_args()
    import mosaic_spec.scene._plant as plant_module
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.sim.rollout import Simulation
    from mosaic_spec.spec.loader import load_task

    loaded = load_task(args.task)
    shipped_spheres, shipped_populate = plant_module.support_spheres, plant_module.populate_plant

    def unpruned(*a, **k):
        return shipped_populate(*a, **{**k, "prune_pairs": False})

    plant_module.populate_plant = unpruned
    import mosaic_spec.scene.compiler as compiler_module
    compiler_module.populate_plant = unpruned
    before = compile_scene(loaded)
    compiler_module.populate_plant = plant_module.populate_plant = shipped_populate
    free = compile_scene(loaded)
    start = free.start_state()
    awake = args.awake or next(iter(start.X_WO), None)
    sleeping = free.with_sleeping([n for n in start.X_WO if n != awake])
    scenes = {"before": before, "all free": free, f"sleeping ({awake} free)": sleeping}
    if args.ring:
        plant_module.support_spheres = _ring_of(args.ring, shipped_spheres)
        scenes[f"ring of {args.ring}"] = compile_scene(load_task(args.task))
        plant_module.support_spheres = shipped_spheres
    sims = {name: Simulation(scene) for name, scene in scenes.items()}
    alone = start.with_objects(**{n: np.array([5.0 + 3 * i, 5, 5, 1, 0, 0, 0])
                                  for i, n in enumerate(start.X_WO)})
    rows = [*((name, name, start) for name in scenes), ("robot alone", "all free", alone)]
    counts: dict[str, dict] = {}
    for label, name, state in rows:
        counts[label] = {}
        _hold(sims[name], scenes[name], state, counts[label])
    times: dict[str, list[float]] = {label: [] for label, _, _ in rows}
    for _ in range(5):
        for label, name, state in rows:
            times[label].append(_hold(sims[name], scenes[name], state, None))
    step = loaded.task.scene.physics.time_step_s
    load = os.getloadavg()
    print(f"{args.task}, time step {step * 1000:.0f} ms: wall ms per simulated s "
          f"(1-minute load {load[0]:.2f} at the end)")
    print(f"  {'scene':26s} {'fastest':>8s} {'median':>8s} {'pairs':>7s} {'candidates':>11s} "
          f"{'contacts':>9s}")
    for label, values in times.items():
        c = counts[label]
        print(f"  {label:26s} {1000 * min(values):8.0f} {1000 * float(np.median(values)):8.0f} "
              f"{c['pairs']:7d} {c['candidates']:11.1f} {c['contacts']:9.1f}")


if __name__ == "__main__":
    main()
