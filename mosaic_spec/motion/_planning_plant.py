"""Planning plants: the task's plant with the objects welded where a state puts them.

A plant whose positions are exactly the robot's joints is what IK and
trajectory optimisation need. Each object is welded to a frame of its own whose
pose is a parameter of the context, so one plant per held object (or none) serves
every world: a query sets the frames from its ``WorldState``. Building a plant per
set of object poses cost 50-100 ms, and almost every call met new poses (a held
plate's grasp differs by millimetres from call to call).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, Diagram

from mosaic_spec.geometry import FloatArray
from mosaic_spec.profiling import phase
from mosaic_spec.scene.compiler import (
    HeldObject,
    PlantParts,
    build_planning_plant,
    pose_to_rigid_transform,
)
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
    """One planning plant per held object (and one for empty jaws), built on first use.

    Args:
        loaded: The task.
        geometry: Its resolved geometry.
    """

    def __init__(self, loaded: LoadedTask, geometry: TaskGeometry) -> None:
        self.loaded = loaded
        self.geometry = geometry
        self._plants: dict[str | None, PlanningPlant] = {}

    def get(self, state: WorldState, held: HeldObject | None) -> PlanningPlant:
        """The plant with every object but ``held`` where ``state`` puts it, ``held`` on the tool.

        Poses are set rounded to 0.1 mm (and 1e-4 in quaternion components), so that an
        answer does not depend on which calls its process ran before (states micrometres
        apart, an object that settled on the table) and two workers reproduce one solve.
        """
        name = None if held is None else held.name
        planning = self._plants.get(name)
        if planning is None:
            with phase("plants"):
                diagram, parts = build_planning_plant(self.loaded, self.geometry, held=name)
                planning = PlanningPlant(diagram, parts, diagram.CreateDefaultContext())
            self._plants[name] = planning
        plant_context = planning.plant_context
        for obj, frame in planning.parts.object_frames.items():
            if held is not None and obj == held.name:
                X = held.X_TO
            elif obj in state.X_WO:
                X = state.X_WO[obj]
            else:
                continue
            frame.SetPoseInParentFrame(plant_context, pose_to_rigid_transform(_rounded(X)))
        return planning

    def any(self) -> PlanningPlant | None:
        """A plant built so far, or None before the first query."""
        return next(iter(self._plants.values()), None)
