"""``mosaic train TYPE`` and ``mosaic eval TYPE``: skills that learn (``push``).

The commands only parse and render. The skill type's declaration names its learning
pipeline (:func:`mosaic_spec.learning.learning_of`), which imports torch when it
runs, so ``--help`` does not; a type that declares none is a usage error naming the
types that do.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from mosaic_spec.cli._common import FormatOption, OutputFormat, err, fail, print_json, say
from mosaic_spec.errors import MosaicError
from mosaic_spec.learning import EvalRequest, TrainRequest

__all__ = ["eval_command", "train_command"]

_TRAIN, _EVAL = TrainRequest(), EvalRequest()
SkillTypeArgument = Annotated[str, typer.Argument(
    help="The skill type to train (one whose declaration names a learning pipeline).",
    metavar="TYPE")]


def _phase_progress(bar: Any) -> Any:
    """``progress(phase, done, total, note)`` drawing one bar per phase."""
    jobs: dict[str, Any] = {}

    def update(phase: str, done: int, total: int, note: str) -> None:
        if phase not in jobs:
            jobs[phase] = bar.add_task(phase, total=total)
        bar.update(jobs[phase], completed=done, total=total, description=f"{phase}: {note}")

    return update


def _eval_text(m: dict[str, Any], policy: str) -> str:
    """An evaluation's metrics for people (the push pipeline's figures)."""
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


def _pipeline(skill_type: str) -> Any:
    from mosaic_spec.learning import learning_of

    try:
        return learning_of(skill_type)
    except MosaicError as exc:
        say(exc.message, error=True)
        raise typer.Exit(2) from None


def train_command(
    skill_type: SkillTypeArgument,
    episodes: Annotated[int, typer.Option(help="Expert demonstrations to generate.",
                                          min=1)] = _TRAIN.episodes,
    seed: Annotated[int, typer.Option(help="Seed of the demonstrations and training.")
                    ] = _TRAIN.seed,
    steps: Annotated[int, typer.Option(help="Gradient steps.", min=1)] = _TRAIN.steps,
    data_dir: Annotated[Path | None, typer.Option(
        "--data", help="Folder of the demonstrations and the resumable training state "
        "(push: out/push_data).")] = _TRAIN.data_dir,
    checkpoint: Annotated[Path | None, typer.Option(
        help="Checkpoint to write, its metadata beside it as .json (push: "
        "mosaic_spec/data/skills/push_policy.pt).")] = _TRAIN.checkpoint,
    task: Annotated[Path | None, typer.Option(
        help="Task whose scene the demonstrations use (push: tasks/plate_transport.yaml)."
    )] = _TRAIN.task,
    eval_pairs: Annotated[int, typer.Option(help="Closed-loop runs on held-out pairs after "
                                            "training, for the metadata (0: none).",
                                            min=0)] = _TRAIN.eval_pairs,
    threads: Annotated[int, typer.Option(help="torch CPU threads.", min=1)] = _TRAIN.threads,
    output: FormatOption = OutputFormat.text,
) -> None:
    """Generate expert demonstrations (resumable), train a skill's policy, write it."""
    from rich.progress import Progress

    pipeline = _pipeline(skill_type)
    request = TrainRequest(episodes, seed, steps, data_dir, checkpoint, task, eval_pairs,
                           threads)
    written = checkpoint or pipeline.default_checkpoint()
    try:
        with Progress(console=err) as bar:
            metadata = pipeline.train(request, progress=_phase_progress(bar))
    except MosaicError as exc:
        raise fail(exc) from None
    if output is OutputFormat.json:
        print_json(metadata)
        return
    figures, data = metadata["figures"], metadata["data"]
    say(f"wrote {written} and {written.with_suffix('.json')}")
    say(f"demonstrations: {data['episodes_kept']} episodes, {data['samples']} samples, "
        f"{data['generation_s']:.0f} s to generate")
    say(f"training: {figures['training_s']:.0f} s, final loss "
        f"{figures['train_loss_final']:.4f}, validation loss "
        f"{figures.get('val_loss', float('nan')):.4f}")
    if "eval" in figures:
        say(_eval_text(figures["eval"], pipeline.controllers[0]))


def eval_command(
    skill_type: SkillTypeArgument,
    pairs: Annotated[int, typer.Option(help="Held-out start/target pairs.", min=1)
                     ] = _EVAL.pairs,
    seed: Annotated[int, typer.Option(help="Which held-out pairs.")] = _EVAL.seed,
    policy: Annotated[str | None, typer.Option(
        help="Who acts: one of the pipeline's controllers, the learned one first (push: "
        "diffusion, scripted).")] = _EVAL.controller,
    checkpoint: Annotated[Path | None, typer.Option(
        help="The learned controller's checkpoint (push: "
        "mosaic_spec/data/skills/push_policy.pt).")] = _EVAL.checkpoint,
    task: Annotated[Path | None, typer.Option(help="Task whose scene is used.")] = _EVAL.task,
    approach: Annotated[bool, typer.Option(
        help="Start at the robot's home and plan the approach, as the skill does.")
    ] = _EVAL.approach,
    threads: Annotated[int, typer.Option(help="torch CPU threads.", min=1)] = _EVAL.threads,
    output: FormatOption = OutputFormat.text,
) -> None:
    """Run a skill's learned controller (or its expert) on held-out pairs in simulation."""
    from rich.progress import Progress

    pipeline = _pipeline(skill_type)
    controller = policy or pipeline.controllers[0]
    if controller not in pipeline.controllers:
        say(f"--policy: '{controller}' is not a controller of {skill_type}; valid: "
            f"{', '.join(pipeline.controllers)}", error=True)
        raise typer.Exit(2)
    path = checkpoint or pipeline.default_checkpoint()
    if controller == pipeline.controllers[0] and not path.exists():
        say(f"no checkpoint at {path}; train one with `mosaic train {skill_type}`", error=True)
        raise typer.Exit(2)
    request = EvalRequest(pairs, seed, controller, path, task, approach, threads)
    try:
        with Progress(console=err, transient=True) as bar:
            metrics = pipeline.evaluate(request, progress=_phase_progress(bar))
    except MosaicError as exc:
        raise fail(exc) from None
    if output is OutputFormat.json:
        print_json(metrics)
        return
    say(_eval_text(metrics, controller))
