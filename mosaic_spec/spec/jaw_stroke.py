"""A gripper's stroke read from its description or its model file, without Drake.

The fit tests of the spec (which objects a skill can take, ``mosaic validate``) run before
any plant is built. A description may leave ``gripper.stroke_m`` out, and the robot model
then gives it: the first jaw joint's upper position limit, which this module reads from the
model file as written (URDF ``<limit upper>``, SDFormat ``<axis><limit><upper>``, MJCF
``range``, from the joint or its default class). What it cannot read (a joint defined in an
included file, say) gives None, and the fit test then assumes the shipped gripper's span.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from mosaic_spec.spec.robot_description import RobotDescription

__all__ = ["jaw_stroke_m"]


def _local(tag: object) -> str:
    """A tag without its namespace (``{uri}joint`` -> ``joint``)."""
    return str(tag).rsplit("}", 1)[-1]


def _parse(model_file: Path) -> ET.Element:
    """The model's root element. Model files use prefixes they never declare (``drake:``),
    which Drake's parser accepts and ElementTree does not, so those are dropped first."""
    text = model_file.read_text(encoding="utf-8", errors="replace")
    try:
        return ET.fromstring(text)
    except ET.ParseError:
        text = re.sub(r"(</?)[A-Za-z_][\w.-]*:", r"\1", text)
        text = re.sub(r"(\s)[A-Za-z_][\w.-]*:([A-Za-z_][\w.-]*=)", r"\1\2", text)
        return ET.fromstring(text)


def _mjcf_upper(element: ET.Element) -> float | None:
    if element.get("limited") == "false":
        return None
    found = element.get("range")
    return float(found.split()[-1]) if found else None


def _mjcf_defaults(root: ET.Element) -> dict[str | None, float]:
    """Each MJCF default class's joint range upper limit (None: the main default), with
    nested classes inheriting their parent's."""
    out: dict[str | None, float] = {}

    def walk(default: ET.Element, inherited: float | None) -> None:
        upper = inherited
        for child in default:
            if _local(child.tag) == "joint":
                upper = _mjcf_upper(child)
        name = default.get("class")
        if upper is not None:
            out[name] = upper
        for child in default:
            if _local(child.tag) == "default":
                walk(child, upper)

    for default in (e for e in root if _local(e.tag) == "default"):
        walk(default, None)
    return out


def _upper_limit(root: ET.Element, joint: str) -> float | None:
    """The joint's upper position limit as the model file writes it, or None."""
    parents = {child: parent for parent in root.iter() for child in parent}
    for element in root.iter():
        if _local(element.tag) != "joint" or element.get("name") != joint:
            continue
        for child in element.iter():
            tag = _local(child.tag)
            if tag == "limit" and child.get("upper") is not None:  # URDF
                return float(child.get("upper", "nan"))
            if tag == "upper" and child.text and _local(parents[child].tag) == "limit":
                return float(child.text)  # SDFormat: <axis><limit><upper>
        own = _mjcf_upper(element)
        if own is not None or element.get("limited") == "false":
            return own
        defaults = _mjcf_defaults(root)
        node: ET.Element | None = element
        name = element.get("class")
        while name is None and node is not None:  # a body's childclass applies within it
            node = parents.get(node)
            name = None if node is None else node.get("childclass")
        return defaults.get(name, defaults.get(None))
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
        upper = _upper_limit(_parse(model_file), description.gripper.joints[0])
    except (ET.ParseError, OSError, ValueError):
        return None
    return upper if upper is not None and math.isfinite(upper) and upper > 0 else None
