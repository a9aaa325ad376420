"""Skills, and the plug-in API a skill is written against.

A skill is a :class:`Generator` and/or a :class:`Connector` with a
:class:`SkillParams` model (the library's ``params:`` block), built from a
:class:`SkillContext` and nothing global. Both roles return a
:class:`SkillResult`; a failure carries a :class:`Reason` and a message with
the numbers behind it. :class:`CommandBuilder` assembles the commanded arm and
gripper trajectory. Register the class under its YAML ``type:`` name::

    from mosaic_spec.skills import SKILLS, Connector, SkillParams

    class SuctionParams(SkillParams):
        object: str = "plate"

    @SKILLS.register("suction_pick")
    class SuctionPick(Connector[SuctionParams]):
        Params = SuctionParams  # self.p is a SuctionParams
        ...

or, from another package, through the ``mosaic_spec.skills`` entry point.
The built-in skills live in ``pick``, ``transport``, ``rearrange`` and ``push``;
importing this package imports none of them, nor pydrake or torch.
"""

from mosaic_spec.reasons import Reason
from mosaic_spec.registry import SKILLS
from mosaic_spec.skills.base import (
    Connector,
    Generator,
    Role,
    Skill,
    SkillContext,
    SkillParams,
    SkillResult,
    Target,
    Theta,
    ThetaRange,
    ThetaSpace,
)
from mosaic_spec.skills.command_builder import CommandBuilder
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = [
    "SKILLS",
    "CommandBuilder",
    "Connector",
    "Generator",
    "JointTrajectory",
    "Reason",
    "Role",
    "Skill",
    "SkillContext",
    "SkillParams",
    "SkillResult",
    "Target",
    "Theta",
    "ThetaRange",
    "ThetaSpace",
    "WorldState",
]
