"""The grasp table: the checkpoint file ``top_pick`` loads, read without Drake.

A JSON file that says, per shape kind, where the fingertips close and how long the jaws
take::

    {"format": "top_pick grasps 1",
     "grasps": {"box":      {"below_top_m": 0.025, "close_s": 0.5},
                "cylinder": {"below_top_m": 0.03,  "close_s": 0.5}}}

The declaration names :func:`check_grasp_table`, so ``mosaic validate`` reads the file
the way the skill will and reports a bad one at the ``params`` key that names it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from mosaic_spec.sdk import CheckpointError

__all__ = ["FORMAT", "KINDS", "Grasp", "check_grasp_table", "read_grasp_table"]

FORMAT = "top_pick grasps 1"
"""The format string a grasp table starts with."""
KINDS = ("box", "cylinder")
"""The shape kinds a top grasp takes: the table has a row for each."""


@dataclass(frozen=True)
class Grasp:
    """How to close on one kind of object.

    Attributes:
        below_top_m: Depth of the tool point below the object's top at the grasp, metres.
        close_s: How long the jaws take to close, seconds.
    """

    below_top_m: float
    close_s: float


def read_grasp_table(path: Path) -> dict[str, Grasp]:
    """The grasps of a table file, by shape kind.

    Raises:
        CheckpointError: The file is not JSON, not of this format, or lacks a kind or a
            value (the message says which, and what is valid).
    """
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise CheckpointError(f"{path.name} is not a JSON grasp table: {error}") from error
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise CheckpointError(f"{path.name} is not a grasp table: its \"format\" must be "
                              f"\"{FORMAT}\"")
    rows = data.get("grasps")
    table: dict[str, Grasp] = {}
    for kind in KINDS:
        row = rows.get(kind) if isinstance(rows, dict) else None
        if not isinstance(row, dict):
            raise CheckpointError(f"{path.name} has no grasp for a {kind}; it needs one for "
                                  f"each of {', '.join(KINDS)}")
        values = {}
        for key in ("below_top_m", "close_s"):
            value = row.get(key)
            if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
                raise CheckpointError(f"{path.name}: grasps.{kind}.{key} is {value!r}; it "
                                      "must be a positive number")
            values[key] = float(value)
        table[kind] = Grasp(**values)
    return table


def check_grasp_table(path: Path) -> None:
    """What ``mosaic validate`` runs on the file: read it as the skill will.

    Raises:
        CheckpointError: As :func:`read_grasp_table`.
    """
    read_grasp_table(path)
