"""A gripper's stroke read from its description or its model file, without Drake.

The fit tests of the spec (which objects a skill can take, ``mosaic validate``) run before
any plant is built. A description may leave ``gripper.stroke_m`` out, and the robot model
then gives it: the first jaw joint's upper position limit, which this module reads from the
model file itself (URDF ``<limit upper>``, SDFormat ``<axis><limit><upper>``, MJCF
``range``), as Drake would.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from mosaic_spec.spec.robot_description import RobotDescription

__all__ = ["jaw_stroke_m"]


def _upper_limit(root: ET.Element, joint: str) -> float | None:
    """The joint's upper position limit as the model file writes it, or None."""
    for element in root.iter("joint"):
        if element.get("name") != joint:
            continue
        urdf = element.find("limit")
        if urdf is not None and urdf.get("upper") is not None:
            return float(urdf.get("upper", "nan"))
        sdf = element.find("axis/limit/upper")
        if sdf is not None and sdf.text:
            return float(sdf.text)
        mjcf = element.get("range")
        if mjcf:
            return float(mjcf.split()[-1])
    return None


def jaw_stroke_m(description: RobotDescription, model_file: Path | None) -> float | None:
    """Each jaw's travel from closed to fully open, metres: the description's
    ``gripper.stroke_m``, else the first jaw joint's upper limit in the model file; None
    when neither says (a model file that cannot be read, or a joint without a limit)."""
    if description.gripper.stroke_m is not None:
        return description.gripper.stroke_m
    if model_file is None or not model_file.is_file():
        return None
    try:
        root = ET.parse(model_file).getroot()
        upper = _upper_limit(root, description.gripper.joints[0])
    except (ET.ParseError, OSError, ValueError):
        return None
    return upper if upper is not None and math.isfinite(upper) and upper > 0 else None
