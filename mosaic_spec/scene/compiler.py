"""Compile a task into a Drake diagram: MultibodyPlant + SceneGraph + joint command sources.

The compiled diagram is built once per process and reused: rollouts change
the commanded trajectory with ``TrajectorySource.UpdateTrajectory`` and reset
the context, planners build small planning plants (:func:`build_planning_plant`)
that share the same construction code.
"""

from __future__ import annotations

import logging
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role, SceneGraph
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene._directives import lift_directive_bodies
from mosaic_spec.scene._plant import (
    HeldObject,
    PlantParts,
    build_planning_plant,
    populate_plant,
    pose_to_rigid_transform,
    rigid_transform_to_pose,
)
from mosaic_spec.scene.robots import RobotModel
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.state import WorldState

__all__ = [
    "CompiledScene",
    "HeldObject",
    "PlantParts",
    "build_planning_plant",
    "compile_scene",
    "pose_to_rigid_transform",
    "rigid_transform_to_pose",
]


_log = logging.getLogger(__name__)


@dataclass
class CompiledScene:
    """A task compiled into a Drake diagram that can simulate commanded joint trajectories.

    The diagram is: plant + scene graph, a ``TrajectorySource`` of the desired
    robot state ``[q_d; v_d]`` (actuator order) into the plant's desired-state
    port, and a ``TrajectorySource`` of gravity feed-forward torques into its
    actuation port (measured: without it the tip sags 7 mm under gravity).
    """

    loaded: LoadedTask
    geometry: TaskGeometry
    diagram: Diagram
    parts: PlantParts
    desired_state_source: TrajectorySource
    feedforward_source: TrajectorySource
    visualizer: MeshcatVisualizer | None = None
    # The task as given to compile_scene, before the directives' bodies were lifted into it
    # (what another plant of the same task is built from: with_sleeping).
    source: LoadedTask | None = None

    @property
    def sleeping(self) -> frozenset[str]:
        """Objects welded at a per-context pose instead of free (see :meth:`with_sleeping`)."""
        return self.parts.sleeping

    def with_sleeping(self, names: Collection[str]) -> CompiledScene:
        """The same task compiled with ``names`` asleep: each welded to a frame on the world
        whose pose :meth:`write_state` sets from the state, so one such scene serves every
        pose of them. Objects that come from directives stay free."""
        source = self.source or self.loaded
        geometry = None if source.task.scene.directives else self.geometry
        return compile_scene(source, geometry, sleeping=names)

    @property
    def plant(self) -> MultibodyPlant:
        """The multibody plant."""
        return self.parts.plant

    @property
    def scene_graph(self) -> SceneGraph:
        """The scene graph."""
        return self.parts.scene_graph

    @property
    def robot(self) -> RobotModel:
        """Metadata of the robot model."""
        return self.parts.robot

    @property
    def object_names(self) -> tuple[str, ...]:
        """Names of the free objects, in spec order."""
        return tuple(self.parts.object_bodies)

    @cached_property
    def robot_position_indices(self) -> np.ndarray:
        """Indices into the plant's q of the robot command vector ``[arm..., gripper...]``."""
        plant, inst = self.plant, self.parts.robot_instance
        names = (*self.robot.arm_joints, *self.robot.gripper_joints)
        return np.array([plant.GetJointByName(n, inst).position_start() for n in names])

    @cached_property
    def actuator_order(self) -> np.ndarray:
        """For each actuator of the robot (in Drake's order), its index in the command vector."""
        plant, inst = self.plant, self.parts.robot_instance
        names = [*self.robot.arm_joints, *self.robot.gripper_joints]
        return np.array([names.index(plant.get_joint_actuator(i).joint().name())
                         for i in plant.GetJointActuatorIndices(inst)])

    @property
    def n_arm(self) -> int:
        """Number of arm joints."""
        return len(self.robot.arm_joints)

    def create_context(self) -> Context:
        """A fresh diagram context at the start state."""
        context = self.diagram.CreateDefaultContext()
        self.write_state(context, self.start_state())
        return context

    def plant_context(self, root: Context) -> Context:
        """The plant's sub-context of a diagram context."""
        return self.plant.GetMyMutableContextFromRoot(root)

    def start_state(self) -> WorldState:
        """The task's start: the start poses and the start (or home) configuration."""
        robot = self.loaded.task.scene.robot
        # Unless the task says otherwise, the jaws start 80 % open: 0.04 m of the shipped
        # gripper's 0.05 m, the opening its tasks were measured with. Written as 4 / 5 so
        # that it is exactly 0.04 there (0.8 * 0.05 is 0.04000000000000001).
        wanted = self.robot.gripper_open_max_m * 4 / 5 if robot.gripper_open_m is None \
            else robot.gripper_open_m
        opening = min(wanted, self.robot.gripper_open_max_m)
        return WorldState(
            q_arm=self.geometry.q_arm_start,
            q_gripper=np.full(len(self.robot.gripper_joints), opening),
            X_WO=dict(self.geometry.X_WO_start),
            grasped=None,
        )

    def write_state(self, root: Context, state: WorldState) -> None:
        """Set the robot and every object in a diagram context; velocities become zero."""
        plant, ctx = self.plant, self.plant_context(root)
        q = plant.GetPositions(ctx)
        q_command = np.concatenate([state.q_arm, state.q_gripper])
        q[self.robot_position_indices] = q_command
        for name, value in self.robot.coupled_positions(q_command).items():
            q[plant.GetJointByName(name, self.parts.robot_instance).position_start()] = value
        plant.SetPositions(ctx, q)
        plant.SetVelocities(ctx, np.zeros(plant.num_velocities()))
        frames = self.parts.object_frames
        for name, rb in self.parts.object_bodies.items():
            if name not in state.X_WO:
                continue
            if rb.is_floating_base_body():
                plant.SetFreeBodyPose(ctx, rb, pose_to_rigid_transform(state.X_WO[name]))
            elif name in self.parts.sleeping:
                frames[name].SetPoseInParentFrame(ctx, pose_to_rigid_transform(state.X_WO[name]))

    def read_state(self, root: Context, grasped: str | None = None,
                   poses: Mapping[str, FloatArray] | None = None) -> WorldState:
        """Read a world state from a diagram context.

        Args:
            root: A diagram context.
            grasped: What the caller knows to be held; the rollout decides this from contacts.
            poses: Poses known already, taken as they are (a sleeping object's, which keeps
                the bits it was written with).
        """
        plant, ctx = self.plant, self.plant_context(root)
        q = plant.GetPositions(ctx)[self.robot_position_indices]
        known = poses or {}
        X_WO = {name: known[name] if name in known
                else rigid_transform_to_pose(plant.EvalBodyPoseInWorld(ctx, rb))
                for name, rb in self.parts.object_bodies.items()}
        return WorldState(q[: self.n_arm], q[self.n_arm:], X_WO, grasped)

    def X_WT(self, root: Context) -> RigidTransform:
        """Pose of the tool (tcp) frame in the world."""
        plant = self.plant
        frame = plant.GetFrameByName(self.robot.tcp_frame, self.parts.robot_instance)
        return frame.CalcPoseInWorld(self.plant_context(root))



def _geometry_before_directives(loaded: LoadedTask) -> TaskGeometry:
    """The geometry the plant is built from. A region may stand on a fixture that only the
    directives add (``on: table`` of a Drake table), so with directives the regions wait
    for the full geometry, which is computed once their bodies are lifted into the spec."""
    task = loaded.task
    if task.scene.directives:
        scene = task.scene.model_copy(update={"regions": {}})
        task = task.model_copy(update={"scene": scene})
    return TaskGeometry.from_task(task, loaded.robot)


def compile_scene(loaded: LoadedTask, geometry: TaskGeometry | None = None, *,
                  meshcat: Meshcat | None = None, sleeping: Collection[str] = ()
                  ) -> CompiledScene:
    """Compile a loaded task into a simulation diagram.

    Args:
        loaded: The task.
        geometry: Its resolved geometry, if already computed.
        meshcat: Add a Meshcat visualizer publishing to this instance (for rendering only;
            simulations for planning leave it out).
        sleeping: Objects welded at a pose set per context instead of free
            (:meth:`CompiledScene.with_sleeping`).

    Raises:
        SceneError: If Drake rejects a model or a directive.
    """
    source = loaded
    geometry = geometry or _geometry_before_directives(loaded)
    builder = DiagramBuilder()
    parts = populate_plant(builder, loaded, geometry, sleeping=sleeping)
    if parts.directive_bodies is not None:
        # Bodies of the directives become objects and fixtures: goals, regions, skills and
        # the scene checks read them from the task and its geometry, so both are extended.
        loaded = lift_directive_bodies(parts.plant, parts.scene_graph, parts.directive_bodies,
                                       loaded)
        geometry = TaskGeometry.from_task(loaded.task, loaded.robot)
    plant, inst = parts.plant, parts.robot_instance
    n_cmd = len(parts.robot.arm_joints) + len(parts.robot.gripper_joints)
    q_home = np.zeros(n_cmd)
    still = PiecewisePolynomial.ZeroOrderHold([0.0, 1.0], np.column_stack([q_home, q_home]))
    desired = builder.AddSystem(TrajectorySource(still, output_derivative_order=1))
    desired.set_name("desired_state")
    feedforward = builder.AddSystem(TrajectorySource(
        PiecewisePolynomial.ZeroOrderHold([0.0, 1.0], np.zeros((n_cmd, 2)))))
    feedforward.set_name("gravity_feedforward")
    builder.Connect(desired.get_output_port(), plant.get_desired_state_input_port(inst))
    builder.Connect(feedforward.get_output_port(), plant.get_actuation_input_port(inst))
    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder, parts.scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration))
    diagram = builder.Build()
    diagram.set_name(f"mosaic_{loaded.task.name}")
    return CompiledScene(loaded, geometry, diagram, parts, desired, feedforward, visualizer,
                         source)
