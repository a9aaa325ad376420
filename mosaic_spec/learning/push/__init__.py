"""The push skill's learning pipeline: the scripted expert, its demonstrations, the
diffusion policy, its training and its evaluation.

* ``expert``: the scripted MPC expert (a ``PushController``; also ``policy: scripted``).
* ``dataset``: resumable expert demonstrations on a task's scene.
* ``policy``: the goal-conditioned diffusion policy, its checkpoint format and check
  (torch only: importing it loads no Drake).
* ``train``, ``evaluate``: ``mosaic train push`` and ``mosaic eval push``.

:data:`PUSH_LEARNING` is what the push declaration names for ``mosaic train`` and
``mosaic eval``; importing this package imports none of the modules above.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from mosaic_spec.learning import EvalRequest, PhaseProgress, TrainRequest

__all__ = ["PUSH_LEARNING", "PushLearning"]


class PushLearning:
    """The push pipeline behind ``mosaic train push`` and ``mosaic eval push``.

    Attributes:
        checkpoint: The checkpoint written and read when a request names none (the one
            the shipped library loads).
        data_dir: Where demonstrations and the training state go when a request names none.
    """

    controllers: tuple[str, ...] = ("diffusion", "scripted")
    checkpoint: Path = Path("mosaic_spec/data/skills/push_policy.pt")
    data_dir: Path = Path("out/push_data")

    def default_checkpoint(self) -> Path:
        """The shipped library's checkpoint, relative to the repository."""
        return self.checkpoint

    def train(self, request: TrainRequest, progress: PhaseProgress | None = None
              ) -> dict[str, Any]:
        """Demonstrations (resumable), DDPM training, checkpoint and metadata."""
        from mosaic_spec.learning.push.dataset import DatasetConfig
        from mosaic_spec.learning.push.train import TrainConfig, TrainPushOptions, train_push

        data = replace(DatasetConfig(), episodes=request.episodes, seed=request.seed)
        if request.task is not None:
            data = replace(data, task=str(request.task))
        options = TrainPushOptions(
            data=data, train=replace(TrainConfig(), steps=request.steps, seed=request.seed),
            data_dir=request.data_dir or self.data_dir,
            checkpoint=request.checkpoint or self.checkpoint,
            eval_pairs=request.eval_pairs, threads=request.threads)
        return train_push(options, progress=progress)

    def evaluate(self, request: EvalRequest, progress: PhaseProgress | None = None
                 ) -> dict[str, Any]:
        """Closed-loop pushes on held-out pairs by the policy or the expert."""
        from mosaic_spec.learning.push.dataset import DatasetConfig
        from mosaic_spec.learning.push.evaluate import EvalConfig, evaluate_push

        data = DatasetConfig()
        if request.task is not None:
            data = replace(data, task=str(request.task))
        config = EvalConfig(pairs=request.pairs, seed=request.seed, approach=request.approach,
                            data=data)
        controller = request.controller or self.controllers[0]
        return evaluate_push(
            config, "scripted" if controller == "scripted" else "diffusion",
            request.checkpoint or self.checkpoint, threads=request.threads,
            progress=None if progress is None
            else (lambda done, n, note: progress("pushes", done, n, note)))


PUSH_LEARNING = PushLearning()
"""The push pipeline, as the ``push`` declaration names it."""
