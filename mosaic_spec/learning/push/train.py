"""``mosaic train push``: demonstrations, then DDPM training, then checkpoint and metadata.

:func:`train_push` runs the whole pipeline; both halves resume after an
interruption (the demonstrations episode by episode, the training from a state
saved every ``save_every`` steps beside the data). The checkpoint holds weights,
normaliser buffers and the policy config only, and loads with
``torch.load(weights_only=True)``; the metadata JSON beside it holds the
normalisation, every config, the data hash, timings and evaluation figures.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mosaic_spec.learning.push.dataset import DatasetConfig, generate, load_dataset
from mosaic_spec.learning.push.policy import (
    DiffusionPolicy,
    PolicyConfig,
    contact_frame,
    save_policy,
)

__all__ = ["TrainConfig", "TrainPushOptions", "build_samples", "train", "train_push"]

StepProgress = Callable[[str, int, int, str], None]
"""``progress(phase, done, total, note)``; phase is "data", "train" or "eval"."""


@dataclass(frozen=True)
class TrainConfig:
    """Optimisation settings.

    Attributes:
        steps: Gradient steps.
        batch_size: Samples per step.
        lr: Peak AdamW learning rate (cosine decay after a linear warm-up).
        warmup_steps: Warm-up steps.
        weight_decay: AdamW weight decay.
        ema_decay: Decay of the weight average that is shipped (as diffusion_policy does).
        val_fraction: Share of episodes held out for the validation figures.
        seed: Seed of batches, noise and initial weights.
        save_every: Steps between resumable training states.
        policy: The network and diffusion settings.
    """

    steps: int = 20000
    batch_size: int = 256
    lr: float = 1e-3
    warmup_steps: int = 500
    weight_decay: float = 1e-6
    ema_decay: float = 0.999
    val_fraction: float = 0.1
    seed: int = 0
    save_every: int = 2000
    policy: PolicyConfig = field(default_factory=PolicyConfig)


def build_samples(arrays: dict[str, np.ndarray], config: PolicyConfig,
                  episodes: np.ndarray | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Training pairs: observation histories (N, 2, 10) and action chunks (N, H, 2).

    At tick t the history is (obs[t-1], obs[t]) (obs[t] twice at t = 0) and the chunk
    is actions[t : t + H], repeating the last action past the episode's end.
    """
    ends = np.asarray(arrays["episode_ends"])
    begins = np.concatenate([[0], ends[:-1]])
    chosen = np.arange(len(ends)) if episodes is None else episodes
    hist, chunks = [], []
    for e in chosen:
        b, n = int(begins[e]), int(ends[e] - begins[e])
        t = np.arange(n)
        prev = np.maximum(t - config.obs_horizon + 1 + np.arange(config.obs_horizon)[:, None],
                          0).T
        hist.append(arrays["obs"][b + prev])
        ahead = np.minimum(t[:, None] + np.arange(config.action_horizon), n - 1)
        chunks.append(arrays["actions"][b + ahead])
    return (torch.as_tensor(np.concatenate(hist), dtype=torch.float32),
            torch.as_tensor(np.concatenate(chunks), dtype=torch.float32))


def _split(n_episodes: int, fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    order = np.random.default_rng([seed, 1]).permutation(n_episodes)
    n_val = max(1, round(fraction * n_episodes)) if n_episodes > 1 else 0
    return np.sort(order[n_val:]), np.sort(order[:n_val])


@torch.no_grad()
def _figures(policy: DiffusionPolicy, obs: torch.Tensor, actions: torch.Tensor,
             seed: int) -> dict[str, float]:
    """Validation loss, and the error of sampled chunks against the expert's, metres."""
    if len(obs) == 0:
        return {}
    g = torch.Generator().manual_seed(seed)
    losses = [float(policy.loss(obs[i:i + 1024], actions[i:i + 1024], g))
              for i in range(0, len(obs), 1024)]
    pick = torch.randperm(len(obs), generator=g)[:512]
    sampled = policy.predict_action(obs[pick], g)["action"]
    k = policy.config.action_exec
    error = (sampled[:, :k] - actions[pick, :k]).norm(dim=-1)
    return {"val_loss": float(np.mean(losses)),
            "val_exec_error_mean_m": float(error.mean()),
            "val_exec_error_median_m": float(error.median())}


def train(data_path: Path, config: TrainConfig, state_path: Path | None = None, *,
          progress: StepProgress | None = None) -> tuple[DiffusionPolicy, dict[str, Any]]:
    """Train the policy on a dataset; the EMA policy and the figures.

    Args:
        data_path: ``push_demos.npz``.
        config: Optimisation settings.
        state_path: Where to save and resume the training state (None: no resuming).
        progress: Called every 100 steps.
    """
    arrays, meta = load_dataset(data_path)
    train_eps, val_eps = _split(len(arrays["episode_ends"]), config.val_fraction, config.seed)
    obs, actions = build_samples(arrays, config.policy, train_eps)
    val_obs, val_actions = build_samples(arrays, config.policy, val_eps)
    torch.manual_seed(config.seed)  # initial weights only; batches use their own generator
    policy = DiffusionPolicy(config.policy)
    features, origin, rotation = contact_frame(obs)
    local = torch.einsum("bij,bhj->bhi", rotation, actions - origin[:, None, :])
    policy.normalizer.fit(features, local)
    ema = DiffusionPolicy(config.policy)
    ema.load_state_dict(policy.state_dict())
    optimiser = torch.optim.AdamW(policy.parameters(), lr=config.lr,
                                  weight_decay=config.weight_decay)

    def schedule(step: int) -> float:
        if step < config.warmup_steps:
            return (step + 1) / config.warmup_steps
        s = (step - config.warmup_steps) / max(1, config.steps - config.warmup_steps)
        return 0.5 * (1 + math.cos(math.pi * min(1.0, s)))

    scheduler = torch.optim.lr_scheduler.LambdaLR(optimiser, schedule)
    generator = torch.Generator().manual_seed(config.seed)
    key = {"config": json.loads(json.dumps(asdict(config))), "data": meta["sha256"]}
    step, elapsed, history = 0, 0.0, []
    if state_path is not None and state_path.exists():
        saved = torch.load(state_path, map_location="cpu", weights_only=True)
        if json.loads(saved["key"]) == key:
            policy.load_state_dict(saved["policy"])
            ema.load_state_dict(saved["ema"])
            optimiser.load_state_dict(saved["optimiser"])
            scheduler.load_state_dict(saved["scheduler"])
            generator.set_state(saved["generator"])
            step, elapsed = int(saved["step"]), float(saved["elapsed"])
            history = [float(v) for v in saved["history"]]
    t0, running = time.perf_counter(), []
    policy.train()
    while step < config.steps:
        batch = torch.randint(0, len(obs), (config.batch_size,), generator=generator)
        loss = policy.loss(obs[batch], actions[batch], generator)
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        scheduler.step()
        with torch.no_grad():
            for p_ema, p in zip(ema.parameters(), policy.parameters(), strict=True):
                p_ema.lerp_(p, 1 - config.ema_decay)
        running.append(float(loss.detach()))
        step += 1
        if step % 100 == 0 or step == config.steps:
            history.append(float(np.mean(running)))
            running = []
            if progress is not None:
                progress("train", step, config.steps, f"loss {history[-1]:.4f}")
        if state_path is not None and (step % config.save_every == 0) and step < config.steps:
            torch.save({"key": json.dumps(key), "policy": policy.state_dict(),
                        "ema": ema.state_dict(), "optimiser": optimiser.state_dict(),
                        "scheduler": scheduler.state_dict(), "generator": generator.get_state(),
                        "step": step, "elapsed": elapsed + time.perf_counter() - t0,
                        "history": history}, state_path)
    ema.eval()
    figures = {"train_loss_final": history[-1] if history else math.nan,
               "train_loss_every_100_steps": [round(v, 5) for v in history],
               "training_s": round(elapsed + time.perf_counter() - t0, 1),
               "train_samples": len(obs), "val_samples": len(val_obs),
               **_figures(ema, val_obs, val_actions, config.seed)}
    return ema, figures


@dataclass(frozen=True)
class TrainPushOptions:
    """Everything ``mosaic train push`` does.

    Attributes:
        data: Dataset settings.
        train: Training settings.
        data_dir: Folder of the demonstrations and the resumable training state.
        checkpoint: Where the checkpoint goes; the metadata is the same name with .json.
        eval_pairs: Closed-loop pushes on held-out pairs after training (0: none).
        threads: torch CPU threads.
    """

    data: DatasetConfig = field(default_factory=DatasetConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    data_dir: Path = Path("out/push_data")
    checkpoint: Path = Path("mosaic_spec/data/skills/push_policy.pt")
    eval_pairs: int = 20
    threads: int = 1


def train_push(options: TrainPushOptions, *, progress: StepProgress | None = None
               ) -> dict[str, Any]:
    """Generate (or resume) demonstrations, train, evaluate, write checkpoint and metadata.

    Returns:
        The metadata written beside the checkpoint.
    """
    torch.set_num_threads(options.threads)
    t0 = time.perf_counter()
    data_path = generate(options.data, options.data_dir,
                         progress=None if progress is None
                         else (lambda d, n, note: progress("data", d, n, note)))
    _, data_meta = load_dataset(data_path)
    policy, figures = train(data_path, options.train, options.data_dir / "train_state.pt",
                            progress=progress)
    options.checkpoint.parent.mkdir(parents=True, exist_ok=True)
    save_policy(policy, options.checkpoint, {"data_sha256": data_meta["sha256"]})
    metadata: dict[str, Any] = {
        "checkpoint": options.checkpoint.name,
        "policy": asdict(options.train.policy),
        "normalizer": policy.normalizer.to_json(),
        "train": json.loads(json.dumps(asdict(replace(options.train)))),
        "data": {"path": str(data_path), "sha256": data_meta["sha256"],
                 "episodes_kept": data_meta["kept"], "samples": data_meta["samples"],
                 "expert_success_rate": data_meta["success_rate"],
                 "generation_s": data_meta["wall_time_s"], "config": data_meta["config"]},
        "figures": figures,
    }
    if options.eval_pairs > 0:
        from mosaic_spec.learning.push.evaluate import EvalConfig, EvalRunner
        from mosaic_spec.learning.push.policy import DiffusionController

        runner = EvalRunner(EvalConfig(pairs=options.eval_pairs, data=options.data))
        metadata["figures"]["eval"] = runner.run(
            DiffusionController(policy),
            progress=None if progress is None
            else (lambda d, n, note: progress("eval", d, n, note)))
    metadata["wall_time_s"] = round(time.perf_counter() - t0, 1)
    options.checkpoint.with_suffix(".json").write_text(json.dumps(metadata, indent=2) + "\n")
    return metadata
