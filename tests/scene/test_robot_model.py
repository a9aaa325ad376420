"""The shipped UR10e + parallel-jaw gripper model and its description (``ur10e_gripper``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from pydrake.geometry import GeometryId, Role, SceneGraph, SceneGraphConfig, Sphere
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import JointActuatorIndex, ModelInstanceIndex, PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.errors import SpecError
from mosaic_spec.scene import get_model
from mosaic_spec.scene.robots import RobotModel, shipped_models

# Published UR10e standard-DH parameters (m, rad).
DH_D = (0.1807, 0.0, 0.0, 0.17415, 0.11985, 0.11655)
DH_A = (0.0, -0.6127, -0.57155, 0.0, 0.0, 0.0)
DH_ALPHA = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)

# Published UR10e limits: (lower, upper) rad, velocity rad/s, effort N m.
TWO_PI = 2 * math.pi
PUBLISHED_LIMITS = {
    "shoulder_pan_joint": (TWO_PI, 2.0944, 330.0),
    "shoulder_lift_joint": (TWO_PI, 2.0944, 330.0),
    "elbow_joint": (math.pi, 3.1416, 150.0),
    "wrist_1_joint": (TWO_PI, 3.1416, 56.0),
    "wrist_2_joint": (TWO_PI, 3.1416, 56.0),
    "wrist_3_joint": (TWO_PI, 3.1416, 56.0),
}
TIME_STEP = 2e-3
# Names and sizes of this model's URDF that the description does not carry.
FLANGE_FRAME = "flange"
TCP_OFFSET_M = 0.111


def is_pad_geometry(geometry_name: str) -> bool:
    """Whether a (possibly scoped) collision geometry name is one of the jaw pads."""
    return geometry_name.rsplit("::", 1)[-1].startswith("jaw_pad")


def dh_flange_pose(q: np.ndarray) -> np.ndarray:
    """Standard-DH forward kinematics: 4x4 pose of DH frame 6 in DH frame 0."""
    X = np.eye(4)
    for theta, d, a, alpha in zip(q, DH_D, DH_A, DH_ALPHA, strict=True):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        X = X @ np.array(
            [
                [ct, -st * ca, st * sa, a * ct],
                [st, ct * ca, -ct * sa, a * st],
                [0.0, sa, ca, d],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return X


@dataclass
class Built:
    """A robot-only diagram with the base welded at the world origin."""

    robot: RobotModel
    diagram: Diagram
    plant: MultibodyPlant
    scene_graph: SceneGraph
    instance: ModelInstanceIndex
    context: Context

    @property
    def plant_context(self) -> Context:
        return self.plant.GetMyMutableContextFromRoot(self.context)

    def q_full(self, q_arm: np.ndarray, jaw: float) -> np.ndarray:
        return np.r_[q_arm, [jaw] * len(self.robot.gripper_joints)]


def build(robot: RobotModel, *, with_pd: bool, command: PiecewisePolynomial | None = None,
          feedforward: PiecewisePolynomial | None = None) -> Built:
    """Parse the model into a discrete plant with its base welded at the world origin.

    Args:
        robot: The model to load.
        with_pd: Give every actuator the model's PD gains.
        command: Desired positions of all 8 joints; drives the desired-state port.
        feedforward: Actuation in actuator order, N m or N; drives the actuation port.
    """
    builder = DiagramBuilder()
    scene_graph_config = SceneGraphConfig()
    # Drake's default dissipation lets resting objects sink at a 2e-3 s step (measured).
    scene_graph_config.default_proximity_properties.hunt_crossley_dissipation = 5.0
    plant, scene_graph = AddMultibodyPlant(
        plant_config=MultibodyPlantConfig(time_step=TIME_STEP),
        scene_graph_config=scene_graph_config,
        builder=builder,
    )
    (instance,) = Parser(plant).AddModels(robot.file)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(robot.base_link, instance))
    if with_pd:
        gains = dict(zip(robot.arm_joints, zip(robot.arm_kp, robot.arm_kd, strict=True),
                         strict=True))
        for jaw in robot.gripper_joints:
            gains[jaw] = (robot.gripper_kp, robot.gripper_kd)
        # GetJointActuatorIndices(instance) is empty before Finalize (Drake 1.51.1), so
        # walk all actuator indices instead.
        for i in range(plant.num_actuators()):
            actuator = plant.get_joint_actuator(JointActuatorIndex(i))
            kp, kd = gains[actuator.joint().name()]
            actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))
    plant.Finalize()
    if with_pd:
        assert all(plant.get_joint_actuator(i).has_controller()
                   for i in plant.GetJointActuatorIndices(instance))
    if command is not None:
        desired = builder.AddSystem(TrajectorySource(command, output_derivative_order=1))
        builder.Connect(desired.get_output_port(), plant.get_desired_state_input_port(instance))
    if feedforward is not None:
        actuation = builder.AddSystem(TrajectorySource(feedforward))
        builder.Connect(actuation.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    return Built(robot, diagram, plant, scene_graph, instance, diagram.CreateDefaultContext())


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return get_model("ur10e_gripper")


@pytest.fixture(scope="module")
def built(robot: RobotModel) -> Built:
    return build(robot, with_pd=False)


def body_name_of(built: Built, geometry_id: GeometryId) -> str:
    inspector = built.scene_graph.model_inspector()
    return built.plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id)).name()


# --- metadata ------------------------------------------------------------------------------


def test_registry_holds_the_shipped_model(robot: RobotModel) -> None:
    assert {"ur10e_gripper", "panda"} <= set(shipped_models())
    assert shipped_models()["ur10e_gripper"].name == "ur10e_gripper.robot.yaml"
    assert robot.file.is_absolute() and robot.file.is_file()
    assert len(robot.arm_kp) == len(robot.arm_kd) == len(robot.arm_joints) == 6
    assert len(robot.home_q) == 6


def test_unknown_model_lists_valid_names() -> None:
    with pytest.raises(SpecError, match=r"unknown robot model 'ur10e_grippr'; did you mean "
                                        r"'ur10e_gripper'\? registered robots: .*panda"):
        get_model("ur10e_grippr")


# --- (a) kinematics ------------------------------------------------------------------------


def test_flange_matches_standard_dh(built: Built, robot: RobotModel) -> None:
    rng = np.random.default_rng(20240611)
    flange = built.plant.GetFrameByName(FLANGE_FRAME, built.instance)
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, 6)
        built.plant.SetPositions(built.plant_context, built.q_full(q, 0.02))
        X_WF = flange.CalcPoseInWorld(built.plant_context).GetAsMatrix4()
        X_dh = dh_flange_pose(q)
        np.testing.assert_allclose(X_WF[:3, 3], X_dh[:3, 3], rtol=0, atol=1e-6)
        np.testing.assert_allclose(X_WF[:3, :3], X_dh[:3, :3], rtol=0, atol=1e-9)


def test_tcp_sits_on_the_flange_axis_between_the_pads(built: Built, robot: RobotModel) -> None:
    plant, context = built.plant, built.plant_context
    plant.SetPositions(context, built.q_full(np.array(robot.home_q), 0.03))
    flange = plant.GetFrameByName(FLANGE_FRAME, built.instance)
    tcp = plant.GetFrameByName(robot.tcp_frame, built.instance)
    X_FT = tcp.CalcPose(context, flange)
    np.testing.assert_allclose(X_FT.translation(), [0, 0, TCP_OFFSET_M], atol=1e-12)
    np.testing.assert_allclose(X_FT.rotation().matrix(), np.eye(3), atol=1e-12)

    inspector = built.scene_graph.model_inspector()
    pads = [g for g in inspector.GetAllGeometryIds(Role.kProximity)
            if is_pad_geometry(inspector.GetName(g))]
    by_jaw: dict[str, list[np.ndarray]] = {}
    for g in pads:
        body = plant.GetBodyFromFrameId(inspector.GetFrameId(g))
        X_TB = body.body_frame().CalcPose(context, tcp)
        p_TP = X_TB @ inspector.GetPoseInFrame(g).translation()
        by_jaw.setdefault(body.name(), []).append(p_TP)
    assert sorted(by_jaw) == ["left_jaw", "right_jaw"]
    centres = np.array([p for ps in by_jaw.values() for p in ps])
    # The tcp is the centroid of the pad centres.
    np.testing.assert_allclose(centres.mean(axis=0), 0.0, atol=1e-9)
    # Opened 3 cm each: the pads' inner surfaces are 3 cm either side of the tcp along y,
    # the left jaw on +y.
    pad_shape = inspector.GetShape(pads[0])
    assert isinstance(pad_shape, Sphere)
    r = pad_shape.radius()
    np.testing.assert_allclose([p[1] - r for p in by_jaw["left_jaw"]], 0.03, atol=1e-9)
    np.testing.assert_allclose([p[1] + r for p in by_jaw["right_jaw"]], -0.03, atol=1e-9)


def test_jaw_pads_are_small_spheres(built: Built, robot: RobotModel) -> None:
    inspector = built.scene_graph.model_inspector()
    pads = [g for g in inspector.GetAllGeometryIds(Role.kProximity)
            if is_pad_geometry(inspector.GetName(g))]
    assert len(pads) == 8
    for g in pads:
        shape = inspector.GetShape(g)
        assert isinstance(shape, Sphere)
        assert 0.004 <= shape.radius() <= 0.005
    assert {body_name_of(built, g) for g in pads} == {"left_jaw", "right_jaw"}


# --- (b) parse, actuators, limits ----------------------------------------------------------


def test_model_has_one_actuator_per_joint(built: Built, robot: RobotModel) -> None:
    plant = built.plant
    assert plant.num_actuators() == 8
    actuated = [plant.get_joint_actuator(JointActuatorIndex(i)).joint().name()
                for i in range(plant.num_actuators())]
    assert actuated == [*robot.arm_joints, *robot.gripper_joints]
    assert plant.num_positions() == 8


@pytest.mark.parametrize("joint_name", list(PUBLISHED_LIMITS))
def test_arm_joint_limits_are_published(built: Built, joint_name: str) -> None:
    bound, velocity, effort = PUBLISHED_LIMITS[joint_name]
    joint = built.plant.GetJointByName(joint_name, built.instance)
    np.testing.assert_allclose(joint.position_lower_limits(), [-bound], rtol=1e-12)
    np.testing.assert_allclose(joint.position_upper_limits(), [bound], rtol=1e-12)
    np.testing.assert_allclose(joint.velocity_upper_limits(), [velocity], rtol=1e-12)
    actuator = built.plant.GetJointActuatorByName(joint_name.removesuffix("_joint") + "_motor",
                                                  built.instance)
    assert actuator.effort_limit() == effort


def test_jaw_limits_match_metadata(built: Built, robot: RobotModel) -> None:
    for name in robot.gripper_joints:
        joint = built.plant.GetJointByName(name, built.instance)
        np.testing.assert_allclose(joint.position_lower_limits(), [0.0])
        np.testing.assert_allclose(joint.position_upper_limits(), [robot.gripper_open_max_m])
        (index,) = [i for i in built.plant.GetJointActuatorIndices(built.instance)
                    if built.plant.get_joint_actuator(i).joint().name() == name]
        assert built.plant.get_joint_actuator(index).effort_limit() == robot.gripper_force_n


def test_arm_mass_is_that_of_a_ur10e(built: Built, robot: RobotModel) -> None:
    plant = built.plant
    gripper = {"gripper_palm", "left_jaw", "right_jaw"}
    arm = sum(plant.get_body(b).default_mass() for b in plant.GetBodyIndices(built.instance)
              if plant.get_body(b).name() not in gripper)
    assert arm == pytest.approx(33.5, abs=0.5)


# --- (c) collision geometry and filters ----------------------------------------------------


def candidate_body_pairs(built: Built) -> set[frozenset[str]]:
    inspector = built.scene_graph.model_inspector()
    return {frozenset((body_name_of(built, a), body_name_of(built, b)))
            for a, b in inspector.GetCollisionCandidates()}


@pytest.mark.parametrize("pair", [
    ("upper_arm_link", "wrist_1_link"),
    ("upper_arm_link", "wrist_2_link"),
    ("forearm_link", "gripper_palm"),
    ("forearm_link", "left_jaw"),
    ("shoulder_link", "wrist_2_link"),
    ("ur_base_link", "upper_arm_link"),
])
def test_non_adjacent_links_can_collide(built: Built, pair: tuple[str, str]) -> None:
    assert frozenset(pair) in candidate_body_pairs(built)


@pytest.mark.parametrize("pair", [
    ("ur_base_link", "shoulder_link"),
    ("shoulder_link", "upper_arm_link"),
    ("upper_arm_link", "forearm_link"),
    ("forearm_link", "wrist_1_link"),
    ("wrist_1_link", "wrist_2_link"),
    ("wrist_2_link", "wrist_3_link"),
    ("wrist_3_link", "gripper_palm"),
    ("gripper_palm", "left_jaw"),
    ("left_jaw", "right_jaw"),
])
def test_adjacent_and_gripper_links_are_filtered(built: Built, pair: tuple[str, str]) -> None:
    assert frozenset(pair) not in candidate_body_pairs(built)


def test_home_pose_with_open_gripper_is_collision_free(built: Built, robot: RobotModel) -> None:
    built.plant.SetPositions(built.plant_context,
                             built.q_full(np.array(robot.home_q), robot.gripper_open_max_m))
    query = built.scene_graph.get_query_output_port().Eval(
        built.scene_graph.GetMyContextFromRoot(built.context))
    pairs = query.ComputeSignedDistancePairwiseClosestPoints(max_distance=0.01)
    inspector = query.inspector()
    too_close = [(inspector.GetName(p.id_A), inspector.GetName(p.id_B), p.distance)
                 for p in pairs if p.distance <= 0.0]
    assert not too_close
    assert not query.ComputePointPairPenetration()


# --- (d) PD control ------------------------------------------------------------------------


def worst_tracking_error(robot: RobotModel, knots_t: list[float], knots_q: np.ndarray,
                         sample_dt: float = 0.01) -> float:
    """Simulate the built-in PD with gravity feed-forward along a cubic through the knots.

    Args:
        robot: The model, with its tuned gains.
        knots_t: Knot times, s.
        knots_q: Joint positions at the knots, rad and m, shape (8, len(knots_t)).
        sample_dt: How often the tcp error and the feed-forward are sampled, s.

    Returns:
        The largest distance between the simulated tcp and the tcp at the command, m.
    """
    command = PiecewisePolynomial.CubicShapePreserving(knots_t, knots_q,
                                                       zero_end_point_derivatives=True)
    times = np.arange(knots_t[0], knots_t[-1] + 1e-9, sample_dt)
    kinematic = build(robot, with_pd=False)
    scratch = kinematic.plant.CreateDefaultContext()
    B = kinematic.plant.MakeActuationMatrix()

    def gravity_feedforward(q: np.ndarray) -> np.ndarray:
        # -B^T g(q_d): without it the tip sags 7 mm (measured).
        kinematic.plant.SetPositions(scratch, q)
        return -B.T @ kinematic.plant.CalcGravityGeneralizedForces(scratch)

    feedforward = PiecewisePolynomial.FirstOrderHold(
        times, np.column_stack([gravity_feedforward(command.value(t).ravel()) for t in times]))
    sim = build(robot, with_pd=True, command=command, feedforward=feedforward)
    simulator = Simulator(sim.diagram, sim.context)
    sim.plant.SetPositions(sim.plant_context, knots_q[:, 0])
    simulator.Initialize()
    tcp = sim.plant.GetFrameByName(robot.tcp_frame, sim.instance)
    worst = 0.0
    for t in times:
        simulator.AdvanceTo(t)
        kinematic.plant.SetPositions(scratch, command.value(t).ravel())
        error = (tcp.CalcPoseInWorld(sim.plant_context).translation()
                 - kinematic.plant.GetFrameByName(robot.tcp_frame).CalcPoseInWorld(scratch)
                 .translation())
        worst = max(worst, float(np.linalg.norm(error)))
    return worst


@pytest.mark.slow
def test_pd_holds_home_pose(robot: RobotModel) -> None:
    home = np.r_[robot.home_q, [robot.gripper_open_max_m] * 2]
    assert worst_tracking_error(robot, [0.0, 1.0], np.column_stack([home, home])) < 2e-3


@pytest.mark.slow
def test_pd_tracks_a_two_second_move(robot: RobotModel) -> None:
    home = np.r_[robot.home_q, [robot.gripper_open_max_m] * 2]
    target = np.r_[np.deg2rad([45.0, -60.0, 70.0, -100.0, -90.0, 30.0]),
                   [robot.gripper_open_max_m] * 2]
    worst = worst_tracking_error(robot, [0.0, 2.0, 2.5], np.column_stack([home, target, target]))
    # Measured 1.2 mm with the shipped gains; halving them gave up to 6.6 mm on other moves.
    assert worst < 5e-3


@pytest.mark.slow
def test_pd_pulls_the_arm_back_to_home(robot: RobotModel) -> None:
    # Starting exactly at home with gravity cancelled passes even without PD, so also start
    # 1 degree off in every arm joint and check the PD brings the tcp back without ringing.
    home = np.r_[robot.home_q, [robot.gripper_open_max_m] * 2]
    command = PiecewisePolynomial.ZeroOrderHold([0.0, 1.0], np.column_stack([home, home]))
    kinematic = build(robot, with_pd=False)
    scratch = kinematic.plant.CreateDefaultContext()
    kinematic.plant.SetPositions(scratch, home)
    u_ff = -kinematic.plant.MakeActuationMatrix().T @ (
        kinematic.plant.CalcGravityGeneralizedForces(scratch))
    feedforward = PiecewisePolynomial.ZeroOrderHold([0.0, 1.0], np.column_stack([u_ff, u_ff]))
    sim = build(robot, with_pd=True, command=command, feedforward=feedforward)
    tcp = sim.plant.GetFrameByName(robot.tcp_frame, sim.instance)
    p_WT_home = kinematic.plant.GetFrameByName(robot.tcp_frame).CalcPoseInWorld(scratch)
    simulator = Simulator(sim.diagram, sim.context)
    sim.plant.SetPositions(sim.plant_context, home + np.r_[np.deg2rad([1.0] * 6), 0.0, 0.0])
    simulator.Initialize()
    errors = []
    for t in np.arange(0.0, 1.0 + 1e-9, 0.01):
        simulator.AdvanceTo(t)
        offset = tcp.CalcPoseInWorld(sim.plant_context).translation() - p_WT_home.translation()
        errors.append(float(np.linalg.norm(offset)))
    assert errors[0] > 5e-3
    assert errors[-1] < 0.5e-3
    # Overdamped: once inside 2 mm it stays inside.
    first_inside = next(i for i, e in enumerate(errors) if e < 2e-3)
    assert max(errors[first_inside:]) < 2e-3
