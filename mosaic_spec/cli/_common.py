"""What every command shares: the consoles, the common options and error rendering."""

from __future__ import annotations

import json
import sys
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
    "ParamsOption",
    "SetOption",
    "err",
    "fail",
    "github_annotation",
    "installed_file",
    "installed_files",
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
    """How results are printed: for people, for programs, or as GitHub Actions annotations."""

    text = "text"
    json = "json"
    github = "github"


SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", help="Template variable for *.yaml.j2 task families, as key=value; "
                 "the value is YAML, so lists and mappings work: --set 'sizes=[0.1, 0.2]'."),
]
ParamsOption = Annotated[
    Path | None,
    typer.Option("--params", help="YAML file of template variables (a mapping); --set "
                 "overrides it."),
]
AllowOutside = Annotated[
    bool,
    typer.Option("--allow-outside", help="Allow files outside the task library's root."),
]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", help="text for people; json for programs (never "
                               "coloured); github for GitHub Actions annotations.")
]


def say(text: str, *, error: bool = False) -> None:
    """Print plain text (no Rich markup) to stdout, or to stderr when ``error``."""
    (err if error else out).print(text, markup=False)


def print_json(data: Any) -> None:
    """Print ``data`` as indented JSON to stdout, never coloured.

    Rich colours JSON whenever ``FORCE_COLOR`` is set (as many CI systems set it), and the
    escape codes make it unparsable; so this writes plain text, whatever the environment.
    """
    sys.stdout.write(json.dumps(data, indent=2) + "\n")
    sys.stdout.flush()


def _escape_github(text: str, *, property_value: bool = False) -> str:
    """GitHub's workflow-command escaping: %, CR and LF always, ``:`` and ``,`` in properties."""
    text = text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    if property_value:
        text = text.replace(":", "%3A").replace(",", "%2C")
    return text


def github_annotation(message: str, file: str | None = None, line: int | None = None,
                      column: int | None = None, *, level: str = "error") -> str:
    """One GitHub Actions annotation: ``::error file=F,line=L,col=C::message``."""
    fields = []
    if file:
        fields.append(f"file={_escape_github(file, property_value=True)}")
    if line:
        fields.append(f"line={line}")
    if line and column:
        fields.append(f"col={column}")
    properties = (" " + ",".join(fields)) if fields else ""
    return f"::{level}{properties}::{_escape_github(message)}"


def fail(error: MosaicError, code: int = 1) -> typer.Exit:
    """Print a library error, line by line, to stderr; the exit to raise (1 by default)."""
    for line in str(error).splitlines():
        say(line, error=True)
    return typer.Exit(code)


def installed_file(path: Path) -> Path:
    """A task named as a file of an installed distribution (``pkg:mosaic-slide/tasks/x.yaml``,
    as a task names a library) is that file; any other path is itself. A Typer callback of
    the task arguments, so that the name a library's docs give works on the command line."""
    text = str(path)
    if not text.startswith("pkg:"):
        return path
    from mosaic_spec.spec._paths import resolve_pkg_reference

    try:
        return resolve_pkg_reference(text, what="task or library", must_exist=False)
    except MosaicError as exc:
        raise fail(exc, 2) from None


def installed_files(paths: list[Path]) -> list[Path]:
    """:func:`installed_file` of each argument."""
    return [installed_file(p) for p in paths]


def variables(items: list[str] | None, params: Path | None = None) -> dict[str, str]:
    """The template variables: a ``--params`` file, then the ``--set key=value`` options.

    Raises:
        SpecError: If an item is not ``key=value``, or the params file is not a mapping.
    """
    from mosaic_spec.spec.loader import load_params_file, parse_set_options

    values = load_params_file(params) if params is not None else {}
    values.update(parse_set_options(items or []))
    return values


def load(task: Path, items: list[str] | None, allow_outside: bool) -> LoadedTask:
    """Load a task file, or exit 1 with its errors."""
    from mosaic_spec.spec.loader import load_task

    try:
        return load_task(task, variables=variables(items), allow_outside=allow_outside)
    except MosaicError as exc:
        raise fail(exc) from None
