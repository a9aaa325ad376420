"""A robot description: which model file, and what mosaic-spec needs to know about it.

A description names the model file (URDF, SDF or MJCF) and, in it, the base
link, the arm and gripper joints and the tool frame, so that any arm and
gripper Drake loads can be planned for. It is written inline in a task
(``scene.robot.description``), in a file of its own (a path, or
``package://...``), or it is registered by name (``scene.robot.model``): the
shipped robots are such files under ``mosaic_spec/scene/models/``, and other
packages add theirs through the ``mosaic_spec.robots`` entry-point group.

Every name is checked against the parsed model when the scene is compiled,
with a did-you-mean over the names the model has. This module imports no
pydrake.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = [
    "AXES",
    "ArmGains",
    "Axis",
    "GripperSpec",
    "PackageSpec",
    "PythonPackage",
    "RobotDescription",
    "ToolFrame",
]


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


Vec3 = tuple[float, float, float]
PositiveFloat = Annotated[float, Field(gt=0)]

Axis = Literal["+x", "-x", "+y", "-y", "+z", "-z"]
"""A signed axis of a frame."""

AXES: dict[str, tuple[float, float, float]] = {
    "+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0),
    "+z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0),
}
"""Unit vector of each signed axis."""


class PythonPackage(_Spec):
    """A folder of an installed Python distribution (e.g. `example-robot-data` from PyPI)."""

    distribution: str
    """The distribution's name as pip knows it, e.g. `example-robot-data`."""
    path: str | None = None
    """The folder inside the distribution's install location, e.g.
    `cmeel.prefix/share/example-robot-data`. When omitted, the folder named like the package
    that holds most of the distribution's files."""


PackageSpec = str | PythonPackage
"""Where a package's files are: a folder relative to the file that names it (inside the
library root), or a folder of an installed Python distribution."""


class ToolFrame(_Spec):
    """The tool-centre point (tcp): a point and orientation fixed to a frame of the model."""

    frame: str
    """A frame (or link) of the model the tcp is fixed to, e.g. `panda_hand`."""
    xyz: Vec3 = (0.0, 0.0, 0.0)
    """Position of the tcp in that frame, metres: midway between the closed jaw pads."""
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)
    """Orientation of the tcp in that frame, degrees (extrinsic X-Y-Z)."""


class GripperSpec(_Spec):
    """A parallel gripper: jaw joints whose position is each jaw's distance from the centre."""

    joints: list[str] = Field(min_length=1)
    """Jaw joints, each commanded to the same opening. A joint that mimics another in the
    model (URDF `<mimic>`) is listed too: Drake couples it, and the command keeps both equal."""
    stroke_m: PositiveFloat | None = None
    """Travel of each jaw from closed (joint position 0) to fully open, metres. The upper
    position limit of the first jaw joint when omitted."""
    force_n: PositiveFloat = 50.0
    """Squeeze force of each jaw, N: the jaw actuators' effort limit, which bounds PD plus
    feed-forward. 50 N held the shipped 0.3 kg plate in the rim pinch (measured)."""
    kp: PositiveFloat | None = None
    """Proportional gain of each jaw, N/m. When omitted, `force_n / 0.005`: the jaw saturates
    at `force_n` with 5 mm of squeeze left, as measured for the shipped gripper."""
    kd: PositiveFloat | None = None
    """Derivative gain of each jaw, N s/m. When omitted, three times critical damping of the
    jaw's own mass, so a jaw closing on an object does not bounce."""
    approach_opening_m: PositiveFloat | None = None
    """Opening of each jaw while approaching a grasp, metres. Half the stroke when omitted."""
    release_opening_m: PositiveFloat | None = None
    """Opening of each jaw that lets go of a held object, metres. 0.8 of the stroke when
    omitted: wide enough to drop a pinched rim, short of the joint limit."""
    edge_clearance_m: PositiveFloat | None = None
    """How far beyond a table edge the tcp stays when the jaws point at the table, so that
    they clear it, metres. The closed jaw tips' reach beyond the tcp plus 1 mm when omitted."""
    corridor_m: PositiveFloat | None = None
    """Half-width of the free path the hand needs for a horizontal approach (jaw axis
    vertical), metres. The hand's half extent across the jaws plus 1 cm when omitted."""
    hand_radius_m: PositiveFloat | None = None
    """Radius about the tool axis the hand sweeps with the tool pointing down, metres, with
    the planner's clearance. The hand's measured radius plus 1 cm when omitted."""


class ArmGains(_Spec):
    """Joint PD gains of the arm, for Drake's built-in PD controllers.

    When omitted, each joint's gains come from the model: `kp = w^2 I` and `kd = 2 w I`
    (critical damping), where `I` is the joint's inertia at home (the diagonal of the mass
    matrix) plus a 1 kg payload 0.3 m beyond the axis, and `w = 2 pi natural_frequency_hz`.
    """

    kp: list[PositiveFloat] | None = None
    """Proportional gain per arm joint, N m/rad (N/m for a prismatic joint)."""
    kd: list[PositiveFloat] | None = None
    """Derivative gain per arm joint, N m s/rad."""
    natural_frequency_hz: PositiveFloat = 8.0
    """Closed-loop natural frequency of the derived gains, Hz."""


class RobotDescription(_Spec):
    """An arm with a parallel gripper, described for mosaic-spec."""

    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")
    """Name of the robot; plan files carry it."""
    description: str = ""
    """What the robot is, for people."""
    file: str
    """The model file (`.urdf`, `.sdf`, or MuJoCo `.xml`), relative to this description's
    file, or `package://NAME/...`. STL and DAE meshes in it are converted to OBJ once."""
    packages: dict[str, PackageSpec] = {}
    """Packages that `package://` names in this description and its model resolve to."""
    base_link: str
    """The model's root link; it is welded to the world at `scene.robot.base`."""
    arm_joints: list[str] = Field(min_length=1)
    """Arm joint names, base to wrist; the command vector starts with them in this order."""
    gripper: GripperSpec
    """The gripper's jaw joints, stroke and force."""
    tcp: ToolFrame
    """The tool-centre point."""
    approach_axis: Axis = "+z"
    """The axis of the tcp frame along which the gripper approaches what it grasps."""
    closing_axis: Axis = "+y"
    """The axis of the tcp frame along which the jaws close (the left jaw sits on +)."""
    home_deg: list[float]
    """Home arm configuration, degrees (metres for a prismatic joint), one per arm joint."""
    gains: ArmGains = ArmGains()
    """Arm PD gains; derived from the model when omitted."""
    ignore_collisions_within_joints: Annotated[int, Field(ge=1)] = 2
    """Collisions between two bodies of the robot at most this many joints apart (welds do
    not count) are ignored. Drake already ignores bodies joined by one joint; 2 also ignores
    a wrist link against the hand, whose convex hulls sit closer than the planner's
    clearance in most configurations (measured with the Panda: no collision-free IK at all)."""

    @model_validator(mode="after")
    def _consistent(self) -> RobotDescription:
        if self.approach_axis[1] == self.closing_axis[1]:
            raise ValueError(f"approach_axis {self.approach_axis} and closing_axis "
                             f"{self.closing_axis} must be different axes of the tcp frame")
        if len(self.home_deg) != len(self.arm_joints):
            raise ValueError(f"home_deg has {len(self.home_deg)} values for "
                             f"{len(self.arm_joints)} arm_joints; give one per arm joint")
        for key in ("kp", "kd"):
            given = getattr(self.gains, key)
            if given is not None and len(given) != len(self.arm_joints):
                raise ValueError(f"gains.{key} has {len(given)} values for "
                                 f"{len(self.arm_joints)} arm_joints")
        return self
