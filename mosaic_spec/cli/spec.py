"""``mosaic validate``, ``template``, ``schema``, ``show``, ``render``: the spec and its scene."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Annotated, Any

import typer

from mosaic_spec.cli._common import (
    AllowOutside,
    FormatOption,
    OutputFormat,
    ParamsOption,
    SetOption,
    fail,
    github_annotation,
    installed_file,
    installed_files,
    load,
    print_json,
    say,
    variables,
)
from mosaic_spec.errors import MosaicError

__all__ = ["render", "render_reports", "schema", "show", "template", "validate"]


def validate(
    paths: Annotated[list[Path], typer.Argument(
        help="Task or library files, or folders (pkg:NAME/path: a file of an installed "
        "distribution).", callback=installed_files)],
    set_: SetOption = None,
    params: ParamsOption = None,
    allow_outside: AllowOutside = False,
    output: FormatOption = OutputFormat.text,
    no_scene: Annotated[
        bool, typer.Option("--no-scene", help="Only the schema, registry and params checks; "
                           "import neither Drake nor torch.")
    ] = False,
) -> None:
    """Check task and skill-library files: schema first, then the compiled scene.

    Templates (*.yaml.j2) render with --params and --set, or with their own defaults
    ({{ n | default(3) }}); plain tasks ignore both, so one run checks a mixed folder.
    """
    from mosaic_spec.validation import collect_task_files, validate_file

    missing = [p for p in paths if not p.exists()]
    if missing:
        say(f"no such file or folder: {', '.join(map(str, missing))}", error=True)
        raise typer.Exit(2)
    try:
        values = variables(set_, params)
    except MosaicError as exc:
        raise fail(exc, 2) from None
    files = collect_task_files(paths)
    if not files:
        say("no *.yaml, *.yml or *.yaml.j2 files found", error=True)
        raise typer.Exit(2)
    # Variables go to templates only when several files are checked: a plain task in a
    # mixed folder would otherwise fail with "--set given, but the task is no template".
    several = len(files) > 1
    reports = [validate_file(f, variables=values if not several or f.name.endswith(".j2")
                             else {}, allow_outside=allow_outside, scene_checks=not no_scene)
               for f in files]
    render_reports(reports, output)
    raise typer.Exit(0 if all(r.ok for r in reports) else 1)


def render_reports(reports: list[Any], output: OutputFormat) -> None:
    """Print validation reports as text, JSON or GitHub annotations."""
    if output is OutputFormat.json:
        print_json({"ok": all(r.ok for r in reports), "files": [r.to_json() for r in reports]})
        return
    for report in reports:
        for warning in report.warnings:
            say(str(warning) if output is OutputFormat.text else github_annotation(
                warning.message, warning.location.file if warning.location else str(report.path),
                warning.location.line if warning.location else None,
                warning.location.column if warning.location else None, level="warning"),
                error=True)
        if report.ok and output is OutputFormat.text:
            say(f"ok       {report.path} ({report.kind})")
        for issue in report.issues:
            if output is OutputFormat.github:
                where = issue.location
                say(github_annotation(f"{issue.message} [{issue.code}]",
                                      where.file if where else str(report.path),
                                      where.line if where else None,
                                      where.column if where else None))
            else:
                say(str(issue), error=True)
    bad = sum(not r.ok for r in reports)
    say(f"{len(reports) - bad} valid, {bad} invalid", error=bool(bad) or
        output is OutputFormat.github)


def template(
    task: Annotated[Path, typer.Argument(help="A task family (*.yaml.j2).")],
    set_: SetOption = None,
    params: ParamsOption = None,
) -> None:
    """Print a task family rendered with --params, --set and its defaults, as YAML."""
    from mosaic_spec.spec.loader import render_task_template

    try:
        text = render_task_template(task, variables(set_, params))
    except MosaicError as exc:
        raise fail(exc) from None
    sys.stdout.write(text if text.endswith("\n") else text + "\n")


def schema(
    out: Annotated[Path, typer.Option("--out", help="Folder to write the schemas into.")] = Path(
        "schemas"),
    check: Annotated[bool, typer.Option("--check", help="Fail if the files are stale.")] = False,
    reference: Annotated[
        Path | None, typer.Option("--reference", help="Also write the Markdown spec reference.")
    ] = None,
    plugins: Annotated[
        bool | None, typer.Option(
            "--plugins/--no-plugins",
            help="Type the params of installed plug-ins' skills too. Default: yes, except "
                 "into mosaic-spec's own data/schemas folder, whose schemas ship in the "
                 "wheel and so hold the built-in skills only.")
    ] = None,
) -> None:
    """Write the JSON Schemas of tasks, skill libraries and plans."""
    from mosaic_spec.runtime.plan_file import PLAN_SCHEMAS
    from mosaic_spec.spec._paths import PACKAGE_DATA
    from mosaic_spec.spec.reference import render_reference
    from mosaic_spec.spec.schema import render_schemas, write_schemas

    if plugins is None:
        plugins = out.resolve() != (PACKAGE_DATA / "schemas").resolve()
    if check:
        wanted = {out / name: text
                  for name, text in render_schemas(PLAN_SCHEMAS, plugins=plugins).items()}
        if reference is not None:
            wanted[reference] = render_reference()
        stale = [str(path) for path, text in wanted.items()
                 if not path.exists() or path.read_text() != text]
        if stale:
            say(f"stale: {', '.join(stale)}; run `mosaic schema --out {out}"
                f"{' --reference ' + str(reference) if reference else ''}`", error=True)
            raise typer.Exit(1)
        say(f"schemas in {out} are up to date")
        return
    for path in write_schemas(out, PLAN_SCHEMAS, plugins=plugins):
        say(f"wrote {path}")
    if reference is not None:
        reference.write_text(render_reference(), encoding="utf-8")
        say(f"wrote {reference}")


def _maybe_installed(path: Path | None) -> Path | None:
    return None if path is None else installed_file(path)


def show(
    task: Annotated[Path | None, typer.Argument(help="A task file (or pkg:NAME/path).",
                                                callback=_maybe_installed)] = None,
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
    timing: Annotated[
        bool, typer.Option("--timing", help="Print how long loading and compiling take.")
    ] = False,
    models: Annotated[
        bool, typer.Option("--models", help="List the registered robots instead.")
    ] = False,
) -> None:
    """Print the compiled scene (bodies, joints, objects, regions, the goal), or the robots."""
    if models:
        from mosaic_spec.spec.robots import describe_registered_robots

        try:
            say(describe_registered_robots())
        except MosaicError as exc:
            raise fail(exc) from None
        return
    if task is None:
        say("give a task file, or --models to list the registered robots", error=True)
        raise typer.Exit(2)
    t_start = time.perf_counter()
    loaded = load(task, set_, allow_outside)
    t_loaded = time.perf_counter()
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.scene.describe import describe_scene

    t_import = time.perf_counter()
    try:
        scene = compile_scene(loaded)
    except MosaicError as exc:
        raise fail(exc) from None
    t_compiled = time.perf_counter()
    say(describe_scene(scene))
    if timing:
        say(f"timing: load {t_loaded - t_start:.3f} s, import pydrake "
            f"{t_import - t_loaded:.3f} s, compile {t_compiled - t_import:.3f} s, "
            f"total {t_compiled - t_start:.3f} s")


def render(
    task: Annotated[Path, typer.Argument(help="A task file.", callback=installed_file)],
    output: Annotated[Path, typer.Option("-o", "--output", help="HTML file to write.")] = Path(
        "scene.html"),
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
) -> None:
    """Write a standalone Meshcat HTML page of the start scene."""
    loaded = load(task, set_, allow_outside)
    from mosaic_spec.viz.meshcat import render_start_html

    try:
        html = render_start_html(loaded)
    except MosaicError as exc:
        raise fail(exc) from None
    output.write_text(html, encoding="utf-8")
    say(f"wrote {output}")
