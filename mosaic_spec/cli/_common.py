"""What every command shares: the consoles, the common options and error rendering."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console

from mosaic_spec.errors import MosaicError

if TYPE_CHECKING:
    from mosaic_spec.spec.loader import LoadedTask

__all__ = [
    "AllowOutside",
    "FormatOption",
    "OutputFormat",
    "SetOption",
    "err",
    "fail",
    "load",
    "out",
    "print_json",
    "say",
    "variables",
]

out = Console(highlight=False, soft_wrap=True)
"""Results (stdout)."""
err = Console(stderr=True, highlight=False, soft_wrap=True)
"""Progress, problems and summaries of failures (stderr)."""


class OutputFormat(StrEnum):
    """How results are printed."""

    text = "text"
    json = "json"


SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", help="Template variable for *.yaml.j2 task families, as key=value."),
]
AllowOutside = Annotated[
    bool,
    typer.Option("--allow-outside", help="Allow files outside the task library's root."),
]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", help="text for people, json for CI.")
]


def say(text: str, *, error: bool = False) -> None:
    """Print plain text (no Rich markup) to stdout, or to stderr when ``error``."""
    (err if error else out).print(text, markup=False)


def print_json(data: Any) -> None:
    """Print ``data`` as JSON to stdout."""
    out.print_json(json.dumps(data))


def fail(error: MosaicError, code: int = 1) -> typer.Exit:
    """Print a library error, line by line, to stderr; the exit to raise (1 by default)."""
    for line in str(error).splitlines():
        say(line, error=True)
    return typer.Exit(code)


def variables(items: list[str] | None) -> dict[str, str]:
    """The ``--set key=value`` options as a mapping.

    Raises:
        SpecError: If an item is not ``key=value``.
    """
    from mosaic_spec.spec.loader import parse_set_options

    return parse_set_options(items or [])


def load(task: Path, items: list[str] | None, allow_outside: bool) -> LoadedTask:
    """Load a task file, or exit 1 with its errors."""
    from mosaic_spec.spec.loader import load_task

    try:
        return load_task(task, variables=variables(items), allow_outside=allow_outside)
    except MosaicError as exc:
        raise fail(exc) from None
