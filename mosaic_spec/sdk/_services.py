"""The scene services a skill is built with: poses, free space, IK, motion, rollouts.

A skill receives one :class:`SkillContext` and nothing global. Its methods are the
set every skill needs, the built-ins included; each answer that can fail carries a
typed :class:`~mosaic_spec.reasons.Reason` (an ``IkResult``, a ``MotionResult``, a
``Rollout``). The engines behind them (the compiled scene and the motion planner) are
private to the face, so that they can change without breaking a skill; the
simulation stays reachable as ``sim`` for tests that hold or replay a world.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.spec.free_space import Footprint, footprints_on, free_spot, plan_radius
from mosaic_spec.spec.skill_refs import support_of
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from pathlib import Path

    from pydrake.math import RigidTransform

    from mosaic_spec.motion.planner import IkResult, MotionPlanner, MotionResult
    from mosaic_spec.scene.compiler import CompiledScene, HeldObject
    from mosaic_spec.scene.robots import RobotModel
    from mosaic_spec.sim.rollout import Rollout, Simulation
    from mosaic_spec.spec.loader import LoadedTask
    from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = ["SkillContext"]


class SkillContext:
    """The services a skill is built with: nothing global.

    Args:
        scene: The compiled scene (the engine behind the services below; private).
        sim: The rollout service on that scene.
        motion: IK and trajectory optimisation on that scene (private).

    Attributes:
        sim: The rollout service (``rollout`` is what a skill calls).
    """

    def __init__(self, scene: CompiledScene, sim: Simulation, motion: MotionPlanner) -> None:
        self._scene = scene
        self.sim = sim
        self._motion = motion
        self._fk_context: Any = None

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
        return self._scene.geometry

    @property
    def robot(self) -> RobotModel:
        """The compiled robot: joints, stroke, jaw geometry, clearances, home."""
        return self._scene.robot

    @property
    def task(self) -> LoadedTask:
        """The task as loaded (its spec, source positions and library root)."""
        return self._scene.loaded

    def start_state(self) -> WorldState:
        """The task's start."""
        return self._scene.start_state()

    def resolve_file(self, name: str, *, key_path: tuple[str, ...], what: str = "file") -> Path:
        """A file the library names (a checkpoint), resolved as the library names it:
        relative to the library file, confined to its root, ``pkg:`` names allowed.

        Raises:
            SpecError: Located at ``key_path``: the file is missing or outside the root.
        """
        return self._scene.loaded.resolve(name, key_path=key_path, what=what)

    def support_of(self, obj: str) -> str | None:
        """The fixture an object rests on at the start, or None."""
        return support_of(self._scene.geometry, obj)

    # -- poses ------------------------------------------------------------------------------

    def tool_pose(self, state: WorldState, q_arm: FloatArray | None = None) -> RigidTransform:
        """World pose of the tool frame (+z approach, +y closing) at ``q_arm`` (the state's
        arm by default)."""
        return self._motion.tool_pose(state, q_arm)

    def tool_pose_at(self, q_arm: FloatArray) -> RigidTransform:
        """World pose of the tool frame at arm joints ``q_arm`` in the scene's own plant
        (the robot alone counts; a closed-loop controller's forward kinematics, per tick)."""
        scene = self._scene
        plant = scene.plant
        if self._fk_context is None:
            self._fk_context = plant.CreateDefaultContext()
        q = plant.GetPositions(self._fk_context)
        q[scene.robot_position_indices[: len(q_arm)]] = q_arm
        plant.SetPositions(self._fk_context, q)
        return plant.GetFrameByName(scene.robot.tcp_frame, scene.parts.robot_instance
                                    ).CalcPoseInWorld(self._fk_context)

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
        return footprints_on(self._scene.geometry, fixture, X_WO, exclude=exclude)

    def free_spot(self, fixture: str, obj: str, state: WorldState, clearance_m: float,
                  uv: FloatArray, keep_clear: Sequence[Footprint] = ()) -> FloatArray | None:
        """A point x-y on a fixture's face where ``obj`` stands clear of everything else in
        ``state`` (and of ``keep_clear``) by ``clearance_m``; the search starts at fractions
        ``uv`` of the face. None when there is no room."""
        geometry = self._scene.geometry
        others = footprints_on(geometry, fixture, state.X_WO, exclude=(obj,))
        return free_spot(geometry.top_faces[fixture], [*others, *keep_clear],
                         plan_radius(geometry, obj) + clearance_m, np.asarray(uv))

    # -- kinematics and motion --------------------------------------------------------------

    def ik(self, state: WorldState, X_WT: RigidTransform, rng: np.random.Generator, *,
           held: HeldObject | None = None, q_seed: FloatArray | None = None,
           position_tol_m: float = 1e-3, min_distance_m: float | None = None,
           restarts: int | None = None) -> IkResult:
        """Collision-free arm joints that put the tool at ``X_WT``; ``ik_failed`` if none.

        Args:
            state: The world (object poses, jaw opening).
            X_WT: The tool's pose in the world.
            rng: Source of restart seeds.
            held: An object carried in the gripper (its collisions count).
            q_seed: First seed, and the configuration the answer stays close to (the
                state's arm when omitted).
            position_tol_m: Allowed position error, metres.
            min_distance_m: Clearance to keep, metres; the motion settings' when omitted,
                0 for kinematic reach only.
            restarts: Random restarts after the seeded attempt; the settings' when omitted.
                With no clearance and no restarts the answer next to the seed is asked for
                (a point along a line, a controller's next point), which is far cheaper.
        """
        return self._motion.ik(state, X_WT, rng, held=held, q_seed=q_seed,
                               position_tol_m=position_tol_m, min_distance_m=min_distance_m,
                               restarts=restarts)

    def ik_in_box(self, state: WorldState, rng: np.random.Generator, *, p_TQ: FloatArray,
                  lo_W: FloatArray, hi_W: FloatArray, axis_T: FloatArray, axis_W: FloatArray,
                  angle_tol_rad: float, held: HeldObject | None = None,
                  q_seed: FloatArray | None = None) -> IkResult:
        """Collision-free arm joints that put a point Q of the tool frame inside a world box,
        with one tool axis along a world direction and the rotation about it free (a
        release over a region: the object level, its yaw left to the solver).

        Args:
            state: The world.
            rng: Source of restart seeds.
            p_TQ: The point Q in the tool frame, metres, shape (3,).
            lo_W: The box's low corner in the world, metres, shape (3,).
            hi_W: Its high corner.
            axis_T: A tool-frame direction, shape (3,).
            axis_W: The world direction it must point along, shape (3,).
            angle_tol_rad: Allowed angle between them.
            held: An object carried in the gripper.
            q_seed: First seed (the state's arm when omitted).
        """
        return self._motion.ik_region(state, rng, p_TQ=p_TQ, lo_W=lo_W, hi_W=hi_W,
                                      axis_T=axis_T, axis_W=axis_W,
                                      angle_tol_rad=angle_tol_rad, held=held, q_seed=q_seed)

    def plan(self, state: WorldState, q_goal: FloatArray, *,
             held: HeldObject | None = None, q_start: FloatArray | None = None
             ) -> MotionResult:
        """A collision-free arm motion to ``q_goal``; ``trajopt_failed`` if none."""
        return self._motion.plan(state, q_goal, held=held, q_start=q_start)

    def straight(self, state: WorldState, q_start: FloatArray, X_WT: RigidTransform, *,
                 speed_m_s: float, held: HeldObject | None = None) -> MotionResult:
        """A straight tool line from the pose at ``q_start`` to ``X_WT`` at ``speed_m_s``;
        ``ik_failed`` where it breaks off."""
        return self._motion.cartesian(state, q_start, X_WT, held=held, speed_m_s=speed_m_s)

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
