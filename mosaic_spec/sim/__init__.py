"""Physics: rollouts of commanded trajectories in Drake, and the end-to-end replay of a plan.

* :mod:`~mosaic_spec.sim.rollout`: ``Simulation.run(start, trajectory, rules)`` with its
  contact monitors, the service every skill validates its trajectory with;
* :mod:`~mosaic_spec.sim.replay`: a chain of commanded trajectories back to back;
* :mod:`~mosaic_spec.sim.verify`: that replay from the start state, and the goal test.

The submodules import pydrake, so this package imports none of them eagerly.
"""

__all__ = ["replay", "rollout", "verify"]
