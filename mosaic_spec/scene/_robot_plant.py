"""Adding a described robot to a plant: parse, check every name, weld, actuate, tune.

:func:`add_robot` is what :func:`~mosaic_spec.scene._plant.populate_plant` calls.
The names a description gives are checked against the parsed model and every
mistake becomes one located issue with a did-you-mean (never a Drake
traceback). What the description leaves out comes from the model: the stroke
from the jaw joint's limit, the PD gains from the mass matrix at home, and the
reach and jaw geometry are measured in a plant of the robot alone
(:func:`robot_properties`, once per process and model).
"""

from __future__ import annotations

import difflib
import functools
import logging
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    JointActuatorIndex,
    ModelInstanceIndex,
    PdControllerGains,
)

from mosaic_spec.errors import Issue, Location, SceneError
from mosaic_spec.scene._robot_geometry import hand_extent, jaw_geometry, reach_of
from mosaic_spec.scene.meshes import model_with_drake_meshes
from mosaic_spec.scene.robots import HandClearances, JawGeometry, Mimic, RobotModel, hand_clearances
from mosaic_spec.spec._names import listing
from mosaic_spec.spec._packages import PackageMap, resolve_in_model
from mosaic_spec.spec.robot_description import AXES, RobotDescription
from mosaic_spec.spec.robots import LoadedRobot, load_robot_file, robot_file

__all__ = ["TCP_FRAME", "add_robot", "get_model", "quiet_drake", "robot_properties"]

TCP_FRAME = "mosaic_tcp"
"""Name of the tool frame added when a description's tcp is not already one (see robots)."""

# Derived gains add this payload to each joint's inertia: 1 kg, 0.3 m beyond the axis.
_PAYLOAD_KG, _PAYLOAD_LEVER_M = 1.0, 0.3
# A jaw saturates at its force limit with this much squeeze left (measured for the shipped
# gripper: kp = 1e4 N/m at 50 N held a 2 cm block with 8 pad contacts, steady to 0.01 mm).
_JAW_SQUEEZE_M = 0.005
# Three times critical damping of the jaw's own mass: the shipped jaw (0.08 kg, kp 1e4) was
# tuned to kd = 150, 2.7 times critical, and closed on the plate without bouncing.
_JAW_DAMPING_RATIO = 3.0


@dataclass(frozen=True)
class RobotProperties:
    """What the model says about a described robot, measured in a plant of it alone."""

    arm_kp: tuple[float, ...]
    arm_kd: tuple[float, ...]
    gripper_kp: float
    gripper_kd: float
    stroke_m: float
    reach_m: float
    jaw: JawGeometry
    mimic: dict[str, Mimic]
    hand: HandClearances


@contextmanager
def quiet_drake() -> Iterator[None]:
    """Drop Drake's "tag ... is currently unsupported and will be ignored" parser warnings:
    ROS-made URDFs carry <safety_controller>, <transmission> details and the like, which say
    nothing a mosaic-spec user can act on."""
    drake_log = logging.getLogger("drake")

    def keep(record: logging.LogRecord) -> bool:
        return "unsupported and will be ignored" not in record.getMessage()

    drake_log.addFilter(keep)
    try:
        yield
    finally:
        drake_log.removeFilter(keep)


@functools.lru_cache(maxsize=16)
def _drake_model(model_file: Path, mtime: float, packages: tuple[tuple[str, Path], ...],
                 location: Location | None, root: Path, allow_outside: bool) -> Path:
    """The robot's model file, or a copy whose meshes Drake reads. A mesh name stays in its
    package, or (relative) in the package that holds the model, else in ``root``."""
    package_map = PackageMap(dict(packages))
    holding = [f for _, f in packages if model_file.is_relative_to(f)]
    confining = max(holding, key=lambda f: len(f.parts)) if holding else root

    def resolve(raw: str) -> Path:
        return resolve_in_model(raw, model=model_file, packages=package_map, root=confining,
                                allow_outside=allow_outside, location=location)

    return model_with_drake_meshes(model_file, resolve, location=location)


def _parse(plant: MultibodyPlant, parser: Parser, robot: LoadedRobot) -> ModelInstanceIndex:
    packages = tuple(sorted(robot.packages.folders.items()))
    for name, folder in packages:
        if not parser.package_map().Contains(name):
            parser.package_map().Add(name, folder)
    model = _drake_model(robot.model_file, robot.model_file.stat().st_mtime, packages,
                         robot.model_location, robot.root, robot.allow_outside)
    try:
        with quiet_drake():
            instances = parser.AddModels(str(model))
    except (RuntimeError, ValueError) as exc:
        raise SceneError(f"{robot.model_file}: Drake cannot parse the robot model: {exc}",
                         code="robot_model_rejected", location=robot.model_location) from exc
    base = robot.description.base_link
    for instance in instances:
        if plant.HasBodyNamed(base, instance):
            return instance
    bodies = [plant.get_body(b).name() for i in instances for b in plant.GetBodyIndices(i)]
    raise SceneError(issues=[_unknown("base_link", base, "link", bodies, robot,
                                      ("base_link",))])


def _unknown(what: str, name: str, kind: str, valid: list[str], robot: LoadedRobot,
             key_path: tuple[str | int, ...]) -> Issue:
    close = difflib.get_close_matches(name, valid, n=1, cutoff=0.5)
    hint = f"did you mean '{close[0]}'? " if close else ""
    return Issue(f"unknown_{kind}",
                 f"robot description {what}: the model {robot.model_file.name} has no {kind} "
                 f"'{name}'; {hint}its {kind}s: {listing(valid)}",
                 robot.locate(key_path), ("scene", "robot", "description", *key_path))


def _check_names(plant: MultibodyPlant, instance: ModelInstanceIndex,
                 robot: LoadedRobot) -> list[Issue]:
    d = robot.description
    joints = [plant.get_joint(j).name() for j in plant.GetJointIndices(instance)]
    movable = [plant.get_joint(j).name() for j in plant.GetJointIndices(instance)
               if plant.get_joint(j).num_positions() == 1]
    # Drake names the frames it adds on either side of a joint "<joint>_parent"/"_child";
    # nobody means those, so the valid names listed are the links and the model's own frames.
    joint_frames = {int(f.index()) for j in plant.GetJointIndices(instance)
                    for f in (plant.get_joint(j).frame_on_parent(),
                              plant.get_joint(j).frame_on_child())
                    if not f.is_body_frame()}
    all_frames = [plant.get_frame(f) for f in plant.GetFrameIndices(instance)]
    frames = [f.name() for f in all_frames if int(f.index()) not in joint_frames]
    issues = []
    for group, names in (("arm_joints", d.arm_joints), ("gripper.joints", d.gripper.joints)):
        path = tuple(group.split("."))
        for i, name in enumerate(names):
            if name not in joints:
                issues.append(_unknown(f"{group}[{i}]", name, "joint", movable, robot,
                                       (*path, i)))
            elif name not in movable:
                issues.append(Issue("unsupported_joint",
                                    f"robot description {group}[{i}]: joint '{name}' of "
                                    f"{robot.model_file.name} has no single degree of freedom "
                                    f"(a weld or a ball joint); movable joints: "
                                    f"{listing(movable)}", robot.locate((*path, i)),
                                    ("scene", "robot", "description", *path, i)))
    if d.tcp.frame not in {f.name() for f in all_frames}:
        issues.append(_unknown("tcp.frame", d.tcp.frame, "frame", frames, robot,
                               ("tcp", "frame")))
    return issues


def _tool_frame(plant: MultibodyPlant, instance: ModelInstanceIndex,
                description: RobotDescription) -> str:
    """The tcp frame in the convention of :mod:`mosaic_spec.scene.robots`, added if needed."""
    tcp = description.tcp
    z, y = np.array(AXES[description.approach_axis]), np.array(AXES[description.closing_axis])
    R_TcT = RotationMatrix(np.column_stack([np.cross(y, z), y, z]))
    R_FTc = RollPitchYaw(np.radians(tcp.rpy_deg)).ToRotationMatrix()
    X_FT = RigidTransform(R_FTc @ R_TcT, np.asarray(tcp.xyz, dtype=float))
    if X_FT.IsExactlyIdentity():
        return tcp.frame
    parent = plant.GetFrameByName(tcp.frame, instance)
    plant.AddFrame(FixedOffsetFrame(TCP_FRAME, parent, X_FT, instance))
    return TCP_FRAME


def _weld_base(plant: MultibodyPlant, instance: ModelInstanceIndex, base_link: str,
               X_WBase: RigidTransform) -> None:
    base = plant.GetBodyByName(base_link, instance)
    for index in plant.GetJointIndices(instance):
        joint = plant.get_joint(index)
        # A ROS URDF often welds its base to a link named "world" (example-robot-data's UR10:
        # world_joint), which Drake takes to be its world: replace that weld by ours.
        if joint.child_body().index() == base.index() and \
                joint.parent_body().index() == plant.world_body().index():
            plant.RemoveJoint(joint)
    plant.WeldFrames(plant.world_frame(), base.body_frame(), X_WBase)


def _urdf_mimics(model_file: Path) -> dict[str, Mimic]:
    """The <mimic> elements of a URDF (Drake couples those joints on a SAP plant)."""
    if model_file.suffix.lower() != ".urdf":
        return {}
    try:
        root = ET.parse(model_file).getroot()
    except ET.ParseError:
        return {}
    found = {}
    for joint in root.iter("joint"):
        mimic = joint.find("mimic")
        if mimic is not None and joint.get("name") and mimic.get("joint"):
            found[str(joint.get("name"))] = Mimic(str(mimic.get("joint")),
                                                  float(mimic.get("multiplier", 1.0)),
                                                  float(mimic.get("offset", 0.0)))
    return found


def _actuate(plant: MultibodyPlant, instance: ModelInstanceIndex, description: RobotDescription,
             gains: dict[str, tuple[float, float]], force_n: float) -> None:
    """An actuator with PD gains on every commanded joint; jaws limited to the grip force.

    A URDF without <transmission> elements (example-robot-data's Panda) gives Drake no
    actuators at all, so the missing ones are added. Gains must be set before Finalize on a
    discrete plant, and GetJointActuatorIndices(instance) is empty until then, so every
    actuator is visited.
    """
    actuated = {}
    for i in range(plant.num_actuators()):
        actuator = plant.get_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() == instance:
            actuated[actuator.joint().name()] = actuator
    for name in (*description.arm_joints, *description.gripper.joints):
        if name not in actuated:
            joint = plant.GetJointByName(name, instance)
            actuated[name] = plant.AddJointActuator(f"{name}_actuator", joint)
    for name in description.gripper.joints:
        actuated[name].set_effort_limit(force_n)
    for name, actuator in actuated.items():
        if name in gains:
            kp, kd = gains[name]
            actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))


def add_robot(plant: MultibodyPlant, parser: Parser, robot: LoadedRobot,
              X_WBase: RigidTransform) -> tuple[RobotModel, ModelInstanceIndex]:
    """Parse the described robot into ``plant``, check its names, weld it, and actuate it.

    Raises:
        SceneError: ``robot_model_rejected`` when Drake cannot parse the model; otherwise
            one located issue per name the model lacks (``unknown_joint``, ``unknown_frame``,
            ``unknown_link``), each with a did-you-mean and the model's names.
    """
    instance = _parse(plant, parser, robot)
    issues = _check_names(plant, instance, robot)
    if issues:
        raise SceneError(issues=issues)
    d = robot.description
    props = robot_properties(robot)
    tcp_frame = _tool_frame(plant, instance, d)
    _weld_base(plant, instance, d.base_link, X_WBase)
    gains = dict(zip(d.arm_joints, zip(props.arm_kp, props.arm_kd, strict=True), strict=True))
    gains.update({name: (props.gripper_kp, props.gripper_kd) for name in d.gripper.joints})
    _actuate(plant, instance, d, gains, d.gripper.force_n)
    model = RobotModel(
        name=d.name, file=robot.model_file, base_link=d.base_link,
        arm_joints=tuple(d.arm_joints), gripper_joints=tuple(d.gripper.joints),
        tcp_frame=tcp_frame, gripper_open_max_m=props.stroke_m,
        arm_kp=props.arm_kp, arm_kd=props.arm_kd, gripper_kp=props.gripper_kp,
        gripper_kd=props.gripper_kd, gripper_force_n=d.gripper.force_n,
        home_q=tuple(_home_q(plant, instance, d)), reach_m=props.reach_m,
        jaw=props.jaw, hand=props.hand,
        mimic=props.mimic, description=d)
    return model, instance


def _home_q(plant: MultibodyPlant, instance: ModelInstanceIndex,
            d: RobotDescription) -> list[float]:
    """Home in SI: degrees become radians for revolute joints, prismatic ones stay metres."""
    out = []
    for name, value in zip(d.arm_joints, d.home_deg, strict=True):
        revolute = plant.GetJointByName(name, instance).type_name() != "prismatic"
        out.append(math.radians(value) if revolute else value)
    return out


# Measured properties by (model file, description, packages): a planning plant is rebuilt
# for every new set of object poses, and measuring takes a robot-only plant of its own.
_PROPERTIES: dict[object, RobotProperties] = {}


def robot_properties(robot: LoadedRobot) -> RobotProperties:
    """Gains, stroke, reach, jaw geometry and mimic joints of a described robot (cached)."""
    key = (robot.model_file, robot.description.model_dump_json(),
           tuple(sorted(robot.packages.folders.items())))
    if key not in _PROPERTIES:
        _PROPERTIES[key] = _measure(robot)
    return _PROPERTIES[key]


def _measure(robot: LoadedRobot) -> RobotProperties:
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.framework import DiagramBuilder

    d = robot.description
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=2e-3, discrete_contact_approximation="lagged"), builder)
    parser = Parser(plant)
    instance = _parse(plant, parser, robot)
    issues = _check_names(plant, instance, robot)
    if issues:
        raise SceneError(issues=issues)
    tcp_frame = _tool_frame(plant, instance, d)
    _weld_base(plant, instance, d.base_link, RigidTransform())
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    first_jaw = plant.GetJointByName(d.gripper.joints[0], instance)
    stroke = d.gripper.stroke_m or float(first_jaw.position_upper_limits()[0])
    if not math.isfinite(stroke) or stroke <= 0:
        raise SceneError(f"robot description gripper: jaw joint '{first_jaw.name()}' has no "
                         "finite upper limit in the model; give gripper.stroke_m",
                         code="invalid_value", location=robot.locate(("gripper",)))
    arm = [plant.GetJointByName(n, instance) for n in d.arm_joints]
    q = plant.GetPositions(plant_context)
    for joint, value in zip(arm, _home_q(plant, instance, d), strict=True):
        q[joint.position_start()] = value
    plant.SetPositions(plant_context, q)
    kp, kd = _arm_gains(plant, plant_context, arm, d)
    jaw_mass = first_jaw.child_body().default_mass()
    g_kp = d.gripper.kp or d.gripper.force_n / _JAW_SQUEEZE_M
    g_kd = d.gripper.kd or _JAW_DAMPING_RATIO * 2.0 * math.sqrt(g_kp * max(jaw_mass, 1e-3))
    mimic = {name: m for name, m in _urdf_mimics(robot.model_file).items()
             if name in d.gripper.joints or m.driver in d.gripper.joints}
    for name, m in mimic.items():
        if name in d.gripper.joints and (m.multiplier != 1.0 or m.offset != 0.0):
            raise SceneError(f"robot description gripper.joints: '{name}' mimics '{m.driver}' "
                             f"with multiplier {m.multiplier:g} and offset {m.offset:g}; "
                             "listed jaw joints are commanded to the same opening, so only "
                             "multiplier 1 and offset 0 fit", code="unsupported_joint",
                             location=robot.locate(("gripper", "joints")))
    reach = reach_of(plant, plant_context, arm, tcp_frame, instance)
    jaw = jaw_geometry(plant, scene_graph, plant_context, instance, tcp_frame,
                       d.gripper.joints)
    radius, half_x = hand_extent(plant, scene_graph, plant_context, instance, tcp_frame,
                                 d.gripper.joints)
    return RobotProperties(kp, kd, g_kp, g_kd, stroke, reach, jaw, mimic,
                           hand_clearances(d.gripper, stroke, jaw, radius, half_x))


def _arm_gains(plant: MultibodyPlant, context: object, arm: list, d: RobotDescription
               ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Given gains, or ``kp = w^2 I`` and ``kd = 2 w I`` from the mass matrix at home.

    ``I`` is the joint's diagonal entry of the mass matrix (what the joint accelerates when
    the others hold) plus a payload, so a light wrist still holds a grasped object.
    """
    if d.gains.kp is not None and d.gains.kd is not None:
        return tuple(d.gains.kp), tuple(d.gains.kd)
    M = plant.CalcMassMatrix(context)
    w = 2.0 * math.pi * d.gains.natural_frequency_hz
    kp, kd = [], []
    for joint in arm:
        v = joint.velocity_start()
        payload = _PAYLOAD_KG * (1.0 if joint.type_name() == "prismatic"
                                 else _PAYLOAD_LEVER_M ** 2)
        inertia = float(M[v, v]) + payload
        kp.append(w * w * inertia)
        kd.append(2.0 * w * inertia)
    return (tuple(d.gains.kp) if d.gains.kp is not None else tuple(kp),
            tuple(d.gains.kd) if d.gains.kd is not None else tuple(kd))


def get_model(name: str) -> RobotModel:
    """A registered robot, compiled alone (base at the world origin): for inspection and tests.

    Args:
        name: A registered name, e.g. ``"panda"``
            (:func:`~mosaic_spec.scene.robots.shipped_models` lists them).

    Raises:
        SpecError: ``unknown_robot_model`` (with a did-you-mean), or the description's own
            problems, each located in its file.
        SceneError: The model does not parse or lacks a name the description gives.
    """
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.framework import DiagramBuilder

    path = robot_file(name, key_path=())
    robot = load_robot_file(path)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=2e-3), builder)
    model, _ = add_robot(plant, Parser(plant), robot, RigidTransform())
    return model
