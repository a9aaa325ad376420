"""The ``mosaic`` command line: a thin shell over the library.

Each command parses its arguments, calls one library function, renders the
result and turns a ``MosaicError`` into a message and an exit code:
0 ok, 1 invalid or unsolved, 2 usage error. Drake and torch are imported inside
the commands that need them, so ``--help`` stays fast.

One module per command group:

* :mod:`~mosaic_spec.cli.spec`: ``validate``, ``template``, ``schema``, ``show``, ``render``;
* :mod:`~mosaic_spec.cli.scaffold`: ``init``;
* :mod:`~mosaic_spec.cli.solve`: ``solve``, ``verify``, ``replay``, ``explain``;
* :mod:`~mosaic_spec.cli.bench`: ``bench``;
* :mod:`~mosaic_spec.cli.skills`: ``skills list``, ``skills bench``;
* :mod:`~mosaic_spec.cli.learn`: ``train TYPE``, ``eval TYPE`` (``push``);
* :mod:`~mosaic_spec.cli._common`: the consoles, shared options and error rendering.
"""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from mosaic_spec.cli import bench, learn, scaffold, skills, solve, spec
from mosaic_spec.cli._common import fail, say
from mosaic_spec.errors import MosaicError

__all__ = ["app", "main"]

app = typer.Typer(
    name="mosaic",
    help="Skill-centric manipulation planning (MOSAIC) from YAML task specs, on Drake physics.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)
for command in (spec.validate, spec.template, spec.schema, spec.show, spec.render,
                solve.solve, solve.verify, solve.replay, solve.explain, bench.bench, scaffold.init):
    app.command()(command)
app.add_typer(skills.app, name="skills")


def _version(show: bool) -> None:
    if show:
        from importlib.metadata import PackageNotFoundError, version

        try:
            number = version("mosaic-spec")
        except PackageNotFoundError:  # run from a source tree that was never installed
            number = "unknown (not installed)"
        say(f"mosaic-spec {number}")
        raise typer.Exit(0)


@app.callback()
def _main(
    show_version: Annotated[bool, typer.Option(
        "--version", callback=_version, is_eager=True,
        help="Print the installed mosaic-spec version and exit.")] = False,
) -> None:
    """Skill-centric manipulation planning (MOSAIC) from YAML task specs, on Drake physics."""

app.command("train")(learn.train_command)
app.command("eval")(learn.eval_command)


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except MosaicError as exc:  # a library error that a command did not translate
        sys.exit(fail(exc).exit_code)
    except KeyboardInterrupt:
        say("interrupted", error=True)
        sys.exit(130)
