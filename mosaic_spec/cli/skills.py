"""``mosaic skills list`` and ``mosaic skills bench``: what is registered, and how it does."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from mosaic_spec.cli._common import (
    AllowOutside,
    FormatOption,
    OutputFormat,
    SetOption,
    err,
    fail,
    github_annotation,
    installed_file,
    load,
    out,
    print_json,
    say,
    variables,
)
from mosaic_spec.errors import MosaicError

__all__ = ["app", "skills_bench", "skills_list"]

app = typer.Typer(help="Inspect and benchmark skills.", no_args_is_help=True)


ParamsOption = Annotated[bool, typer.Option(
    "--params", help="Also document every type's parameters: name, type, unit, default, "
                     "meaning (from its Params model).")]


@app.command("list")
def skills_list(output: FormatOption = OutputFormat.text, params: ParamsOption = False) -> None:
    """List the registered skill types, their roles and where they come from.

    Plug-ins that fail to load are named one per line (stderr), and the exit code is 1;
    the types that did load are listed all the same.
    """
    from mosaic_spec.registry import SKILLS, skill_types

    try:
        rows = skill_types()
    except MosaicError as exc:
        raise fail(exc) from None
    if params:
        _add_params(rows)
    broken = SKILLS.errors
    if output is OutputFormat.json:
        print_json({"skills": rows, "errors": [{"code": e.code, "message": e.message}
                                               for e in broken]})
        raise typer.Exit(1 if broken else 0)
    for error in broken:
        say(error.message if output is OutputFormat.text else github_annotation(error.message),
            error=output is OutputFormat.text)
    if output is OutputFormat.github:
        raise typer.Exit(1 if broken else 0)
    from rich.table import Table

    table = Table("type", "roles", "from", "summary")
    for row in rows:
        table.add_row(str(row["type"]), ", ".join(row["roles"]), str(row["origin"]),
                      str(row["summary"]))
    out.print(table)
    for row in rows if params else ():
        _print_params(row)
    raise typer.Exit(1 if broken else 0)


def _add_params(rows: list[dict[str, Any]]) -> None:
    """Each row's parameter documentation, from its declared ``Params`` model."""
    from mosaic_spec.registry import SKILLS
    from mosaic_spec.spec.param_table import param_rows

    for row in rows:
        row["params"] = param_rows(SKILLS.declaration(str(row["type"])).params)


def _print_params(row: dict[str, Any]) -> None:
    from rich.table import Table

    table = Table("param", "type", "unit", "default", "meaning",
                  title=f"{row['type']} params", title_justify="left")
    for p in row["params"]:
        table.add_row(p["name"], p["type"], p["unit"], p["default"], p["meaning"])
    out.print(table)


def _median_p90(figures: dict[str, Any]) -> str:
    return f"{figures['median']} / {figures['p90']}"


@app.command("bench")
def skills_bench(
    task: Annotated[Path, typer.Argument(
        help="A task file whose library is benchmarked.", callback=installed_file)],
    samples: Annotated[int, typer.Option("--samples", help="Calls per skill and role.",
                                         min=1)] = 10,
    seed: Annotated[int, typer.Option(help="Seed of every random choice.")] = 0,
    output: FormatOption = OutputFormat.text,
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
    profile: Annotated[bool, typer.Option(
        "--profile", help="Split each call's wall time by phase: plants, IK, KTO, collision "
                          "queries, simulation, monitors, policy, Python glue.")] = False,
) -> None:
    """Success rate, failure reasons and wall time per call of every skill, on real physics."""
    from rich.progress import Progress, TaskID

    from mosaic_spec.bench.skills import bench_task_skills
    from mosaic_spec.runtime.task import TaskRef

    load(task, set_, allow_outside)  # errors name the task as given
    jobs: list[TaskID] = []
    try:
        with Progress(console=err, transient=True) as bar:
            rows = bench_task_skills(
                TaskRef.of(task, variables(set_), allow_outside), samples, seed,
                on_start=lambda total: jobs.append(bar.add_task("skill calls", total=total)),
                on_call=lambda name: bar.update(jobs[0], advance=1, description=name),
                profile=profile)
    except MosaicError as exc:
        raise fail(exc) from None
    data = [r.to_json() for r in rows]
    crashes = [row for row in rows if row.crash]
    for row in crashes:
        say(f"{row.crash}; its traceback is in {row.traceback_file}", error=True)
    if output is OutputFormat.json:
        print_json({"task": str(task), "samples": samples, "seed": seed, "skills": data})
        raise typer.Exit(1 if crashes else 0)
    from rich.table import Table

    table = Table("skill", "role", "calls", "success", "wall median / p90 s",
                  "solve median / p90 s", "sim median / p90 s", "sim s per wall s",
                  "failure reasons", title=f"{task} ({samples} samples, seed {seed})")
    for r in data:
        table.add_row(r["skill"], r["role"], str(r["calls"]),
                      f"{r['success_rate']:.0%}" if r["success_rate"] is not None else "-",
                      _median_p90(r["wall_s"]), _median_p90(r["solve_s"]),
                      _median_p90(r["sim_s"]), str(r["real_time_factor"]),
                      ", ".join(f"{k} {v}" for k, v in r["failure_reasons"].items()) or "-")
    out.print(table)
    if profile:
        _print_phases(data)
    raise typer.Exit(1 if crashes else 0)


def _print_phases(data: list[dict[str, Any]]) -> None:
    """Mean seconds per call in each phase, and each phase's share of the call."""
    from rich.table import Table

    from mosaic_spec.profiling import PHASES

    table = Table("skill", "role", *PHASES, title="seconds per call by phase (share)",
                  title_justify="left")
    for r in data:
        phases = r.get("phases_s_per_call", {})
        total = sum(phases.values()) or 1.0
        table.add_row(r["skill"], r["role"],
                      *(f"{phases.get(p, 0.0):.3f} ({phases.get(p, 0.0) / total:.0%})"
                        for p in PHASES))
    out.print(table)
