"""The ``side_pick`` skill type, declared without importing Drake."""

from __future__ import annotations

from typing import Any

from pydantic import model_validator

from mosaic_spec.registry import SkillDeclaration
from mosaic_spec.skills.declarations import Edge, EdgePickParams

__all__ = ["SIDE_PICK", "SidePickParams"]


class SidePickParams(EdgePickParams):
    """Parameters of ``side_pick``: an edge pick from one named side of the table."""

    side: Edge = "-y"
    """The one edge the plate is picked from, by outward normal (the side nearest the bin
    in the tabletop scenarios)."""

    @model_validator(mode="before")
    @classmethod
    def _edges_from_side(cls, data: Any) -> Any:
        # edge_pick samples islands over `edges`; pinning them to `side` is what this type adds.
        if isinstance(data, dict):
            side = data.get("side", "-y")
            if list(data.get("edges", [side])) != [side]:
                raise ValueError(f"side_pick picks from one side ({side}); drop `edges`")
            return {**data, "edges": [side]}
        return data


SIDE_PICK = SkillDeclaration(
    implementation="mosaic_tabletop_extras.side_pick:SidePick",
    params=SidePickParams,
    roles=("generator",),
    summary="Pinch the rim of a plate overhanging one chosen table edge, and lift it.",
)
"""What ``mosaic skills list`` and ``mosaic validate`` read."""
