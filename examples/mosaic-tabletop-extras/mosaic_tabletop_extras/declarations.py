"""The ``side_pick`` skill type, declared without importing Drake.

``side_pick`` is the built-in ``edge_pick`` with its islands pinned to one side: a
params model of its own (the built-in's, plus ``side``) on the built-in's
implementation, so there is no class to write.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import model_validator

from mosaic_spec.sdk import SkillDeclaration, builtin_skill

__all__ = ["SIDE_PICK", "SidePickParams"]

EDGE_PICK = builtin_skill("edge_pick")


class SidePickParams(EDGE_PICK.params):  # type: ignore[name-defined,misc]
    """Parameters of ``side_pick``: an edge pick from one named side of the table."""

    side: Literal["+x", "-x", "+y", "-y"] = "-y"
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
    implementation=EDGE_PICK.implementation,
    params=SidePickParams,
    roles=("generator",),
    summary="Pinch the rim of a plate overhanging one chosen table edge, and lift it.",
)
"""What ``mosaic skills list`` and ``mosaic validate`` read."""
