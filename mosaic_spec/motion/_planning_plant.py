"""Small planning plants: the task's plant with the objects welded where a state puts them.

A plant whose positions are exactly the robot's joints is what IK and
trajectory optimisation need; the object poses come from a ``WorldState``
and are welded (rebuilt when they change, ~20 ms), and a held object is
welded to the tool frame and carried along.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, Diagram

from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene.compiler import HeldObject, PlantParts, build_planning_plant
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.state import WorldState

__all__ = ["PlanningPlant", "PlanningPlantCache"]


@dataclass
class PlanningPlant:
    """A planning plant with a context of its own."""

    diagram: Diagram
    parts: PlantParts
    context: Context

    @property
    def plant(self) -> MultibodyPlant:
        """The multibody plant."""
        return self.parts.plant

    @property
    def plant_context(self) -> Context:
        """The plant's sub-context of :attr:`context`."""
        return self.parts.plant.GetMyMutableContextFromRoot(self.context)

    def q_full(self, q_arm: FloatArray, q_gripper: FloatArray) -> FloatArray:
        """The plant's position vector of the robot command ``[arm..., gripper...]``."""
        robot = self.parts.robot
        plant, inst = self.plant, self.parts.robot_instance
        q = np.zeros(plant.num_positions())
        q_command = np.concatenate([q_arm, q_gripper])
        named = dict(zip(robot.joint_names, q_command, strict=True))
        named.update(robot.coupled_positions(q_command))
        for name, value in named.items():
            q[plant.GetJointByName(name, inst).position_start()] = value
        return q

    def arm_indices(self) -> np.ndarray:
        """Indices of the arm joints in the plant's position vector."""
        plant, inst = self.plant, self.parts.robot_instance
        return np.array([plant.GetJointByName(n, inst).position_start()
                         for n in self.parts.robot.arm_joints])


def _rounded(X: FloatArray) -> FloatArray:
    """A pose 7-vector rounded to 0.1 mm and 1e-4 in quaternion components (renormalised)."""
    X = np.round(np.asarray(X, dtype=float), 4)
    X[3:] /= np.linalg.norm(X[3:])
    return X


class PlanningPlantCache:
    """The planning plants of the most recent object poses, least recently used dropped.

    Args:
        loaded: The task.
        geometry: Its resolved geometry.
        capacity: How many plants to keep.
    """

    def __init__(self, loaded: LoadedTask, geometry: TaskGeometry, capacity: int = 16) -> None:
        self.loaded = loaded
        self.geometry = geometry
        self.capacity = capacity
        self._plants: OrderedDict[tuple[object, ...], PlanningPlant] = OrderedDict()

    def get(self, state: WorldState, held: HeldObject | None) -> PlanningPlant:
        """The plant with every object but ``held`` welded where ``state`` puts it.

        Poses are compared rounded to 0.1 mm (and 1e-4 in quaternion components).
        """
        # The plant is built from the rounded poses, not from the first state that maps to
        # the key: otherwise a call's answer would depend on which calls its process ran
        # before (states that differ by micrometres, an object that settled on the table,
        # share a key), and two workers would not reproduce one solve.
        poses = {n: _rounded(X) for n, X in state.X_WO.items()
                 if held is None or n != held.name}
        held = None if held is None else HeldObject(held.name, _rounded(held.X_TO))
        key = (tuple((n, tuple(X)) for n, X in sorted(poses.items())),
               None if held is None else (held.name, tuple(held.X_TO)))
        planning = self._plants.get(key)
        if planning is None:
            diagram, parts = build_planning_plant(self.loaded, self.geometry, poses, held=held)
            planning = PlanningPlant(diagram, parts, diagram.CreateDefaultContext())
            self._plants[key] = planning
            if len(self._plants) > self.capacity:
                self._plants.popitem(last=False)
        self._plants.move_to_end(key)
        return planning

    def any(self) -> PlanningPlant | None:
        """The least recently used plant, or None before the first query."""
        return next(iter(self._plants.values()), None)
