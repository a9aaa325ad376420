"""Compile a task into a Drake diagram: MultibodyPlant + SceneGraph + joint command sources.

The compiled diagram is built once per process and reused: rollouts change
the commanded trajectory with ``TrajectorySource.UpdateTrajectory`` and reset
the context, planners build small planning plants (:func:`build_planning_plant`)
that share the same construction code.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import yaml
from pydrake.geometry import (
    AddContactMaterial,
    Box,
    Capsule,
    CollisionFilterDeclaration,
    Convex,
    Cylinder,
    GeometryId,
    GeometrySet,
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    ProximityProperties,
    Role,
    SceneGraph,
    SceneGraphConfig,
    Shape,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import LoadModelDirectivesFromString, Parser, ProcessModelDirectives
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import (
    JointActuatorIndex,
    ModelInstanceIndex,
    PdControllerGains,
    RigidBody,
    RotationalInertia,
    SpatialInertia,
    UnitInertia,
)
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.errors import SceneError
from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene.robots import RobotModel, get_model
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.models import Body, ObjectSpec, PhysicsConfig
from mosaic_spec.spec.world import TaskGeometry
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

# Point stiffness of every contact, N/m. Drake's default (1e6) with a 2e-3 step
# kept the resting plate within 0.1 mm once dissipation was lowered.
_POINT_STIFFNESS = 1.0e6


def pose_to_rigid_transform(X: FloatArray) -> RigidTransform:
    """Drake transform of a 7-vector ``[x, y, z, qw, qx, qy, qz]``."""
    from pydrake.common.eigen_geometry import Quaternion

    q = np.asarray(X[3:], dtype=float)
    return RigidTransform(Quaternion(q / np.linalg.norm(q)), np.asarray(X[:3], dtype=float))


def rigid_transform_to_pose(X: RigidTransform) -> FloatArray:
    """7-vector ``[x, y, z, qw, qx, qy, qz]`` of a Drake transform, with ``qw >= 0``."""
    q = X.rotation().ToQuaternion().wxyz()
    if q[0] < 0:
        q = -q
    return np.concatenate([X.translation(), q])


@dataclass(frozen=True)
class HeldObject:
    """An object welded to the gripper's tool frame in a planning plant.

    Attributes:
        name: The object's name.
        X_TO: Pose of the object in the tool (tcp) frame, 7-vector.
    """

    name: str
    X_TO: FloatArray


@dataclass
class PlantParts:
    """What :func:`_populate` added to a builder."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    robot: RobotModel
    robot_instance: ModelInstanceIndex
    object_bodies: dict[str, RigidBody]
    # GeometryId -> owner name: "robot", a fixture name, or an object name.
    geometry_owner: dict[GeometryId, str] = field(default_factory=dict)


def _shape_of(body: Body, source: LoadedTask | None,
              key_path: tuple[str, ...] = ()) -> list[tuple[RigidTransform, Shape]]:
    """The Drake shapes of a spec body, each with its pose in the body frame."""
    if body.box is not None:
        return [(RigidTransform(), Box(*body.box))]
    if body.cylinder is not None:
        return [(RigidTransform(), Cylinder(body.cylinder.radius, body.cylinder.length))]
    if body.sphere is not None:
        return [(RigidTransform(), Sphere(body.sphere.radius))]
    if body.capsule is not None:
        return [(RigidTransform(), Capsule(body.capsule.radius, body.capsule.length))]
    if body.open_box is not None:
        sx, sy, sz = body.open_box.size
        w = body.open_box.wall
        return [
            (RigidTransform([0, 0, w / 2]), Box(sx, sy, w)),
            (RigidTransform([(sx - w) / 2, 0, sz / 2]), Box(w, sy, sz)),
            (RigidTransform([-(sx - w) / 2, 0, sz / 2]), Box(w, sy, sz)),
            (RigidTransform([0, (sy - w) / 2, sz / 2]), Box(sx - 2 * w, w, sz)),
            (RigidTransform([0, -(sy - w) / 2, sz / 2]), Box(sx - 2 * w, w, sz)),
        ]
    assert body.mesh is not None
    if source is None:
        raise SceneError(f"mesh {body.mesh.file!r} needs the task's source to resolve")
    path = source.resolve(body.mesh.file, key_path=(*key_path, "mesh", "file"))
    return [(RigidTransform(), Convex(str(path), body.mesh.scale))]


def _support_spheres(body: Body) -> list[tuple[RigidTransform, Shape]]:
    """Small spheres flush with the rims of a free body's flat faces.

    Point contact between two flat faces yields a single contact point, so a
    plate resting on the table balances on one point and slides off an edge it
    overhangs (measured: 3 cm in 0.2 s at 6 cm overhang). Spheres at the rims
    of the faces give it a stable ring of contacts (0.3 mm in 0.2 s). They are
    flush, not proud: 0.5 mm proud made the resting plate pop and slide 1.7 cm.
    A cylinder gets 24 per face: with 8, the centre of mass sits on the edge of the
    support polygon once the plate overhangs 4.5 cm, and in 2 s holds it fell at 7, 8,
    9 and 10 cm overhang depending on its yaw; with 24 it held at every yaw up to 9 cm.
    """
    proud = 0.0
    if body.cylinder is not None:
        r, h = body.cylinder.radius, body.cylinder.length
        ring = [(0.9 * r * np.cos(a), 0.9 * r * np.sin(a))
                for a in np.linspace(0, 2 * np.pi, 24, endpoint=False)]
    elif body.box is not None:
        sx, sy, h = body.box
        ring = [(0.45 * sx * i, 0.45 * sy * j) for i in (-1, 1) for j in (-1, 1)]
    else:
        return []
    radius = min(0.004, h / 4)
    z = h / 2 - radius + proud
    return [(RigidTransform([x, y, side * z]), Sphere(radius))
            for x, y in ring for side in (-1, 1)]


def _spatial_inertia(obj: ObjectSpec) -> SpatialInertia:
    m = obj.mass
    if obj.inertia is not None:
        i = obj.inertia
        rot = RotationalInertia(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz)
        return SpatialInertia(m, np.zeros(3), UnitInertia(rot * (1.0 / m)))
    if obj.box is not None:
        return SpatialInertia.SolidBoxWithMass(m, *obj.box)
    if obj.cylinder is not None:
        return SpatialInertia.SolidCylinderWithMass(m, obj.cylinder.radius,
                                                     obj.cylinder.length, [0, 0, 1])
    if obj.sphere is not None:
        return SpatialInertia.SolidSphereWithMass(m, obj.sphere.radius)
    if obj.capsule is not None:
        return SpatialInertia.SolidCapsuleWithMass(m, obj.capsule.radius, obj.capsule.length,
                                                    [0, 0, 1])
    if obj.open_box is not None:
        sx, sy, sz = obj.open_box.size
        return SpatialInertia.SolidBoxWithMass(m, sx, sy, sz)
    # A mesh object: treat as a 10 cm cube of that mass unless inertia is given.
    return SpatialInertia.SolidBoxWithMass(m, 0.1, 0.1, 0.1)


def _proximity(friction: float, physics: PhysicsConfig) -> ProximityProperties:
    props = ProximityProperties()
    AddContactMaterial(
        dissipation=physics.hunt_crossley_dissipation,
        point_stiffness=_POINT_STIFFNESS,
        friction=CoulombFriction(friction, friction),
        properties=props,
    )
    return props


def _register(plant: MultibodyPlant, rb: RigidBody, X_BF: RigidTransform, name: str, body: Body,
              physics: PhysicsConfig, source: LoadedTask | None,
              owner: dict[GeometryId, str], key_path: tuple[str, ...]) -> None:
    for k, (X_FG, shape) in enumerate(_shape_of(body, source, key_path)):
        X_BG = X_BF @ X_FG
        geom_name = f"{name}::{k}"
        gid = plant.RegisterCollisionGeometry(rb, X_BG, shape, geom_name,
                                              _proximity(body.friction, physics))
        plant.RegisterVisualGeometry(rb, X_BG, shape, geom_name, np.asarray(body.color))
        owner[gid] = name


def _populate(builder: DiagramBuilder, loaded: LoadedTask, geometry: TaskGeometry, *,
              held: HeldObject | None = None,
              weld_objects_at: Mapping[str, FloatArray] | None = None) -> PlantParts:
    """Add the task's plant and scene graph to a builder; the plant is finalised.

    Args:
        builder: The builder.
        loaded: The task.
        geometry: Its resolved geometry.
        held: An object to weld to the tool frame instead of leaving it free.
        weld_objects_at: Weld the other objects to the world at these poses (planning
            plants, whose positions must be the robot's joints only).
    """
    task = loaded.task
    physics = task.scene.physics
    plant_config = MultibodyPlantConfig(
        time_step=physics.time_step_s,
        contact_model=physics.contact_model,
        discrete_contact_approximation="lagged",
    )
    sg_config = SceneGraphConfig()
    # drake-notes pitfall 1: the default dissipation lets a resting plate sink at 2e-3 s.
    sg_config.default_proximity_properties.hunt_crossley_dissipation = (
        physics.hunt_crossley_dissipation
    )
    plant, scene_graph = AddMultibodyPlant(plant_config=plant_config,
                                           scene_graph_config=sg_config, builder=builder)
    parser = Parser(plant)

    robot_spec = task.scene.robot
    robot = get_model(robot_spec.model or "ur10e_gripper")
    robot_file = loaded.resolve(robot_spec.file, key_path=("scene", "robot", "file")) \
        if robot_spec.file else robot.file
    try:
        (robot_instance,) = parser.AddModels(str(robot_file))
    except (RuntimeError, ValueError) as exc:
        raise SceneError(f"{robot_file}: Drake cannot parse the robot model: {exc}") from exc
    X_WBase = pose_to_rigid_transform(_base_pose(geometry))
    plant.WeldFrames(plant.world_frame(),
                     plant.GetFrameByName(robot.base_link, robot_instance), X_WBase)

    owner: dict[GeometryId, str] = {}
    # Fixtures are registered on the world body: they never move, and welding
    # dozens of bodies would only add joints for Drake to skip.
    for name, fixture in task.scene.fixtures.items():
        _register(plant, plant.world_body(), pose_to_rigid_transform(geometry.X_WF[name]),
                  name, fixture, physics, loaded, owner, ("scene", "fixtures", name))

    object_bodies: dict[str, RigidBody] = {}
    for name, obj in task.scene.objects.items():
        instance = plant.AddModelInstance(f"object_{name}")
        rb = plant.AddRigidBody(name, instance, _spatial_inertia(obj))
        _register(plant, rb, RigidTransform(), name, obj, physics, loaded, owner,
                  ("scene", "objects", name))
        for k, (X_BG, sphere) in enumerate(_support_spheres(obj)):
            gid = plant.RegisterCollisionGeometry(rb, X_BG, sphere, f"{name}::support{k}",
                                                  _proximity(obj.friction, physics))
            owner[gid] = name
        object_bodies[name] = rb
        if held is not None and held.name == name:
            plant.WeldFrames(plant.GetFrameByName(robot.tcp_frame, robot_instance),
                             rb.body_frame(), pose_to_rigid_transform(held.X_TO))
        elif weld_objects_at is not None:
            plant.WeldFrames(plant.world_frame(), rb.body_frame(),
                             pose_to_rigid_transform(weld_objects_at[name]))
        else:
            plant.SetDefaultFloatingBaseBodyPose(
                rb, pose_to_rigid_transform(geometry.X_WO_start[name]))

    if task.scene.directives:
        text = yaml.safe_dump({"directives": list(task.scene.directives)})
        try:
            directives = LoadModelDirectivesFromString(text)
            ProcessModelDirectives(directives, plant, parser)
        except (RuntimeError, ValueError) as exc:
            raise SceneError(f"scene.directives: Drake rejected the model directives: {exc}") \
                from exc

    _set_pd_gains(plant, robot, robot_instance)
    plant.Finalize()

    parts = PlantParts(plant, scene_graph, robot, robot_instance, object_bodies, owner)
    for body_index in plant.GetBodyIndices(robot_instance):
        for gid in plant.GetCollisionGeometriesForBody(plant.get_body(body_index)):
            owner[gid] = "robot"
    world_geoms = [gid for gid, name in owner.items() if name in task.scene.fixtures]
    _filter_base_contacts(plant, scene_graph, robot, robot_instance, world_geoms)
    return parts


def _base_pose(geometry: TaskGeometry) -> FloatArray:
    from mosaic_spec.spec.world import pose_vector

    frames = {"world": np.array([0.0, 0, 0, 1, 0, 0, 0]), **geometry.X_WF}
    return pose_vector(geometry.task.scene.robot.base, frames)


def _set_pd_gains(plant: MultibodyPlant, robot: RobotModel, instance: ModelInstanceIndex) -> None:
    # drake-notes pitfall 2: gains must be set before Finalize on a discrete plant.
    gains = dict(zip(robot.arm_joints, zip(robot.arm_kp, robot.arm_kd, strict=True), strict=True))
    for joint_name in robot.gripper_joints:
        gains[joint_name] = (robot.gripper_kp, robot.gripper_kd)
    # GetJointActuatorIndices(instance) is empty before Finalize, so walk them all.
    for i in range(plant.num_actuators()):
        actuator = plant.get_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() != instance:
            continue
        kp, kd = gains[actuator.joint().name()]
        actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))


def _filter_base_contacts(plant: MultibodyPlant, scene_graph: SceneGraph, robot: RobotModel,
                          instance: ModelInstanceIndex, world_geoms: list[GeometryId]) -> None:
    """The base and shoulder sit on whatever the robot is mounted on; ignore those contacts."""
    if not world_geoms:
        return
    near_base = GeometrySet()
    base = plant.GetBodyByName(robot.base_link, instance)
    shoulder = plant.GetJointByName(robot.arm_joints[0], instance).child_body()
    for body in (base, shoulder):
        for gid in plant.GetCollisionGeometriesForBody(body):
            near_base.Add(gid)
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeBetween(near_base, GeometrySet(world_geoms))
    )


@dataclass
class CompiledScene:
    """A task compiled into a Drake diagram that can simulate commanded joint trajectories.

    The diagram is: plant + scene graph, a ``TrajectorySource`` of the desired
    robot state ``[q_d; v_d]`` (actuator order) into the plant's desired-state
    port, and a ``TrajectorySource`` of gravity feed-forward torques into its
    actuation port (drake-notes pitfall 2: without it the tip sags 7 mm).
    """

    loaded: LoadedTask
    geometry: TaskGeometry
    diagram: Diagram
    parts: PlantParts
    desired_state_source: TrajectorySource
    feedforward_source: TrajectorySource
    visualizer: MeshcatVisualizer | None = None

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
        opening = min(robot.gripper_open_m, self.robot.gripper_open_max_m)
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
        q[self.robot_position_indices] = np.concatenate([state.q_arm, state.q_gripper])
        plant.SetPositions(ctx, q)
        plant.SetVelocities(ctx, np.zeros(plant.num_velocities()))
        for name, rb in self.parts.object_bodies.items():
            if name in state.X_WO and rb.is_floating_base_body():
                plant.SetFreeBodyPose(ctx, rb, pose_to_rigid_transform(state.X_WO[name]))

    def read_state(self, root: Context, grasped: str | None = None) -> WorldState:
        """Read a world state from a diagram context.

        Args:
            root: A diagram context.
            grasped: What the caller knows to be held; the rollout decides this from contacts.
        """
        plant, ctx = self.plant, self.plant_context(root)
        q = plant.GetPositions(ctx)[self.robot_position_indices]
        poses = {name: rigid_transform_to_pose(plant.EvalBodyPoseInWorld(ctx, rb))
                 for name, rb in self.parts.object_bodies.items()}
        return WorldState(q[: self.n_arm], q[self.n_arm:], poses, grasped)

    def X_WT(self, root: Context) -> RigidTransform:
        """Pose of the tool (tcp) frame in the world."""
        plant = self.plant
        frame = plant.GetFrameByName(self.robot.tcp_frame, self.parts.robot_instance)
        return frame.CalcPoseInWorld(self.plant_context(root))


def compile_scene(loaded: LoadedTask, geometry: TaskGeometry | None = None, *,
                  meshcat: Meshcat | None = None) -> CompiledScene:
    """Compile a loaded task into a simulation diagram.

    Args:
        loaded: The task.
        geometry: Its resolved geometry, if already computed.
        meshcat: Add a Meshcat visualizer publishing to this instance (for rendering only;
            simulations for planning leave it out).

    Raises:
        SceneError: If Drake rejects a model or a directive.
    """
    geometry = geometry or TaskGeometry.from_task(loaded.task)
    builder = DiagramBuilder()
    parts = _populate(builder, loaded, geometry)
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
    return CompiledScene(loaded, geometry, diagram, parts, desired, feedforward, visualizer)


def build_planning_plant(loaded: LoadedTask, geometry: TaskGeometry,
                         object_poses: Mapping[str, FloatArray], *,
                         held: HeldObject | None = None) -> tuple[Diagram, PlantParts]:
    """A plant for IK and trajectory optimisation whose positions are the robot's joints only.

    Objects are welded where ``object_poses`` puts them, and ``held`` is welded to the tool
    frame so that it is carried along. Only pairs that involve the robot or the held object
    are checked for collision: objects resting on the table touch it by design.

    Args:
        loaded: The task.
        geometry: Its resolved geometry.
        object_poses: World pose of every object that is not held.
        held: The object in the gripper, if any.
    """
    builder = DiagramBuilder()
    parts = _populate(builder, loaded, geometry, held=held, weld_objects_at=object_poses)
    moving = {"robot"} | ({held.name} if held is not None else set())
    still = GeometrySet([g for g, owner in parts.geometry_owner.items() if owner not in moving])
    robot = GeometrySet([g for g, owner in parts.geometry_owner.items() if owner == "robot"])
    manager = parts.scene_graph.collision_filter_manager()
    manager.Apply(CollisionFilterDeclaration().ExcludeWithin(still))
    if held is not None:
        carried = GeometrySet([g for g, o in parts.geometry_owner.items() if o == held.name])
        # The held object touches the jaws by design.
        manager.Apply(CollisionFilterDeclaration().ExcludeBetween(carried, robot))
    diagram = builder.Build()
    return diagram, parts
