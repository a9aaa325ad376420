"""The scene services a skill is built with: poses, free space, IK, motion, rollouts.

A skill receives one :class:`SkillContext` and nothing global. Its methods are the
small set a skill author needs; each answer that can fail carries a typed
:class:`~mosaic_spec.reasons.Reason` (an ``IkResult``, a ``MotionResult``, a
``Rollout``). The engines behind them stay reachable (``scene``, ``sim``,
``motion``) for a built-in that needs more, but a skill written on the face does
not need them.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.spec.free_space import Footprint, footprints_on, free_spot, plan_radius
from mosaic_spec.spec.skill_refs import support_of
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from pydrake.math import RigidTransform

    from mosaic_spec.motion.planner import IkResult, MotionPlanner, MotionResult
    from mosaic_spec.scene.compiler import CompiledScene, HeldObject
    from mosaic_spec.scene.robots import RobotModel
    from mosaic_spec.sim.rollout import Rollout, Simulation
    from mosaic_spec.spec.loader import LoadedTask
    from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = ["SkillContext"]


@dataclass
class SkillContext:
    """The services a skill is built with: nothing global.

    Attributes:
        scene: The compiled scene (the engine behind the services below).
        sim: The rollout service on that scene.
        motion: IK and trajectory optimisation on that scene.
    """

    scene: CompiledScene
    sim: Simulation
    motion: MotionPlanner

    @classmethod
    def for_scene(cls, loaded: LoadedTask, scene: CompiledScene) -> SkillContext:
        """The services on a compiled scene of a task: a simulation and a motion planner."""
        from mosaic_spec.motion.planner import MotionPlanner
        from mosaic_spec.sim.rollout import Simulation

        return cls(scene, Simulation(scene), MotionPlanner(loaded, scene.geometry))

    @classmethod
    def for_task(cls, loaded: LoadedTask) -> SkillContext:
        """Compile a task's scene and build the services on it (demonstrations, tests)."""
        from mosaic_spec.scene.compiler import compile_scene

        return cls.for_scene(loaded, compile_scene(loaded))

    # -- the scene as numbers ---------------------------------------------------------------

    @property
    def geometry(self) -> TaskGeometry:
        """The task's geometry: top faces of fixtures, regions, object bodies (no Drake)."""
        return self.scene.geometry

    @property
    def robot(self) -> RobotModel:
        """The compiled robot: joints, stroke, jaw geometry, clearances, home."""
        return self.scene.robot

    def start_state(self) -> WorldState:
        """The task's start."""
        return self.scene.start_state()

    def support_of(self, obj: str) -> str | None:
        """The fixture an object rests on at the start, or None."""
        return support_of(self.scene.geometry, obj)

    # -- poses ------------------------------------------------------------------------------

    def tool_pose(self, state: WorldState, q_arm: FloatArray | None = None) -> RigidTransform:
        """World pose of the tool frame (+z approach, +y closing) at ``q_arm`` (the state's
        arm by default)."""
        return self.motion.tool_pose(state, q_arm)

    def held(self, state: WorldState) -> HeldObject | None:
        """The object the gripper holds in ``state``, with its pose in the tool frame (so
        that planning carries it); None when nothing is held."""
        if state.grasped is None:
            return None
        from mosaic_spec.scene.compiler import (
            HeldObject,
            pose_to_rigid_transform,
            rigid_transform_to_pose,
        )

        X_TO = self.tool_pose(state).inverse() @ pose_to_rigid_transform(
            state.X_WO[state.grasped])
        return HeldObject(state.grasped, rigid_transform_to_pose(X_TO))

    # -- free space -------------------------------------------------------------------------

    def footprints(self, fixture: str, X_WO: Mapping[str, FloatArray], *,
                   exclude: Collection[str] = ()) -> list[Footprint]:
        """Everything standing on a fixture's top face (fixtures, and objects at ``X_WO``)."""
        return footprints_on(self.scene.geometry, fixture, X_WO, exclude=exclude)

    def free_spot(self, fixture: str, obj: str, state: WorldState, clearance_m: float,
                  uv: FloatArray, keep_clear: Sequence[Footprint] = ()) -> FloatArray | None:
        """A point x-y on a fixture's face where ``obj`` stands clear of everything else in
        ``state`` (and of ``keep_clear``) by ``clearance_m``; the search starts at fractions
        ``uv`` of the face. None when there is no room."""
        geometry = self.scene.geometry
        others = footprints_on(geometry, fixture, state.X_WO, exclude=(obj,))
        return free_spot(geometry.top_faces[fixture], [*others, *keep_clear],
                         plan_radius(geometry, obj) + clearance_m, np.asarray(uv))

    # -- kinematics and motion --------------------------------------------------------------

    def ik(self, state: WorldState, X_WT: RigidTransform, rng: np.random.Generator, *,
           held: HeldObject | None = None, q_seed: FloatArray | None = None) -> IkResult:
        """Collision-free arm joints that put the tool at ``X_WT``; ``ik_failed`` if none."""
        return self.motion.ik(state, X_WT, rng, held=held, q_seed=q_seed)

    def plan(self, state: WorldState, q_goal: FloatArray, *,
             held: HeldObject | None = None, q_start: FloatArray | None = None
             ) -> MotionResult:
        """A collision-free arm motion to ``q_goal``; ``trajopt_failed`` if none."""
        return self.motion.plan(state, q_goal, held=held, q_start=q_start)

    def straight(self, state: WorldState, q_start: FloatArray, X_WT: RigidTransform, *,
                 speed_m_s: float, held: HeldObject | None = None) -> MotionResult:
        """A straight tool line from the pose at ``q_start`` to ``X_WT`` at ``speed_m_s``;
        ``ik_failed`` where it breaks off."""
        return self.motion.cartesian(state, q_start, X_WT, held=held, speed_m_s=speed_m_s)

    # -- physics ----------------------------------------------------------------------------

    def rollout(self, start: WorldState, command: JointTrajectory, *,
                touching: Collection[str] = (), still: Collection[str] = ()) -> Rollout:
        """Simulate a commanded trajectory from ``start``.

        Args:
            start: The world at t = 0.
            command: The commanded arm and gripper trajectory.
            touching: Objects the robot may touch; any other contact fails the rollout as
                ``collision``.
            still: Objects that must not move (``collision`` if they do). Objects marked
                ``movable: false`` never may (``disturbed``).
        """
        from mosaic_spec.sim.rollout import ContactRules

        return self.sim.run(start, command, rules=ContactRules(
            robot_may_touch=tuple(touching), objects_must_stay=tuple(still)))
