"""Metadata of the robot models shipped inside the package.

Drake's ``package://drake_models/...`` cannot be downloaded on the target
machines, so the arm and gripper ship as URDF files under
``mosaic_spec/scene/models/``. This module names each model's frames, joints
and tuned PD gains, so the scene compiler, the simulator and the motion code
agree on them. It does not import pydrake.

Frame conventions of ``ur10e_gripper`` (all right-handed, SI units):

* ``ur_base_link``: standard-DH frame 0 of the UR10e, z up along
  ``shoulder_pan_joint``; the mounting face is at z = 0. At q = 0 the arm
  stretches along the base's -x (a2 and a3 are negative).
* ``flange``: DH frame 6, z out of the tool flange. The URDF reproduces the
  standard-DH forward kinematics exactly (tested to 1e-6 m).
* ``tcp``: the flange translated by ``tcp_offset_m`` along its +z, with the same
  orientation. +z is the approach direction, +y the jaw closing axis: the left
  jaw sits on +y and opens towards +y, the right jaw mirrors it. The tcp sits
  midway between the jaw pads, on the closing axis.
* Jaw joints: ``q = 0`` is closed (the pads of both jaws touch the tcp's x-z
  plane), ``q = gripper_open_max_m`` fully open; each jaw moves by ``q`` from the
  centre, so the gap between the pads is ``2 q``.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path

from mosaic_spec.errors import PluginError

__all__ = ["MODELS_DIR", "RobotModel", "get_model", "shipped_models"]

MODELS_DIR: Path = Path(__file__).resolve().parent / "models"
"""Absolute path of the directory holding the shipped model files."""


@dataclass(frozen=True)
class RobotModel:
    """One shipped robot: its file, frame and joint names, and controller gains.

    Attributes:
        name: Registry key, as a task's ``robot.model`` spells it.
        file: Absolute path of the model file inside the installed package.
        base_link: Root link; the scene compiler welds it to the world.
        arm_joints: Arm joint names, base to wrist, in actuator order.
        gripper_joints: Jaw joint names, after the arm joints in actuator order.
        tcp_frame: Name of the tool-centre-point frame (see the module docstring).
        gripper_open_max_m: Upper limit of each jaw joint, m; the pad gap is twice it.
        arm_kp: Proportional gain per arm joint, N m/rad, for Drake's built-in PD.
        arm_kd: Derivative gain per arm joint, N m s/rad.
        gripper_kp: Proportional gain of each jaw, N/m.
        gripper_kd: Derivative gain of each jaw, N s/m.
        gripper_force_n: Effort limit of each jaw, N; it bounds PD plus feed-forward,
            so it is the squeeze force of a closed grasp.
        pad_geometry_prefix: Prefix of the jaw-pad collision geometry names. Drake
            scopes geometry names as ``<model instance>::<name>``; the prefix applies
            to the part after the last ``::`` (see :meth:`is_pad_geometry`).
        flange_frame: Name of the flange frame (DH frame 6), between wrist and gripper.
        tcp_offset_m: Distance of the tcp from the flange along the flange's +z, m.
        home_q: Home arm configuration, rad, in ``arm_joints`` order.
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
    pad_geometry_prefix: str
    flange_frame: str = "flange"
    tcp_offset_m: float = 0.0
    home_q: tuple[float, ...] = ()

    def is_pad_geometry(self, geometry_name: str) -> bool:
        """Whether a (possibly scoped) collision geometry name is one of the jaw pads.

        Args:
            geometry_name: A name as ``SceneGraphInspector.GetName`` returns it, e.g.
                ``"ur10e_gripper::jaw_pad_left_0"``, or unscoped.

        Returns:
            True if the part after the last ``::`` starts with ``pad_geometry_prefix``.
        """
        return geometry_name.rsplit("::", 1)[-1].startswith(self.pad_geometry_prefix)


_DEG = math.pi / 180.0

_UR10E_GRIPPER = RobotModel(
    name="ur10e_gripper",
    file=MODELS_DIR / "ur10e_gripper.urdf",
    base_link="ur_base_link",
    arm_joints=(
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ),
    gripper_joints=("left_jaw_joint", "right_jaw_joint"),
    tcp_frame="tcp",
    gripper_open_max_m=0.05,
    # Tuned on a discrete plant (2e-3 s, SAP, Hunt-Crossley dissipation 5) with
    # gravity feed-forward -B^T g(q_d): 2 s cubic moves from home to four poses
    # tracked within 0.9-2.2 mm at the tcp, no sign change of any joint error
    # above 0.2 mrad (no ringing), home held to 0.005 mm, at 8-17x real time on
    # 2 cores. Halving the gains raised the worst tracking error to 6.6 mm. kd is
    # at or above critical damping for the bare arm, so a held plate (which adds
    # inertia to the wrists) keeps the wrists overdamped; an uncompensated 1.5 kg
    # payload 0.15 m past the tcp sags 1.5-3.7 mm.
    arm_kp=(10000.0, 10000.0, 5000.0, 2000.0, 2000.0, 1000.0),
    arm_kd=(700.0, 700.0, 300.0, 60.0, 50.0, 30.0),
    # With the jaws commanded fully closed on a 2 cm block, kp = 1e4 saturates at
    # the 50 N effort limit with 5 mm of squeeze left; measured: 8 pad contacts,
    # 50 N per jaw, jaws steady to 0.01 mm. kd overdamps the 0.08 kg jaw.
    gripper_kp=10000.0,
    gripper_kd=150.0,
    # Measured: the rim pinch held the plate at about 50 N per jaw.
    gripper_force_n=50.0,
    pad_geometry_prefix="jaw_pad",
    flange_frame="flange",
    tcp_offset_m=0.111,
    home_q=tuple(d * _DEG for d in (0.0, -90.0, 90.0, -90.0, -90.0, 0.0)),
)

_MODELS: dict[str, RobotModel] = {_UR10E_GRIPPER.name: _UR10E_GRIPPER}


def shipped_models() -> dict[str, RobotModel]:
    """All shipped robot models, by name.

    Returns:
        A new dict mapping each model name to its metadata.
    """
    return dict(_MODELS)


def get_model(name: str) -> RobotModel:
    """The shipped robot model of that name.

    Args:
        name: A model name, e.g. ``"ur10e_gripper"``.

    Returns:
        The model's metadata.

    Raises:
        PluginError: No shipped model has that name; the message lists the valid
            names and suggests the closest one.
    """
    try:
        return _MODELS[name]
    except KeyError:
        valid = sorted(_MODELS)
        close = difflib.get_close_matches(name, valid, n=1)
        hint = f" Did you mean {close[0]!r}?" if close else ""
        raise PluginError(
            f"Unknown robot model {name!r}. Valid names are: {', '.join(valid)}.{hint}",
            code="unknown_robot_model",
        ) from None
