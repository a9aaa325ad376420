"""Learning pipelines of trainable skills: demonstrations, training and evaluation.

A skill type is trainable when its declaration names a :class:`Trainable`
(``SkillDeclaration.learning``, a ``"module:attr"`` reference), so ``mosaic train``
and ``mosaic eval`` find it through the registry, not by name. Importing this package
(or a pipeline's ``policy`` module, which a checkpoint check loads) imports neither
pydrake nor torch; a pipeline imports what it needs when it runs.

The push pipeline is :mod:`mosaic_spec.learning.push`: the scripted expert, the
demonstrations it makes, the diffusion policy, its training and its evaluation.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from mosaic_spec.errors import PluginError
from mosaic_spec.registry import SKILLS

__all__ = ["EvalRequest", "PhaseProgress", "TrainRequest", "Trainable", "learning_of",
           "trainable_skills"]

PhaseProgress = Callable[[str, int, int, str], None]
"""``progress(phase, done, total, note)``: a pipeline's progress, one phase at a time."""


@dataclass(frozen=True)
class TrainRequest:
    """What ``mosaic train TYPE`` asks of a skill's pipeline; None means the pipeline's own
    default (the push pipeline's are in :class:`~mosaic_spec.learning.push.PushLearning`).

    Attributes:
        episodes: Expert demonstrations to generate.
        seed: Seed of the demonstrations and of training.
        steps: Gradient steps.
        data_dir: Folder of the demonstrations and the resumable training state.
        checkpoint: Checkpoint to write; its metadata goes beside it as ``.json``.
        task: Task whose scene the demonstrations use.
        eval_pairs: Closed-loop runs on held-out pairs after training, for the metadata.
        threads: torch CPU threads.
    """

    episodes: int = 500
    seed: int = 0
    steps: int = 20000
    data_dir: Path | None = None
    checkpoint: Path | None = None
    task: Path | None = None
    eval_pairs: int = 20
    threads: int = 1


@dataclass(frozen=True)
class EvalRequest:
    """What ``mosaic eval TYPE`` asks of a skill's pipeline (None: the pipeline's default).

    Attributes:
        pairs: Held-out start/target pairs.
        seed: Which held-out pairs.
        controller: Who acts, one of the pipeline's ``controllers`` (the first when None).
        checkpoint: The learned controller's checkpoint.
        task: Task whose scene is used.
        approach: Start at the robot's home and plan the approach, as the skill does.
        threads: torch CPU threads.
    """

    pairs: int = 50
    seed: int = 0
    controller: str | None = None
    checkpoint: Path | None = None
    task: Path | None = None
    approach: bool = False
    threads: int = 1


class Trainable(Protocol):
    """A skill type's learning pipeline, as ``mosaic train`` and ``mosaic eval`` see it."""

    controllers: tuple[str, ...]
    """Who can act in an evaluation; the first is the learned one."""

    def default_checkpoint(self) -> Path:
        """The checkpoint ``train`` writes and ``evaluate`` reads when none is given."""
        ...

    def train(self, request: TrainRequest, progress: PhaseProgress | None = None
              ) -> dict[str, Any]:
        """Make demonstrations, train, write the checkpoint; returns its metadata."""
        ...

    def evaluate(self, request: EvalRequest, progress: PhaseProgress | None = None
                 ) -> dict[str, Any]:
        """Run a controller on held-out pairs; returns the metrics."""
        ...


def trainable_skills() -> list[str]:
    """Every registered skill type whose declaration names a learning pipeline, sorted."""
    return [name for name in SKILLS.names() if SKILLS.declaration(name).learning]


def learning_of(skill_type: str) -> Trainable:
    """The learning pipeline a skill type declares.

    Raises:
        PluginError: The type is unknown, declares no pipeline (naming the ones that do),
            or its pipeline does not import.
    """
    reference = SKILLS.declaration(skill_type).learning
    if not reference:
        names = ", ".join(trainable_skills()) or "(none)"
        raise PluginError(f"skill type '{skill_type}' has no learning pipeline; trainable "
                          f"skill types: {names}", code="not_trainable")
    module, _, attr = reference.partition(":")
    try:
        found: Trainable = getattr(importlib.import_module(module), attr)
    except Exception as exc:
        raise PluginError(f"skill type '{skill_type}': its learning pipeline {reference} "
                          f"failed to import: {type(exc).__name__}: {exc}",
                          code="broken_plugin") from exc
    return found
