"""The robot of a compiled scene: its description, checked against the model, and what
the model says about it (gains, reach, jaw geometry).

A robot description (:class:`~mosaic_spec.spec.robot_description.RobotDescription`)
names the model file and, in it, the base link, the joints and the tool frame;
:func:`mosaic_spec.scene._robot_plant.add_robot` parses the model, checks every
name and returns a :class:`RobotModel`, whose attributes are what the simulator,
the motion planner and the skills read: nothing there is specific to one robot.

The tool frame ``tcp_frame`` of every compiled robot follows one convention,
whatever the model's own frames: +z is the approach axis, +y the closing axis
(the first jaw on +y), the origin midway between the closed pads. When a
description's tcp is not already such a frame, a frame ``mosaic_tcp`` is added
to the model. Jaw joints are each jaw's distance from the centre: 0 closed,
``gripper_open_max_m`` fully open, so the pad gap is twice the joint position.

The shipped robots are description files under ``mosaic_spec/scene/models/``
(``ur10e_gripper``, ``panda``), registered by name with those of installed
packages (:func:`mosaic_spec.spec.robots.robot_files`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.spec.robot_description import GripperSpec, RobotDescription
from mosaic_spec.spec.robots import SHIPPED_ROBOTS_DIR, robot_files

__all__ = ["MODELS_DIR", "HandClearances", "JawGeometry", "Mimic", "RobotModel", "hand_clearances",
           "shipped_models"]

MODELS_DIR: Path = SHIPPED_ROBOTS_DIR
"""Absolute path of the directory holding the shipped descriptions and model files."""


@dataclass(frozen=True)
class JawGeometry:
    """The closed jaws' collision geometry, in the tool frame (metres).

    Attributes:
        tip_m: How far the fingertips reach beyond the tcp along the approach axis.
        length_m: Extent of the jaw geometry along the approach axis, tip to root.
        half_width_m: Half the extent across the jaws (the tool's x), e.g. a pusher's half
            width.
        half_thickness_m: Half the extent of both closed jaws along the closing axis.
    """

    tip_m: float
    length_m: float
    half_width_m: float
    half_thickness_m: float


@dataclass(frozen=True)
class HandClearances:
    """What the gripper needs around it, from the description or derived from the model.

    Attributes:
        approach_opening_m: Opening of each jaw while approaching a grasp, metres.
        release_opening_m: Opening of each jaw that lets go of a held object, metres.
        edge_clearance_m: How far beyond a table edge the tcp stays so that the jaws,
            pointing at the table, clear it, metres.
        corridor_m: Half-width of the free path the hand needs for a horizontal approach
            (the jaw axis vertical), metres.
        hand_radius_m: Radius about the tool axis the hand sweeps when the tool points
            down (a pusher's wrist), metres, including the planner's IK clearance.
    """

    approach_opening_m: float
    release_opening_m: float
    edge_clearance_m: float
    corridor_m: float
    hand_radius_m: float


# Margin added to measured hand extents: the motion planner keeps about 1 cm of clearance.
_IK_MARGIN_M = 0.01


def hand_clearances(gripper: GripperSpec, stroke_m: float, jaw: JawGeometry,
                    hand_radius_m: float, hand_half_x_m: float) -> HandClearances:
    """A description's clearances, each derived from the model when the description omits it:
    half the stroke to approach, 0.8 of it to release, the jaw tips plus 1 mm beyond an edge,
    and the hand's measured extent (about the tool axis, and across it) plus the planner's
    1 cm clearance."""
    return HandClearances(
        gripper.approach_opening_m or 0.5 * stroke_m,
        gripper.release_opening_m or stroke_m * 0.8,
        gripper.edge_clearance_m or jaw.tip_m + 0.001,
        gripper.corridor_m or hand_half_x_m + _IK_MARGIN_M,
        gripper.hand_radius_m or hand_radius_m + _IK_MARGIN_M)


@dataclass(frozen=True)
class Mimic:
    """A joint the model couples to another: ``q = multiplier * q_driver + offset``."""

    driver: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class RobotModel:
    """A robot as compiled: names checked against the model, gains and geometry resolved.

    Attributes:
        name: The description's name, as plan files carry it.
        file: The model file as given (before any mesh conversion).
        base_link: Root link, welded to the world.
        arm_joints: Arm joint names, base to wrist: the first entries of the command vector.
        gripper_joints: Jaw joint names, after the arm joints in the command vector.
        tcp_frame: Name of the tool frame (see the module docstring for its convention).
        gripper_open_max_m: Stroke of each jaw from closed, metres; the pad gap is twice it.
        arm_kp: Proportional gain per arm joint, N m/rad, for Drake's built-in PD.
        arm_kd: Derivative gain per arm joint, N m s/rad.
        gripper_kp: Proportional gain of each jaw, N/m.
        gripper_kd: Derivative gain of each jaw, N s/m.
        gripper_force_n: Effort limit of each jaw, N: the squeeze force of a closed grasp.
        home_q: Home arm configuration, rad, in ``arm_joints`` order.
        approach_axis_T: Approach direction in the tool frame (always +z, unit 3-vector).
        closing_axis_T: Closing direction in the tool frame (always +y, unit 3-vector).
        reach_m: The farthest the tcp gets from the first arm joint's axis origin, metres
            (sampled over the joint limits).
        jaw: The closed jaws' geometry in the tool frame.
        hand: Openings and clearances the gripper needs (see :class:`HandClearances`).
        mimic: Jaw joints the model couples to another jaw joint.
        description: The description the robot was compiled from.
    """

    name: str
    file: Path
    base_link: str
    arm_joints: tuple[str, ...]
    gripper_joints: tuple[str, ...]
    tcp_frame: str
    gripper_open_max_m: float
    arm_kp: tuple[float, ...]
    arm_kd: tuple[float, ...]
    gripper_kp: float
    gripper_kd: float
    gripper_force_n: float
    home_q: tuple[float, ...] = ()
    approach_axis_T: FloatArray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    closing_axis_T: FloatArray = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    reach_m: float = 0.0
    jaw: JawGeometry = JawGeometry(0.0, 0.0, 0.0, 0.0)
    hand: HandClearances = HandClearances(0.0, 0.0, 0.0, 0.0, 0.0)
    mimic: dict[str, Mimic] = field(default_factory=dict)
    description: RobotDescription | None = None

    @property
    def stroke_m(self) -> float:
        """Travel of each jaw from closed to fully open, metres."""
        return self.gripper_open_max_m

    @property
    def release_opening_m(self) -> float:
        """Opening of each jaw that lets go of a held object, metres."""
        return self.hand.release_opening_m

    @property
    def jaw_symmetry_rad(self) -> float:
        """Turn of the tool about its axis that leaves the closed jaws' outline unchanged:
        a quarter turn for a square jaw prism (half width and thickness within 1 mm), a
        half turn otherwise."""
        square = abs(self.jaw.half_width_m - self.jaw.half_thickness_m) < 1e-3
        return float(np.pi / 2 if square else np.pi)

    def coupled_positions(self, q_command: FloatArray) -> dict[str, float]:
        """Positions of the joints the model couples to a commanded jaw joint.

        A mimic joint the command leaves out (a Robotiq-style linkage) gets its position
        from ``q = multiplier * q_driver + offset``, and so does a mimic joint the command
        lists: a measured state keeps the Panda's two fingers a few micrometres apart, which
        Drake's coupler constraint forbids, so an IK that holds the jaws where the state has
        them would have no solution at all.

        Args:
            q_command: A command vector ``[arm..., gripper...]``.

        Returns:
            ``joint -> position`` for every mimic joint whose driver is commanded.
        """
        index = {name: i for i, name in enumerate(self.joint_names)}
        return {name: m.multiplier * float(q_command[index[m.driver]]) + m.offset
                for name, m in self.mimic.items() if m.driver in index}

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Every commanded joint: ``arm_joints`` then ``gripper_joints``."""
        return (*self.arm_joints, *self.gripper_joints)


def shipped_models() -> dict[str, Path]:
    """Every registered robot description, by name (the shipped ones and those of packages).

    Returns:
        A new dict mapping each name to its description file.
    """
    return {name: path for name, (path, _) in robot_files().items()}

