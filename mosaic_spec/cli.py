"""The ``mosaic`` command line: a thin shell over the library.

Each command parses its arguments, calls one library function, renders the
result and turns a ``MosaicError`` into a message and an exit code:
0 ok, 1 invalid or unsolved, 2 usage error. Drake is imported inside the
commands that need it, so ``--help`` stays fast.
"""

from __future__ import annotations

import json
import signal
import sys
import threading
import time
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from mosaic_spec.errors import MosaicError

__all__ = ["app", "main"]

app = typer.Typer(
    name="mosaic",
    help="Skill-centric manipulation planning (MOSAIC) from YAML task specs, on Drake physics.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)
skills_app = typer.Typer(help="Inspect and benchmark skills.", no_args_is_help=True)
app.add_typer(skills_app, name="skills")
train_app = typer.Typer(help="Train learned skills.", no_args_is_help=True)
app.add_typer(train_app, name="train")
eval_app = typer.Typer(help="Evaluate learned skills.", no_args_is_help=True)
app.add_typer(eval_app, name="eval")

_out = Console(highlight=False, soft_wrap=True)
_err = Console(stderr=True, highlight=False, soft_wrap=True)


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


def _fail(error: MosaicError, code: int = 1) -> typer.Exit:
    for line in str(error).splitlines():
        _err.print(line, markup=False)
    return typer.Exit(code)


def _variables(items: list[str] | None) -> dict[str, str]:
    from mosaic_spec.spec.loader import parse_set_options

    return parse_set_options(items or [])


def _load(task: Path, items: list[str] | None, allow_outside: bool) -> Any:
    from mosaic_spec.spec.loader import load_task

    try:
        return load_task(task, variables=_variables(items), allow_outside=allow_outside)
    except MosaicError as exc:
        raise _fail(exc) from None


@app.command()
def validate(
    paths: Annotated[list[Path], typer.Argument(help="Task or library files, or folders.")],
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
    output: FormatOption = OutputFormat.text,
    no_scene: Annotated[
        bool, typer.Option("--no-scene", help="Only the schema checks; skip Drake.")
    ] = False,
) -> None:
    """Check task and skill-library files: schema first, then the compiled scene."""
    from mosaic_spec.validation import collect_task_files, validate_file

    missing = [p for p in paths if not p.exists()]
    if missing:
        _err.print(f"no such file or folder: {', '.join(map(str, missing))}", markup=False)
        raise typer.Exit(2)
    try:
        variables = _variables(set_)
    except MosaicError as exc:
        raise _fail(exc, 2) from None
    files = collect_task_files(paths)
    if not files:
        _err.print("no *.yaml, *.yml or *.yaml.j2 files found", markup=False)
        raise typer.Exit(2)
    reports = [validate_file(f, variables=variables, allow_outside=allow_outside,
                             scene_checks=not no_scene) for f in files]
    if output is OutputFormat.json:
        _out.print_json(json.dumps({"ok": all(r.ok for r in reports),
                                    "files": [r.to_json() for r in reports]}))
    else:
        for report in reports:
            if report.ok:
                _out.print(f"ok       {report.path} ({report.kind})", markup=False)
            for issue in report.issues:
                _err.print(str(issue), markup=False)
        bad = sum(not r.ok for r in reports)
        summary = f"{len(reports) - bad} valid, {bad} invalid"
        (_err if bad else _out).print(summary, markup=False)
    raise typer.Exit(0 if all(r.ok for r in reports) else 1)


@app.command()
def schema(
    out: Annotated[Path, typer.Option("--out", help="Folder to write the schemas into.")] = Path(
        "schemas"),
    check: Annotated[bool, typer.Option("--check", help="Fail if the files are stale.")] = False,
    reference: Annotated[
        Path | None, typer.Option("--reference", help="Also write the Markdown spec reference.")
    ] = None,
) -> None:
    """Write the JSON Schemas of tasks, skill libraries and plans."""
    from mosaic_spec.spec.reference import render_reference
    from mosaic_spec.spec.schema import render_schemas, write_schemas

    if check:
        wanted = {out / name: text for name, text in render_schemas().items()}
        if reference is not None:
            wanted[reference] = render_reference()
        stale = [str(path) for path, text in wanted.items()
                 if not path.exists() or path.read_text() != text]
        if stale:
            _err.print(f"stale: {', '.join(stale)}; run `mosaic schema --out {out}"
                       f"{' --reference ' + str(reference) if reference else ''}`",
                       markup=False)
            raise typer.Exit(1)
        _out.print(f"schemas in {out} are up to date", markup=False)
        return
    for path in write_schemas(out):
        _out.print(f"wrote {path}", markup=False)
    if reference is not None:
        reference.write_text(render_reference(), encoding="utf-8")
        _out.print(f"wrote {reference}", markup=False)


@app.command()
def show(
    task: Annotated[Path, typer.Argument(help="A task file.")],
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
    timing: Annotated[
        bool, typer.Option("--timing", help="Print how long loading and compiling take.")
    ] = False,
) -> None:
    """Print the compiled scene: bodies, joints, objects, regions and the goal."""
    t_start = time.perf_counter()
    loaded = _load(task, set_, allow_outside)
    t_loaded = time.perf_counter()
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.scene.describe import describe_scene

    t_import = time.perf_counter()
    try:
        scene = compile_scene(loaded)
    except MosaicError as exc:
        raise _fail(exc) from None
    t_compiled = time.perf_counter()
    _out.print(describe_scene(scene), markup=False)
    if timing:
        _out.print(
            f"timing: load {t_loaded - t_start:.3f} s, import pydrake "
            f"{t_import - t_loaded:.3f} s, compile {t_compiled - t_import:.3f} s, "
            f"total {t_compiled - t_start:.3f} s", markup=False)


@app.command()
def render(
    task: Annotated[Path, typer.Argument(help="A task file.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="HTML file to write.")] = Path(
        "scene.html"),
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
) -> None:
    """Write a standalone Meshcat HTML page of the start scene."""
    loaded = _load(task, set_, allow_outside)
    from mosaic_spec.viz.meshcat import render_start_html

    try:
        html = render_start_html(loaded)
    except MosaicError as exc:
        raise _fail(exc) from None
    output.write_text(html, encoding="utf-8")
    _out.print(f"wrote {output}", markup=False)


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
    return table


@app.command()
def solve(
    task: Annotated[Path, typer.Argument(help="A task file.")],
    seed: Annotated[int | None, typer.Option(help="Planner seed (default: the task's).")] = None,
    time_limit: Annotated[
        float | None, typer.Option("--time-limit", help="Wall-time limit, seconds.")] = None,
    workers: Annotated[int, typer.Option(help="Skill evaluations run at once.", min=1)] = 1,
    planner: Annotated[
        str | None, typer.Option("--planner", help="Planner algorithm (default: the task's).")
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", help="Plan file (JSON).")] = None,
    html: Annotated[
        Path | None, typer.Option("--html", help="Also write a Meshcat animation.")] = None,
    graph: Annotated[
        Path | None, typer.Option("--graph", help="Also draw the mosaic graph (PNG).")] = None,
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
    quiet: Annotated[bool, typer.Option("--quiet", help="No live progress.")] = False,
) -> None:
    """Plan a task with MOSAIC (or another planner) and write the verified plan."""
    from rich.live import Live

    from mosaic_spec.plan import plan_file_from
    from mosaic_spec.planners.problem import TaskRef
    from mosaic_spec.solving import SolveSettings
    from mosaic_spec.solving import solve as run_solve

    loaded = _load(task, set_, allow_outside)
    variables = _variables(set_)
    ref = TaskRef.of(task, variables, allow_outside)
    limit = time_limit or loaded.task.planner.time_limit_s
    out = out or Path("out") / f"{loaded.task.name}.plan.json"
    settings = SolveSettings(planner=planner, seed=seed, time_limit_s=time_limit,
                             workers=workers)
    live = None if quiet else Live(console=_err, refresh_per_second=4, transient=False)

    # Ctrl-C only sets a flag that the planner sees between skill calls: raised inside a
    # Drake simulation, the interrupt came back as a RuntimeError, which the rollout
    # reports as a diverged simulation, and the solve went on. A second Ctrl-C stops at once.
    stop = threading.Event()

    def on_interrupt(signum: int, frame: Any) -> None:
        if stop.is_set():
            raise KeyboardInterrupt
        stop.set()

    def show(snapshot: Any) -> None:
        if live is not None:
            live.update(_progress_table(snapshot, limit))
        if stop.is_set():
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, on_interrupt)
    try:
        if live is not None:
            live.start()
        result, used = run_solve(ref, settings, progress=show)
    except MosaicError as exc:
        raise _fail(exc) from None
    finally:
        signal.signal(signal.SIGINT, previous)
        if live is not None:
            live.stop()
    out.parent.mkdir(parents=True, exist_ok=True)
    plan = plan_file_from(result, task_path=task, task_name=loaded.task.name,
                          planner=used["planner"], seed=used["seed"], variables=variables,
                          relative_to=out.parent)
    out.write_text(plan.model_dump_json(indent=1), encoding="utf-8")
    stats = result.stats
    _out.print(f"{'solved' if result.solved else 'not solved'} ({result.message}) in "
               f"{stats.wall_time_s:.1f} s, {stats.evaluations} evaluations; wrote {out}",
               markup=False)
    if result.solved:
        _out.print("plan: " + " -> ".join(s.skill for s in result.steps) +
                   f"  (cost {result.cost:.1f})", markup=False)
    if graph is not None:
        from mosaic_spec.planners.mosaic.graph import MosaicGraph

        if isinstance(result.graph, MosaicGraph):
            from mosaic_spec.viz.graph import draw_graph

            draw_graph(result.graph, graph, title=f"{loaded.task.name}, seed {used['seed']}")
            _out.print(f"wrote {graph}", markup=False)
        else:
            # Only MOSAIC builds a mosaic graph; the baselines' searches are not drawn.
            _err.print(f"--graph: planner '{used['planner']}' builds no mosaic graph; "
                       "nothing drawn", markup=False)
    if html is not None and result.solved and result.verification is not None:
        from mosaic_spec.viz.meshcat import animate_states_html

        v = result.verification
        html.write_text(animate_states_html(loaded, v.times, v.states), encoding="utf-8")
        _out.print(f"wrote {html}", markup=False)
    raise typer.Exit(0 if result.solved else 1)


@app.command()
def verify(plan: Annotated[Path, typer.Argument(help="A plan file from mosaic solve.")]) -> None:
    """Replay a plan open loop in a fresh simulation; exit 0 if the goal holds, 1 if not."""
    from mosaic_spec.solving import verify_plan

    try:
        record, verification = verify_plan(plan)
    except MosaicError as exc:
        raise _fail(exc) from None
    if not record.steps:
        _err.print(f"{plan}: the plan has no steps (solved: {record.solved}, "
                   f"{record.message})", markup=False)
        raise typer.Exit(1)
    if verification.ok:
        _out.print(f"ok: the goal holds after replaying {len(record.steps)} steps "
                   f"({' -> '.join(s.skill for s in record.steps)})", markup=False)
        raise typer.Exit(0)
    _err.print(f"failed: {verification.message}", markup=False)
    raise typer.Exit(1)


@app.command()
def replay(
    plan: Annotated[Path, typer.Argument(help="A plan file from mosaic solve.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="HTML file to write.")] = Path(
        "plan.html"),
) -> None:
    """Write a standalone Meshcat animation of a plan, simulated from its start state."""
    from mosaic_spec.solving import verify_plan
    from mosaic_spec.viz.meshcat import animate_states_html

    try:
        record, verification = verify_plan(plan)
        from mosaic_spec.planners.problem import open_world
        from mosaic_spec.solving import task_of_plan

        loaded = open_world(task_of_plan(plan, record)).loaded
    except MosaicError as exc:
        raise _fail(exc) from None
    html = animate_states_html(loaded, verification.times, verification.states)
    output.write_text(html, encoding="utf-8")
    _out.print(f"wrote {output} ({len(verification.states)} frames; goal "
               f"{'holds' if verification.ok else 'does not hold'})", markup=False)


class ExecutorKind(StrEnum):
    """Where ``mosaic bench`` runs its trials."""

    local = "local"
    ray = "ray"


@app.command()
def bench(
    tasks: Annotated[list[Path], typer.Argument(help="Task files to benchmark.")],
    planners: Annotated[str, typer.Option(
        "--planners", help="Comma-separated planner algorithms.")] = (
        "mosaic,roadmap,incremental_roadmap,options,cem"),
    trials: Annotated[int, typer.Option(help="Seeds per (task, planner).", min=1)] = 10,
    time_limit: Annotated[float, typer.Option(
        "--time-limit", help="Wall-time limit of each solve, seconds.", min=0.001)] = 120.0,
    out: Annotated[Path, typer.Option(
        "--out", help="Folder of raw.jsonl (resumable), runs.jsonl and the report.")] = Path(
        "out/bench"),
    workers: Annotated[int | None, typer.Option(
        help="Trials at once (local: 1 by default; ray: the cluster's CPUs).", min=1)] = None,
    executor: Annotated[ExecutorKind, typer.Option(
        help="local: a process pool on this machine; ray: actors on a Ray cluster.")] = (
        ExecutorKind.local),
    address: Annotated[str | None, typer.Option(
        help="Ray cluster address (e.g. auto); without it a local Ray is started.")] = None,
    seed_start: Annotated[int, typer.Option("--seed-start", help="First seed.", min=0)] = 0,
    max_evaluations: Annotated[int | None, typer.Option(
        "--max-evaluations", help="Also stop each solve after this many skill calls.",
        min=1)] = None,
    report_only: Annotated[bool, typer.Option(
        "--report-only", help="Rebuild the table and plots from raw.jsonl; run nothing.")] = (
        False),
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
) -> None:
    """Run every (task, planner, seed), resumably, and write a Table-1 report with plots."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    from mosaic_spec.bench.report import render_markdown, summarise, write_report
    from mosaic_spec.bench.sweep import (
        RAW_FILE,
        SweepSettings,
        make_sweep_executor,
        pending_trials,
        plan_trials,
        run_sweep,
        select_records,
    )
    from mosaic_spec.planners.problem import TaskRef

    names = [p.strip() for p in planners.split(",") if p.strip()]
    try:
        variables = _variables(set_)
    except MosaicError as exc:
        raise _fail(exc, 2) from None
    missing = [str(t) for t in tasks if not t.exists()]
    if missing:
        _err.print(f"no such task file: {', '.join(missing)}", markup=False)
        raise typer.Exit(2)
    settings = SweepSettings([TaskRef.of(t, variables, allow_outside) for t in tasks], out,
                             names, trials, time_limit, seed_start, max_evaluations)
    summary = None
    t_start = time.perf_counter()
    try:
        planned = plan_trials(settings)
    except MosaicError as exc:
        raise _fail(exc) from None
    if not report_only:
        try:
            todo = pending_trials(out, planned)
            refs = list(dict.fromkeys(t.task for t in todo))
            pool = make_sweep_executor(executor.value, workers, address, refs) if todo else None
        except MosaicError as exc:
            raise _fail(exc) from None
        columns = [TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn()]
        with Progress(*columns, console=_err, transient=False) as bar:
            job = bar.add_task(f"trials ({len(planned) - len(todo)} already done)",
                               total=len(todo))

            def advance(record: dict[str, Any]) -> None:
                outcome = ("solved" if record["success"] else
                           "crashed" if record.get("error") else "not solved")
                bar.update(job, advance=1, description=(
                    f"{record['task']} {record['planner']} seed {record['seed']}: {outcome}"))

            if pool is not None:
                with pool:
                    summary = run_sweep(settings, pool, trials=planned, on_record=advance,
                                        executor_name=executor.value, t_start=t_start)
    try:
        records = select_records(out, planned)
    except MosaicError as exc:
        raise _fail(exc) from None
    if summary is not None:
        _out.print(f"ran {summary.run} trials ({summary.skipped} already done, "
                   f"{summary.errors} crashed) in {summary.wall_s:.0f} s", markup=False)
    elif not report_only:
        _out.print(f"nothing to run: all {len(planned)} trials are in {out / RAW_FILE}",
                   markup=False)
    if records:
        written = write_report(out, records, names)
        _out.print(render_markdown(summarise(records, names)), markup=False)
        _out.print("wrote " + ", ".join(str(p) for p in written), markup=False)
    if summary is not None and summary.interrupted:
        why = summary.stopped or "interrupted"
        _err.print(f"{why}; run the same command again to resume", markup=False)
        raise typer.Exit(130)
    if not records:
        _err.print(f"none of these trials is in {out / RAW_FILE}", markup=False)
        raise typer.Exit(1)


@skills_app.command("list")
def skills_list(output: FormatOption = OutputFormat.text) -> None:
    """List the registered skill types, their roles and where they come from."""
    from mosaic_spec.registry import SKILLS

    rows: list[dict[str, Any]] = []
    for name in SKILLS.names():
        cls: Any = SKILLS.get(name)
        rows.append({"type": name, "roles": list(cls.supported_roles),
                     "origin": SKILLS.origin(name),
                     "summary": (cls.__doc__ or "").strip().splitlines()[0]})
    if output is OutputFormat.json:
        _out.print_json(json.dumps(rows))
        return
    from rich.table import Table

    table = Table("type", "roles", "from", "summary")
    for row in rows:
        table.add_row(str(row["type"]), ", ".join(row["roles"]), str(row["origin"]),
                      str(row["summary"]))
    _out.print(table)


@skills_app.command("bench")
def skills_bench(
    task: Annotated[Path, typer.Argument(help="A task file whose library is benchmarked.")],
    samples: Annotated[int, typer.Option("--samples", help="Calls per skill and role.",
                                         min=1)] = 10,
    seed: Annotated[int, typer.Option(help="Seed of every random choice.")] = 0,
    output: FormatOption = OutputFormat.text,
    set_: SetOption = None,
    allow_outside: AllowOutside = False,
) -> None:
    """Success rate, failure reasons and wall time per call of every skill, on real physics."""
    from rich.progress import Progress

    from mosaic_spec.bench.skills import bench_skills
    from mosaic_spec.planners.problem import TaskRef, open_world

    _load(task, set_, allow_outside)
    try:
        world = open_world(TaskRef.of(task, _variables(set_), allow_outside))
    except MosaicError as exc:
        raise _fail(exc) from None
    total = samples * sum(len(s.roles) for s in world.skills.values())
    with Progress(console=_err, transient=True) as bar:
        job = bar.add_task("skill calls", total=total)
        rows = bench_skills(world, samples, seed,
                            on_call=lambda name: bar.update(job, advance=1, description=name))
    data = [r.to_json() for r in rows]
    if output is OutputFormat.json:
        _out.print_json(json.dumps({"task": str(task), "samples": samples, "seed": seed,
                                    "skills": data}))
        return
    from rich.table import Table

    table = Table("skill", "role", "calls", "success", "wall median / p90 s",
                  "solve median / p90 s", "sim median / p90 s", "sim s per wall s",
                  "failure reasons", title=f"{task} ({samples} samples, seed {seed})")
    for r in data:
        table.add_row(r["skill"], r["role"], str(r["calls"]),
                      f"{r['success_rate']:.0%}" if r["success_rate"] is not None else "-",
                      f"{r['wall_s']['median']} / {r['wall_s']['p90']}",
                      f"{r['solve_s']['median']} / {r['solve_s']['p90']}",
                      f"{r['sim_s']['median']} / {r['sim_s']['p90']}",
                      str(r["real_time_factor"]),
                      ", ".join(f"{k} {v}" for k, v in r["failure_reasons"].items()) or "-")
    _out.print(table)


class PushPolicy(StrEnum):
    """Who pushes in ``mosaic eval push``."""

    diffusion = "diffusion"
    scripted = "scripted"


def _push_progress(bar: Any) -> Any:
    jobs: dict[str, Any] = {}

    def update(phase: str, done: int, total: int, note: str) -> None:
        if phase not in jobs:
            jobs[phase] = bar.add_task(phase, total=total)
        bar.update(jobs[phase], completed=done, total=total, description=f"{phase}: {note}")

    return update


@train_app.command("push")
def train_push_command(
    episodes: Annotated[int, typer.Option(help="Expert demonstrations to generate.",
                                          min=1)] = 500,
    seed: Annotated[int, typer.Option(help="Seed of the demonstrations and training.")] = 0,
    steps: Annotated[int, typer.Option(help="Gradient steps.", min=1)] = 20000,
    data_dir: Annotated[Path, typer.Option(
        "--data", help="Folder of the demonstrations and the resumable training state.")] = Path(
        "out/push_data"),
    checkpoint: Annotated[Path, typer.Option(
        help="Checkpoint to write; its metadata goes beside it as .json.")] = Path(
        "skills/push_policy.pt"),
    task: Annotated[Path, typer.Option(help="Task whose scene the demonstrations use.")] = Path(
        "tasks/plate_transport.yaml"),
    eval_pairs: Annotated[int, typer.Option(help="Closed-loop pushes on held-out pairs after "
                                            "training, for the metadata (0: none).",
                                            min=0)] = 20,
    threads: Annotated[int, typer.Option(help="torch CPU threads.", min=1)] = 1,
    output: FormatOption = OutputFormat.text,
) -> None:
    """Generate expert push demonstrations (resumable), train the diffusion policy, write it."""
    from dataclasses import replace

    from rich.progress import Progress

    from mosaic_spec.skills.push.dataset import DatasetConfig
    from mosaic_spec.skills.push.train import TrainConfig, TrainPushOptions, train_push

    options = TrainPushOptions(
        data=replace(DatasetConfig(), episodes=episodes, seed=seed, task=str(task)),
        train=replace(TrainConfig(), steps=steps, seed=seed), data_dir=data_dir,
        checkpoint=checkpoint, eval_pairs=eval_pairs, threads=threads)
    try:
        with Progress(console=_err) as bar:
            metadata = train_push(options, progress=_push_progress(bar))
    except MosaicError as exc:
        raise _fail(exc) from None
    if output is OutputFormat.json:
        _out.print_json(json.dumps(metadata))
        return
    figures, data = metadata["figures"], metadata["data"]
    _out.print(f"wrote {checkpoint} and {checkpoint.with_suffix('.json')}", markup=False)
    _out.print(f"demonstrations: {data['episodes_kept']} episodes, {data['samples']} samples, "
               f"{data['generation_s']:.0f} s to generate", markup=False)
    _out.print(f"training: {figures['training_s']:.0f} s, final loss "
               f"{figures['train_loss_final']:.4f}, validation loss "
               f"{figures.get('val_loss', float('nan')):.4f}", markup=False)
    if "eval" in figures:
        _out.print(_push_eval_text(figures["eval"], "diffusion"), markup=False)


def _push_eval_text(m: dict[str, Any], policy: str) -> str:
    e, inf, wall = m["final_error_m"], m["inference_ms_per_chunk"], m["wall_s_per_push"]
    hist = ", ".join(f"{k} {v}" for k, v in e["histogram"].items())
    fails = ", ".join(f"{k} {v}" for k, v in m["failures"].items()) or "none"
    return "\n".join([
        f"push eval: {policy} policy, {m['pairs']} held-out pairs (seed {m['seed']})",
        f"  success rate        {m['success_rate']:.0%}  ({m['criterion']})",
        f"  final error         mean {e['mean'] * 100:.1f} cm, median {e['median'] * 100:.1f} cm,"
        f" p90 {e['p90'] * 100:.1f} cm, max {e['max'] * 100:.1f} cm",
        f"  error histogram     {hist}",
        f"  orientation         tilt max {m['tilt_deg']['max']:.1f} deg; yaw error median "
        f"{m['yaw_error_deg']['median']:.0f} deg (axisymmetric plate: not controlled)",
        f"  inference / chunk   mean {inf.get('mean', 0):.1f} ms, p90 {inf.get('p90', 0):.1f} ms, "
        f"max {inf.get('max', 0):.1f} ms ({inf['calls']} calls)",
        f"  wall time / push    mean {wall['mean']:.2f} s, median {wall['median']:.2f} s, "
        f"max {wall['max']:.2f} s",
        f"  re-approaches       {m['reapproaches_per_push']:.2f} per push",
        f"  failures            {fails}",
    ])


@eval_app.command("push")
def eval_push_command(
    pairs: Annotated[int, typer.Option(help="Held-out start/target pairs.", min=1)] = 50,
    seed: Annotated[int, typer.Option(help="Which held-out pairs.")] = 0,
    policy: Annotated[PushPolicy, typer.Option(help="The learned policy or the scripted "
                                               "expert.")] = PushPolicy.diffusion,
    checkpoint: Annotated[Path, typer.Option(help="The diffusion policy's checkpoint.")] = Path(
        "skills/push_policy.pt"),
    task: Annotated[Path, typer.Option(help="Task whose scene is used.")] = Path(
        "tasks/plate_transport.yaml"),
    approach: Annotated[bool, typer.Option(
        help="Start at the robot's home and plan the approach, as the skill does.")] = False,
    threads: Annotated[int, typer.Option(help="torch CPU threads.", min=1)] = 1,
    output: FormatOption = OutputFormat.text,
) -> None:
    """Push plates to held-out targets in simulation: success, errors, inference and wall time."""
    from dataclasses import replace

    from rich.progress import Progress

    from mosaic_spec.skills.push.dataset import DatasetConfig
    from mosaic_spec.skills.push.evaluate import EvalConfig, EvalRunner

    if policy is PushPolicy.diffusion and not checkpoint.exists():
        _err.print(f"no checkpoint at {checkpoint}; train one with `mosaic train push`",
                   markup=False)
        raise typer.Exit(2)
    config = EvalConfig(pairs=pairs, seed=seed, approach=approach,
                        data=replace(DatasetConfig(), task=str(task)))
    try:
        runner = EvalRunner(config)
    except MosaicError as exc:
        raise _fail(exc) from None
    controller: Any
    if policy is PushPolicy.scripted:
        from mosaic_spec.skills.push.expert import ScriptedExpert

        controller = ScriptedExpert(config.data.expert, runner.executor.contact_distance)
    else:
        import torch

        from mosaic_spec.skills.push.policy import DiffusionController, load_policy

        torch.set_num_threads(threads)
        controller = DiffusionController(load_policy(checkpoint))
    with Progress(console=_err, transient=True) as bar:
        update = _push_progress(bar)
        metrics = runner.run(controller,
                             progress=lambda done, n, note: update("pushes", done, n, note))
    metrics = {"policy": policy.value, **metrics}
    if output is OutputFormat.json:
        _out.print_json(json.dumps(metrics))
        return
    _out.print(_push_eval_text(metrics, policy.value), markup=False)


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except MosaicError as exc:  # a library error that a command did not translate
        for line in str(exc).splitlines():
            _err.print(line, markup=False)
        sys.exit(1)
    except KeyboardInterrupt:
        _err.print("interrupted", markup=False)
        sys.exit(130)


if __name__ == "__main__":
    main()
