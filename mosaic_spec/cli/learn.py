"""``mosaic train push`` and ``mosaic eval push``: the learned push skill.

The commands only parse and render; the pipelines are
:func:`mosaic_spec.skills.push.train.train_push` and
:func:`mosaic_spec.skills.push.evaluate.evaluate_push`, which import torch when
they run, so ``--help`` does not.
"""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from mosaic_spec.cli._common import FormatOption, OutputFormat, err, fail, print_json, say
from mosaic_spec.errors import MosaicError

__all__ = ["PushPolicy", "eval_app", "eval_push_command", "train_app", "train_push_command"]

train_app = typer.Typer(help="Train learned skills.", no_args_is_help=True)
eval_app = typer.Typer(help="Evaluate learned skills.", no_args_is_help=True)


class PushPolicy(StrEnum):
    """Who pushes in ``mosaic eval push``."""

    diffusion = "diffusion"
    scripted = "scripted"


def _push_progress(bar: Any) -> Any:
    """``progress(phase, done, total, note)`` drawing one bar per phase."""
    jobs: dict[str, Any] = {}

    def update(phase: str, done: int, total: int, note: str) -> None:
        if phase not in jobs:
            jobs[phase] = bar.add_task(phase, total=total)
        bar.update(jobs[phase], completed=done, total=total, description=f"{phase}: {note}")

    return update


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
        "mosaic_spec/data/skills/push_policy.pt"),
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
        with Progress(console=err) as bar:
            metadata = train_push(options, progress=_push_progress(bar))
    except MosaicError as exc:
        raise fail(exc) from None
    if output is OutputFormat.json:
        print_json(metadata)
        return
    figures, data = metadata["figures"], metadata["data"]
    say(f"wrote {checkpoint} and {checkpoint.with_suffix('.json')}")
    say(f"demonstrations: {data['episodes_kept']} episodes, {data['samples']} samples, "
        f"{data['generation_s']:.0f} s to generate")
    say(f"training: {figures['training_s']:.0f} s, final loss "
        f"{figures['train_loss_final']:.4f}, validation loss "
        f"{figures.get('val_loss', float('nan')):.4f}")
    if "eval" in figures:
        say(_push_eval_text(figures["eval"], "diffusion"))


@eval_app.command("push")
def eval_push_command(
    pairs: Annotated[int, typer.Option(help="Held-out start/target pairs.", min=1)] = 50,
    seed: Annotated[int, typer.Option(help="Which held-out pairs.")] = 0,
    policy: Annotated[PushPolicy, typer.Option(help="The learned policy or the scripted "
                                               "expert.")] = PushPolicy.diffusion,
    checkpoint: Annotated[Path, typer.Option(help="The diffusion policy's checkpoint.")] = Path(
        "mosaic_spec/data/skills/push_policy.pt"),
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
    from mosaic_spec.skills.push.evaluate import EvalConfig, evaluate_push

    if policy is PushPolicy.diffusion and not checkpoint.exists():
        say(f"no checkpoint at {checkpoint}; train one with `mosaic train push`", error=True)
        raise typer.Exit(2)
    config = EvalConfig(pairs=pairs, seed=seed, approach=approach,
                        data=replace(DatasetConfig(), task=str(task)))
    try:
        with Progress(console=err, transient=True) as bar:
            update = _push_progress(bar)
            metrics = evaluate_push(
                config, "scripted" if policy is PushPolicy.scripted else "diffusion",
                checkpoint, threads=threads,
                progress=lambda done, n, note: update("pushes", done, n, note))
    except MosaicError as exc:
        raise fail(exc) from None
    if output is OutputFormat.json:
        print_json(metrics)
        return
    say(_push_eval_text(metrics, policy.value))
