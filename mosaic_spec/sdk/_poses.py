"""Pose helpers every tabletop skill needs: the tool pointing down at a yaw, a body's yaw.

The tool frame of the shipped robots has +z along the approach and +y along the jaws'
closing axis (a task's robot says which frame that is). Importing this module imports
no Drake; :func:`tool_down` imports pydrake when called.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from mosaic_spec.geometry import yaw_of

if TYPE_CHECKING:
    from pydrake.math import RotationMatrix

__all__ = ["tool_down", "yaw_of"]


def tool_down(yaw: float) -> RotationMatrix:
    """The tool pointing down (its +z along world -z), its x axis at ``yaw`` radians in the
    table plane: the jaw axis (+y) is then across a push along x.

    Args:
        yaw: The tool x axis's angle from world x about world z, radians.
    """
    from pydrake.math import RotationMatrix

    c, s = math.cos(yaw), math.sin(yaw)
    return RotationMatrix(np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]]))

