"""``mosaic solve``, ``verify``, ``replay`` and ``explain``: plans, their files, their
replays, and where their skill calls went."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from mosaic_spec.cli._common import (
    AllowOutside,
    SetOption,
    err,
    fail,
    installed_file,
    load,
    say,
    variables,
)
from mosaic_spec.errors import MosaicError

__all__ = ["explain", "replay", "solve", "verify"]


def _progress_table(snapshot: Any, time_limit: float) -> Any:
    from rich.table import Table

    table = Table.grid(padding=(0, 2))
    table.add_row("elapsed", f"{snapshot.elapsed_s:6.1f} s of {time_limit:.0f} s")
    table.add_row("graph", f"{snapshot.nodes} nodes, {snapshot.edges} connector edges, "
                  f"{snapshot.evaluations} evaluations")
    rates = ", ".join(f"{k} {v:.0%}" for k, v in snapshot.success_rates.items())
    table.add_row("success", rates)
    best = " -> ".join(snapshot.best_path) if snapshot.best_path else "none yet"
    table.add_row("best path", best)
    parts = getattr(snapshot, "parts_met", None)
    if parts is not None and parts[1] > 1:
        table.add_row("goal parts", f"{parts[0]} of {parts[1]} met so far")
    return table


def solve(
    task: Annotated[Path, typer.Argument(help="A task file (or pkg:NAME/path).",
                                         callback=installed_file)],
    seed: Annotated[int | None, typer.Option(help="Planner seed (default: the task's).")] = None,
    time_limit: Annotated[
        float | None, typer.Option("--time-limit", help="Wall-time limit, seconds.")] = None,
    workers: Annotated[int, typer.Option(help="Skill evaluations run at once.", min=1)] = 1,
    executor: Annotated[
        str, typer.Option(help="Where skill calls run: local (this machine) or ray.")
    ] = "local",
    address: Annotated[
        str | None,
        typer.Option(help="With --executor ray: the cluster (e.g. auto); a local Ray is "
                          "started without it.")] = None,
    planner: Annotated[
        str | None, typer.Option("--planner", help="Planner algorithm (default: the task's).")
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", help="Plan file (JSON).")] = None,
    html: Annotated[
        Path | None, typer.Option("--html", help="Also write a Meshcat animation.")] = None,
    graph: Annotated[
        Path | None, typer.Option("--graph", help="Also draw every skill call on a top view "
                                  "of the scene (PNG); see mosaic explain.")] = None,
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
    quiet: Annotated[bool, typer.Option("--quiet", help="No live progress.")] = False,
    meshcat: Annotated[bool, typer.Option(
        "--meshcat", help="Watch the solve in a live Meshcat (its URL is printed): each "
        "skill call's rollout as it is evaluated, then the plan.")] = False,
) -> None:
    """Plan a task with MOSAIC (or another planner) and write the verified plan."""
    from rich.live import Live

    from mosaic_spec import load_task
    from mosaic_spec import solve as run_solve

    loaded = load(task, set_, allow_outside)
    values = variables(set_)
    limit = time_limit or loaded.task.planner.time_limit_s
    out = out or Path("out") / f"{loaded.task.name}.plan.json"
    if executor not in ("local", "ray"):
        say(f"--executor: '{executor}' is not an executor; valid: local, ray", error=True)
        raise typer.Exit(2)
    # A live display redraws in place only on a terminal. Elsewhere (a CI log, `make solve`
    # piped to a file) Rich printed its last frame with no line end, and the summary ran on
    # from it; there the last frame is printed once, as lines of its own, when the solve ends.
    live = None if quiet or not err.is_terminal else Live(console=err, refresh_per_second=4,
                                                          transient=False)
    last: list[Any] = []

    def show(snapshot: Any) -> None:
        if live is not None:
            live.update(_progress_table(snapshot, limit))
        elif not quiet:
            last[:] = [snapshot]

    viewer = None
    if meshcat:
        from pydrake.geometry import StartMeshcat

        viewer = StartMeshcat()
        say(f"Meshcat: {viewer.web_url()}", error=True)
    # Ctrl-C sets the solve's stop token and stops the call running in this process (the
    # API's solve handles it): the planner returns what it has, marked interrupted, and a
    # second Ctrl-C stops at once.
    try:
        if live is not None:
            live.start()
        plan = run_solve(load_task(task, set=values, allow_outside=allow_outside),
                         seed=seed, time_limit=time_limit, workers=workers,
                         executor="ray" if executor == "ray" else "local", address=address,
                         planner=planner, progress=show, meshcat=viewer)
    except MosaicError as exc:
        raise fail(exc) from None
    finally:
        if live is not None:
            live.stop()
        elif last:
            err.print(_progress_table(last[0], limit))
    plan.save(out)
    stats = plan.stats
    for line in stats.failure_summary():
        say(f"  {line}")
    if plan.error is not None:
        say(f"stopped: {plan.message}; the traceback is in {out}", error=True)
    say(f"{'solved' if plan.solved else 'not solved'} ({plan.message}) in "
        f"{stats.wall_time_s:.1f} s, {stats.evaluations} evaluations; wrote {out}")
    if plan.solved:
        say("plan: " + " -> ".join(s.skill for s in plan.steps) +
            f"  (cost {plan.cost:.1f})")
    if graph is not None:
        from mosaic_spec.runtime.task import TaskRef, open_task
        from mosaic_spec.viz.graph import draw_top_view

        # The compiled scene's geometry: a region may stand on a fixture only the
        # directives add, which the task as written does not know.
        try:
            geometry = open_task(TaskRef.of(task, values, allow_outside)).scene.geometry
        except MosaicError as exc:
            raise fail(exc) from None
        draw_top_view(geometry, plan.trace, graph,
                      title=f"{loaded.task.name}, {plan.planner}, seed {plan.seed}")
        say(f"wrote {graph}")
    if html is not None and plan.solved:
        html.write_text(plan.to_html(), encoding="utf-8")
        say(f"wrote {html}")
    if viewer is not None and sys.stdin.isatty():
        err.input(f"Meshcat ({viewer.web_url()}) is open until Enter: ")
    raise typer.Exit(0 if plan.solved else 1)


def verify(plan: Annotated[Path, typer.Argument(help="A plan file from mosaic solve.")],
           allow_outside: AllowOutside = False) -> None:
    """Replay a plan open loop in a fresh simulation; exit 0 if the goal holds, 1 if not."""
    from mosaic_spec.runtime.solve import verify_plan

    try:
        record, verification = verify_plan(plan, allow_outside=allow_outside)
    except MosaicError as exc:
        raise fail(exc) from None
    if not record.steps:
        say(f"{plan}: the plan has no steps (solved: {record.solved}, {record.message})",
            error=True)
        raise typer.Exit(1)
    if verification.ok:
        say(f"ok: the goal holds after replaying {len(record.steps)} steps "
            f"({' -> '.join(s.skill for s in record.steps)})")
        raise typer.Exit(0)
    say(f"failed: {verification.message}", error=True)
    raise typer.Exit(1)


def replay(
    plan: Annotated[Path, typer.Argument(help="A plan file from mosaic solve.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="HTML file to write.")] = Path(
        "plan.html"),
    allow_outside: AllowOutside = False,
) -> None:
    """Write a standalone Meshcat animation of a plan, simulated from its start state."""
    from mosaic_spec.runtime.solve import verify_plan
    from mosaic_spec.viz.meshcat import animate_states_html

    try:
        record, verification = verify_plan(plan, allow_outside=allow_outside)
        from mosaic_spec.runtime.solve import task_of_plan
        from mosaic_spec.runtime.task import open_task

        loaded = open_task(task_of_plan(plan, record, allow_outside)).loaded
    except MosaicError as exc:
        raise fail(exc) from None
    html = animate_states_html(loaded, verification.times, verification.states)
    output.write_text(html, encoding="utf-8")
    say(f"wrote {output} ({len(verification.states)} frames; goal "
        f"{'holds' if verification.ok else 'does not hold'})")


def explain(
    plan: Annotated[Path, typer.Argument(help="A plan file from mosaic solve.")],
    graph: Annotated[
        Path | None, typer.Option("--graph", help="Also draw every call on a top view of the "
                                  "scene (PNG): the plan's calls in colour, the rest grey.")
    ] = None,
    calls: Annotated[bool, typer.Option(
        "--calls/--no-calls", help="List each call off the path under its kind.")] = True,
    as_json: Annotated[bool, typer.Option("--json", help="Print the counts as JSON.")] = False,
    allow_outside: AllowOutside = False,
) -> None:
    """Print where a solve's skill calls went: on the path, or off it by kind."""
    from mosaic_spec.cli._common import print_json
    from mosaic_spec.runtime.explain import explain_plan, render_explanation

    try:
        explanation = explain_plan(plan)
        if graph is not None:
            from mosaic_spec.runtime.solve import task_of_plan
            from mosaic_spec.runtime.task import open_task
            from mosaic_spec.viz.graph import draw_top_view

            record = explanation.plan
            geometry = open_task(task_of_plan(plan, record, allow_outside)).scene.geometry
            draw_top_view(geometry, record.trace, graph,
                          title=f"{record.task_name}, {record.planner}, seed {record.seed}")
    except MosaicError as exc:
        raise fail(exc) from None
    if as_json:
        print_json(explanation.to_json())
    else:
        for line in render_explanation(explanation, calls=calls):
            say(line)
    if graph is not None:
        say(f"wrote {graph}", error=as_json)
