"""The task's multibody plant: the robot, the fixtures and objects, PD gains, filters.

:func:`populate_plant` adds the plant and scene graph of a task to a builder;
the simulation diagram (:mod:`mosaic_spec.scene.compiler`) and the small
planning plants of :func:`build_planning_plant` share it.
"""

from __future__ import annotations

import os
from collections.abc import Collection
from dataclasses import dataclass, field

import numpy as np
from pydrake.geometry import (
    CollisionFilterDeclaration,
    GeometryId,
    GeometrySet,
    SceneGraph,
    SceneGraphConfig,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import LoadModelDirectivesFromString, Parser, ProcessModelDirectives
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import FixedOffsetFrame, ModelInstanceIndex, RigidBody
from pydrake.systems.framework import Diagram, DiagramBuilder

from mosaic_spec.errors import SceneError
from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene._bodies import proximity, register_body, spatial_inertia, support_spheres
from mosaic_spec.scene._directive_files import read_directives
from mosaic_spec.scene._directive_shape import explain_drake_error
from mosaic_spec.scene._directives import (
    DirectiveBodies,
    DirectiveFixture,
    DirectiveObject,
    directive_bodies,
)
from mosaic_spec.scene._pairs import PrunedPairs
from mosaic_spec.scene._pairs import prune_pairs as prune_unreachable
from mosaic_spec.scene._robot_geometry import filter_self_collisions
from mosaic_spec.scene._robot_plant import add_robot, quiet_drake
from mosaic_spec.scene.robots import RobotModel
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.task_geometry import TaskGeometry, pose_vector

__all__ = [
    "HeldObject",
    "PlantParts",
    "build_planning_plant",
    "populate_plant",
    "pose_to_rigid_transform",
    "rigid_transform_to_pose",
]


PHYSICS_ENV = "MOSAIC_PHYSICS"
"""``MOSAIC_PHYSICS=cenic`` (or ``cenic:ACCURACY``) builds simulation plants continuous and
integrates them with Drake's CENIC instead of the discrete step: an experiment of issue 23
(docs/performance.md), not a setting of the spec."""


def continuous_physics() -> float | None:
    """The CENIC accuracy that ``MOSAIC_PHYSICS`` asks for, or None for the discrete step."""
    value = os.environ.get(PHYSICS_ENV, "")
    if not value.startswith("cenic"):
        return None
    return float(value.split(":", 1)[1]) if ":" in value else 1e-3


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
    """What :func:`populate_plant` added to a builder."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    robot: RobotModel
    robot_instance: ModelInstanceIndex
    object_bodies: dict[str, RigidBody]
    # GeometryId -> owner name: "robot", a fixture name, or an object name.
    geometry_owner: dict[GeometryId, str] = field(default_factory=dict)
    # The bodies of the task's directives that are objects and fixtures (scene._directives).
    directive_bodies: DirectiveBodies | None = None
    # Planning plants, and sleeping objects of a simulation plant: the frame each such object
    # is welded to (the world's or, for the held object, the tool's), whose pose in its parent
    # is a parameter of the context.
    object_frames: dict[str, FixedOffsetFrame] = field(default_factory=dict)
    # Simulation plants only: the objects welded to a frame on the world instead of free
    # (sleeping; see mosaic_spec.sim.sleeping), without support spheres.
    sleeping: frozenset[str] = frozenset()
    # The contact pairs that cannot happen, filtered (None when not asked to).
    pruned: PrunedPairs | None = None



def populate_plant(builder: DiagramBuilder, loaded: LoadedTask, geometry: TaskGeometry, *,
                   planning: bool = False, held: str | None = None,
                   sleeping: Collection[str] = (), prune_pairs: bool = True) -> PlantParts:
    """Add the task's plant and scene graph to a builder; the plant is finalised.

    Args:
        builder: The builder.
        loaded: The task.
        geometry: Its resolved geometry.
        planning: Weld every object to a frame of its own instead of leaving it free, so
            that the plant's positions are the robot's joints only; the frames' poses are
            parameters of the context (see :func:`build_planning_plant`).
        held: With ``planning``, the object whose frame hangs from the tool frame.
        sleeping: Without ``planning``, objects of ``scene.objects`` welded to a frame on
            the world whose pose is a parameter of the context (set by
            ``CompiledScene.write_state``), without support spheres: Drake drops them from
            the velocities, and their contacts with the fixtures and with each other are
            filtered (one welded group). Objects of the directives stay free.
        prune_pairs: Filter the contact pairs that cannot happen (``_pairs.prune_pairs``);
            False only to count them (``tests/perf/bench_physics.py``).
    """
    task = loaded.task
    physics = task.scene.physics
    plant_config = MultibodyPlantConfig(
        time_step=0.0 if continuous_physics() and not planning else physics.time_step_s,
        contact_model=physics.contact_model,
        discrete_contact_approximation="lagged",
    )
    sg_config = SceneGraphConfig()
    # Drake's default dissipation lets a resting plate sink at a 2e-3 s step (measured; see
    # docs/architecture.md, Physics decisions).
    sg_config.default_proximity_properties.hunt_crossley_dissipation = (
        physics.hunt_crossley_dissipation
    )
    plant, scene_graph = AddMultibodyPlant(plant_config=plant_config,
                                           scene_graph_config=sg_config, builder=builder)
    parser = Parser(plant)

    if loaded.robot is None:
        raise SceneError("the task's robot was not loaded; load tasks with spec.load_task",
                         code="robot_model_rejected")
    X_WBase = pose_to_rigid_transform(_base_pose(geometry))
    robot, robot_instance = add_robot(plant, parser, loaded.robot, X_WBase)

    owner: dict[GeometryId, str] = {}
    # Fixtures are registered on the world body: they never move, and welding
    # dozens of bodies would only add joints for Drake to skip.
    for name, fixture in task.scene.fixtures.items():
        if isinstance(fixture, DirectiveFixture):
            continue  # its body comes from the directives below
        register_body(plant, plant.world_body(), pose_to_rigid_transform(geometry.X_WF[name]),
                      name, fixture, physics, loaded, owner, ("scene", "fixtures", name))

    object_bodies: dict[str, RigidBody] = {}
    frames: dict[str, FixedOffsetFrame] = {}
    asleep = frozenset() if planning else frozenset(
        n for n in sleeping if not isinstance(task.scene.objects.get(n), DirectiveObject | None))
    for name, obj in task.scene.objects.items():
        if isinstance(obj, DirectiveObject):
            continue  # its body comes from the directive below
        instance = plant.AddModelInstance(f"object_{name}")
        rb = plant.AddRigidBody(name, instance, spatial_inertia(obj))
        register_body(plant, rb, RigidTransform(), name, obj, physics, loaded, owner,
                      ("scene", "objects", name))
        # A sleeping body rests on nothing: its contacts with the fixtures are filtered.
        for k, (X_BG, sphere) in enumerate(() if name in asleep else support_spheres(obj)):
            gid = plant.RegisterCollisionGeometry(rb, X_BG, sphere, f"{name}::support{k}",
                                                  proximity(obj.friction, physics))
            owner[gid] = name
        object_bodies[name] = rb
        if name in asleep:
            frame = plant.AddFrame(FixedOffsetFrame(
                f"{name}_sleeping_pose", plant.world_frame(),
                pose_to_rigid_transform(geometry.X_WO_start[name])))
            plant.WeldFrames(frame, rb.body_frame(), RigidTransform())
            frames[name] = frame
        else:
            _place(plant, robot, robot_instance, rb, name, geometry, planning, held, frames)

    bodies = _add_directives(plant, parser, loaded) if task.scene.directives else None
    if bodies is not None:
        for name, rb in bodies.free.items():
            object_bodies[name] = rb
            if name in geometry.X_WO_start:
                _place(plant, robot, robot_instance, rb, name, geometry, planning, held, frames)
        for name, rb in {**bodies.free, **bodies.welded}.items():
            for gid in plant.GetCollisionGeometriesForBody(rb):
                owner[gid] = name

    plant.Finalize()

    parts = PlantParts(plant, scene_graph, robot, robot_instance, object_bodies, owner,
                       directive_bodies=bodies, object_frames=frames, sleeping=asleep)
    for body_index in plant.GetBodyIndices(robot_instance):
        for gid in plant.GetCollisionGeometriesForBody(plant.get_body(body_index)):
            owner[gid] = "robot"
    fixtures = {*task.scene.fixtures, *(bodies.welded if bodies is not None else ())}
    world_geoms = [gid for gid, name in owner.items() if name in fixtures]
    _filter_base_contacts(plant, scene_graph, robot, robot_instance, world_geoms)
    if robot.description is not None:
        filter_self_collisions(plant, scene_graph, robot_instance,
                               robot.description.ignore_collisions_within_joints)
    if prune_pairs:
        parts.pruned = prune_unreachable(plant, scene_graph, robot_instance, world_geoms)
    return parts



def _add_directives(plant: MultibodyPlant, parser: Parser,
                    loaded: LoadedTask) -> DirectiveBodies:
    """Process the task's directives into the plant; the bodies they add.

    Raises:
        SceneError: ``directives_rejected`` (located at ``scene.directives``) when Drake
            refuses them, or ``name_clash``.
        SpecError: For a file they name that does not resolve (see ``_directive_files``).
    """
    before = {ModelInstanceIndex(i) for i in range(plant.num_model_instances())}
    source = read_directives(loaded)
    try:
        directives = LoadModelDirectivesFromString(source.text)
        with quiet_drake():
            ProcessModelDirectives(directives, plant, parser)
    except (RuntimeError, ValueError) as exc:
        instances = [plant.GetModelInstanceName(ModelInstanceIndex(i))
                     for i in range(plant.num_model_instances())]
        explained = explain_drake_error(str(exc), source.names_at, instances)
        if explained is not None:
            raise SceneError(explained[0], code="directives_rejected",
                             location=explained[1]) from exc
        raise SceneError(f"scene.directives: Drake rejected the model directives: {exc}",
                         code="directives_rejected",
                         location=loaded.locate(("scene", "directives"))) from exc
    _float_in_world(plant, parser, before, source.text)
    return directive_bodies(plant, before, loaded, source)


_FLOATING_JOINTS = ("quaternion_floating", "rpy_floating")


def _float_in_world(plant: MultibodyPlant, parser: Parser, before: set[ModelInstanceIndex],
                    text: str) -> None:
    """Free bodies whose ``default_free_body_pose`` has a ``base_frame`` float in the world.

    Drake gives such a body a floating joint on the base frame's body, so its positions
    would be relative to that body; every object of a world state is a pose in the world, set
    and read as a floating base body's. The joint is replaced by the world's, and the body
    starts where Drake puts it (read off a finalised copy of the same directives).
    """
    world = plant.world_body().index()
    joints = [plant.get_joint(j) for i in range(plant.num_model_instances())
              if ModelInstanceIndex(i) not in before
              for j in plant.GetJointIndices(ModelInstanceIndex(i))
              if plant.get_joint(j).type_name() in _FLOATING_JOINTS
              and plant.get_joint(j).parent_body().index() != world]
    if not joints:
        return
    scratch = MultibodyPlant(0.0)
    scratch_parser = Parser(scratch)
    scratch_parser.package_map().AddMap(parser.package_map())
    with quiet_drake():
        ProcessModelDirectives(LoadModelDirectivesFromString(text), scratch, scratch_parser)
    scratch.Finalize()
    context = scratch.CreateDefaultContext()
    for joint in joints:
        body = joint.child_body()
        instance = scratch.GetModelInstanceByName(plant.GetModelInstanceName(
            body.model_instance()))
        X_WB = scratch.EvalBodyPoseInWorld(context, scratch.GetBodyByName(body.name(),
                                                                          instance))
        plant.RemoveJoint(joint)
        plant.SetDefaultFloatingBaseBodyPose(body, X_WB)


def _place(plant: MultibodyPlant, robot: RobotModel, robot_instance: ModelInstanceIndex,
           rb: RigidBody, name: str, geometry: TaskGeometry, planning: bool, held: str | None,
           frames: dict[str, FixedOffsetFrame]) -> None:
    """Weld an object to a frame of its own (planning plants), or leave it free at its start.

    The frame hangs from the tool frame for the held object and from the world for the
    others; its pose is set per query in the context, so one plant serves every world.
    """
    if not planning:
        plant.SetDefaultFloatingBaseBodyPose(
            rb, pose_to_rigid_transform(geometry.X_WO_start[name]))
        return
    parent = (plant.GetFrameByName(robot.tcp_frame, robot_instance) if held == name
              else plant.world_frame())
    frame = plant.AddFrame(FixedOffsetFrame(f"{name}_planning_pose", parent, RigidTransform()))
    plant.WeldFrames(frame, rb.body_frame(), RigidTransform())
    frames[name] = frame



def _base_pose(geometry: TaskGeometry) -> FloatArray:
    frames = {"world": np.array([0.0, 0, 0, 1, 0, 0, 0]), **geometry.X_WF}
    return pose_vector(geometry.task.scene.robot.base, frames)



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



def build_planning_plant(loaded: LoadedTask, geometry: TaskGeometry, *,
                         held: str | None = None) -> tuple[Diagram, PlantParts]:
    """A plant for IK and trajectory optimisation whose positions are the robot's joints only.

    Every object is welded to a frame of its own (``PlantParts.object_frames``); set their
    poses in a context with ``frame.SetPoseInParentFrame`` before a query: in the world for
    the objects, in the tool frame for ``held``, which is carried along. Only pairs that
    involve the robot or the held object are checked for collision: objects resting on the
    table touch it by design.

    Args:
        loaded: The task.
        geometry: Its resolved geometry.
        held: The object in the gripper, if any.
    """
    builder = DiagramBuilder()
    parts = populate_plant(builder, loaded, geometry, planning=True, held=held)
    moving = {"robot"} | ({held} if held is not None else set())
    still = GeometrySet([g for g, owner in parts.geometry_owner.items() if owner not in moving])
    robot = GeometrySet([g for g, owner in parts.geometry_owner.items() if owner == "robot"])
    manager = parts.scene_graph.collision_filter_manager()
    manager.Apply(CollisionFilterDeclaration().ExcludeWithin(still))
    if held is not None:
        carried = GeometrySet([g for g, o in parts.geometry_owner.items() if o == held])
        # The held object touches the jaws by design.
        manager.Apply(CollisionFilterDeclaration().ExcludeBetween(carried, robot))
    diagram = builder.Build()
    return diagram, parts
