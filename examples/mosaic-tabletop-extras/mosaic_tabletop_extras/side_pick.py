"""``side_pick`` (generator): mosaic-spec's edge pick, restricted to one side of the table.

Everything physical is the built-in ``edge_pick``; this type pins its islands to
``params.side``, so a library can say "from the bin side" in one word. It
returns the same reasons as ``edge_pick``.
"""

from __future__ import annotations

from typing import ClassVar

from mosaic_spec.skills import Role, SkillParams
from mosaic_spec.skills.pick import EdgePick
from mosaic_tabletop_extras.declarations import SidePickParams

__all__ = ["SidePick"]


class SidePick(EdgePick):
    """Pinch the rim of a plate overhanging one chosen table edge, and lift it."""

    Params: ClassVar[type[SkillParams]] = SidePickParams
    supported_roles: ClassVar[tuple[Role, ...]] = ("generator",)
