"""The goal-conditioned diffusion push policy (after Chi et al. 2024), in torch.

Contract (as diffusion_policy's low-dim policies): ``predict_action(obs)`` returns
``{"action": chunk}``, ``reset()``, ``set_normalizer()``.

* Observation: the last ``obs_horizon`` (2) observations of the table plane (see
  ``_private.observation``: plate, target, pusher), world frame.
* Action: a chunk of ``action_horizon`` (8) future pusher positions at 10 Hz, world
  x-y; the executor runs the first ``action_exec`` (4) and asks again.
* Frame: both are expressed in the *contact frame* before the network sees them:
  origin at the plate centre, x from the pusher to the plate centre. Pushing on a
  table is invariant to where and in which direction it happens, so the network
  need not learn that from a few hundred demonstrations. The frame is well defined
  because the pusher never reaches the plate centre.
* Denoiser: an MLP of FiLM-conditioned residual blocks (condition: the normalised
  features and a sinusoidal step embedding), predicting the noise.
* Diffusion: DDPM training over ``train_steps`` (100) with the squared-cosine
  schedule; deterministic DDIM sampling over ``sample_steps`` (10).

The normaliser is a module whose buffers are saved with the weights, and a
checkpoint carries the config that built it; ``load_policy`` uses
``torch.load(weights_only=True)``.
"""

from __future__ import annotations

import math
import pickletools
import warnings
import zipfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import Tensor, nn

from mosaic_spec.errors import CheckpointError
from mosaic_spec.geometry import FloatArray
from mosaic_spec.profiling import phase

__all__ = ["DiffusionController", "DiffusionPolicy", "Normalizer", "PolicyConfig",
           "check_checkpoint", "contact_frame", "load_policy", "save_policy"]

FEATURE_DIM = 10
CHECKPOINT_FORMAT = 1


@dataclass(frozen=True)
class PolicyConfig:
    """The shape of the policy network and its diffusion process.

    Attributes:
        obs_horizon: Observations per decision (2, as in the paper's low-dim policies).
        action_horizon: Pusher positions per chunk (0.8 s at 10 Hz).
        action_exec: Positions executed before the policy is asked again.
        hidden: Width of the MLP (192 x 3 blocks: 0.5 M parameters, a 2 MB checkpoint, and
            a chunk in about 6 ms on one CPU thread; 256 x 4 took 7-21 ms).
        blocks: FiLM residual blocks.
        step_embedding: Width of the sinusoidal step embedding.
        train_steps: DDPM noise levels during training.
        sample_steps: DDIM steps at inference (about 10 keeps a chunk under 20 ms on CPU).
    """

    obs_horizon: int = 2
    action_horizon: int = 8
    action_exec: int = 4
    hidden: int = 192
    blocks: int = 3
    step_embedding: int = 64
    train_steps: int = 100
    sample_steps: int = 10


def contact_frame(obs: Tensor) -> tuple[Tensor, Tensor, Tensor]:
    """Features in the contact frame, and the frame itself.

    Args:
        obs: Observation histories, shape (B, 2, 10), world frame, oldest first.

    Returns:
        ``(features (B, FEATURE_DIM), origin (B, 2), rotation (B, 2, 2))``; a world
        point ``p`` is ``rotation @ (p - origin)`` in the frame.
    """
    now, before = obs[:, -1], obs[:, 0]
    origin = now[:, 0:2]
    axis = origin - now[:, 8:10]
    axis = axis / axis.norm(dim=-1, keepdim=True).clamp_min(1e-6)
    rotation = torch.stack([axis, torch.stack([-axis[:, 1], axis[:, 0]], -1)], 1)

    def local(p: Tensor) -> Tensor:
        return torch.einsum("bij,bj->bi", rotation, p - origin)

    target = local(now[:, 4:6])
    # Yaw of the target relative to the plate: cos(a - b), sin(a - b).
    cos_rel = now[:, 6] * now[:, 2] + now[:, 7] * now[:, 3]
    sin_rel = now[:, 7] * now[:, 2] - now[:, 6] * now[:, 3]
    # The pusher lies on the frame's -x axis by construction: only its distance is kept.
    features = torch.cat([target, target.norm(dim=-1, keepdim=True),
                          (now[:, 8:10] - origin).norm(dim=-1, keepdim=True),
                          local(before[:, 0:2]), local(before[:, 8:10]),
                          cos_rel[:, None], sin_rel[:, None]], -1)
    return features, origin, rotation


class Normalizer(nn.Module):
    """Z-scores per feature and per (chunk step, axis) of actions; the statistics are buffers.

    Actions get statistics per chunk step because their spread grows along the chunk
    (measured: 0.6 mm at the first step of a push, 1 cm at the eighth).
    """

    feature_mean: Tensor
    feature_std: Tensor
    action_mean: Tensor
    action_std: Tensor

    def __init__(self, feature_dim: int = FEATURE_DIM, horizon: int = 8) -> None:
        super().__init__()
        self.register_buffer("feature_mean", torch.zeros(feature_dim))
        self.register_buffer("feature_std", torch.ones(feature_dim))
        self.register_buffer("action_mean", torch.zeros(horizon, 2))
        self.register_buffer("action_std", torch.ones(horizon, 2))

    def fit(self, features: Tensor, actions: Tensor) -> None:
        """Set the statistics from training features (N, F) and actions (N, H, 2)."""
        self.feature_mean.copy_(features.mean(0))
        self.feature_std.copy_(features.std(0).clamp_min(1e-4))
        self.action_mean.copy_(actions.mean(0))
        self.action_std.copy_(actions.std(0).clamp_min(1e-4))

    def features(self, x: Tensor) -> Tensor:
        return (x - self.feature_mean) / self.feature_std

    def actions(self, a: Tensor) -> Tensor:
        return (a - self.action_mean) / self.action_std

    def unactions(self, a: Tensor) -> Tensor:
        return a * self.action_std + self.action_mean

    def to_json(self) -> dict[str, Any]:
        """The statistics as (nested) lists, for the metadata file."""
        return {name: buf.tolist() for name, buf in self.named_buffers()}


class _FilmBlock(nn.Module):
    def __init__(self, width: int, cond: int) -> None:
        super().__init__()
        self.norm = nn.LayerNorm(width)
        self.film = nn.Linear(cond, 2 * width)
        self.mlp = nn.Sequential(nn.Linear(width, width), nn.Mish(), nn.Linear(width, width))

    def forward(self, h: Tensor, c: Tensor) -> Tensor:
        scale, shift = self.film(c).chunk(2, dim=-1)
        return h + self.mlp(self.norm(h) * (1 + scale) + shift)


def _step_embedding(k: Tensor, dim: int) -> Tensor:
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32) / half)
    angles = k.float()[:, None] * freqs[None, :]
    return torch.cat([angles.sin(), angles.cos()], -1)


def _cosine_alphas_cumprod(steps: int, s: float = 0.008) -> Tensor:
    """Squared-cosine schedule (Nichol and Dhariwal), betas capped at 0.999."""
    t = torch.linspace(0, steps, steps + 1, dtype=torch.float64) / steps
    f = torch.cos((t + s) / (1 + s) * math.pi / 2) ** 2
    betas = (1 - f[1:] / f[:-1]).clamp(max=0.999)
    return torch.cumprod(1 - betas, 0).float()


class DiffusionPolicy(nn.Module):
    """Denoiser, normaliser and noise schedule of the push policy.

    Args:
        config: Network and diffusion settings.
    """

    alphas_cumprod: Tensor

    def __init__(self, config: PolicyConfig = PolicyConfig()) -> None:
        super().__init__()
        self.config = config
        self.normalizer = Normalizer(FEATURE_DIM, config.action_horizon)
        action_dim = 2 * config.action_horizon
        cond = FEATURE_DIM + config.step_embedding
        self.cond = nn.Sequential(nn.Linear(cond, config.hidden), nn.Mish(),
                                  nn.Linear(config.hidden, config.hidden))
        self.inp = nn.Linear(action_dim, config.hidden)
        self.body = nn.ModuleList(_FilmBlock(config.hidden, config.hidden)
                                  for _ in range(config.blocks))
        self.out = nn.Sequential(nn.LayerNorm(config.hidden), nn.Linear(config.hidden, action_dim))
        self.register_buffer("alphas_cumprod", _cosine_alphas_cumprod(config.train_steps))

    def set_normalizer(self, normalizer: Normalizer) -> None:
        """Take over fitted statistics."""
        self.normalizer.load_state_dict(normalizer.state_dict())

    def reset(self) -> None:
        """The policy keeps no state between calls."""

    def denoise(self, noisy: Tensor, k: Tensor, features: Tensor) -> Tensor:
        """Predicted noise of normalised action chunks (B, H, 2) at noise levels ``k`` (B,)."""
        c = self.cond(torch.cat([features, _step_embedding(k, self.config.step_embedding)], -1))
        h = self.inp(noisy.flatten(1))
        for block in self.body:
            h = block(h, c)
        return self.out(h).view_as(noisy)

    def encode(self, obs: Tensor, actions: Tensor | None = None
               ) -> tuple[Tensor, Tensor | None, Tensor, Tensor]:
        """Normalised features, and normalised actions in the contact frame (if given)."""
        features, origin, rotation = contact_frame(obs)
        local = None
        if actions is not None:
            local = torch.einsum("bij,bhj->bhi", rotation, actions - origin[:, None, :])
            local = self.normalizer.actions(local)
        return self.normalizer.features(features), local, origin, rotation

    def loss(self, obs: Tensor, actions: Tensor, generator: torch.Generator) -> Tensor:
        """DDPM noise-prediction loss of world-frame chunks (B, H, 2) given histories (B, 2, 10)."""
        features, target, _, _ = self.encode(obs, actions)
        assert target is not None
        batch = obs.shape[0]
        k = torch.randint(0, self.config.train_steps, (batch,), generator=generator)
        noise = torch.randn(target.shape, generator=generator)
        a_bar = self.alphas_cumprod[k][:, None, None]
        noisy = a_bar.sqrt() * target + (1 - a_bar).sqrt() * noise
        return nn.functional.mse_loss(self.denoise(noisy, k, features), noise)

    @torch.inference_mode()
    def predict_action(self, obs: Tensor | FloatArray,
                       generator: torch.Generator | None = None) -> dict[str, Tensor]:
        """Sample action chunks by DDIM (deterministic given the initial noise).

        Args:
            obs: Observation histories, shape (B, 2, 10) or (2, 10), world frame.
            generator: Source of the initial noise.

        Returns:
            ``{"action": (B, H, 2)}`` pusher positions, world frame, metres.
        """
        x = torch.as_tensor(np.asarray(obs, dtype=np.float32) if not isinstance(obs, Tensor)
                            else obs, dtype=torch.float32)
        if x.ndim == 2:
            x = x[None]
        features, _, origin, rotation = self.encode(x)
        shape = (x.shape[0], self.config.action_horizon, 2)
        sample = torch.randn(shape, generator=generator)
        steps = self.config.train_steps
        levels = torch.linspace(steps - 1, 0, self.config.sample_steps).round().long()
        for i, k in enumerate(levels):
            a_bar = self.alphas_cumprod[k]
            a_prev = (self.alphas_cumprod[levels[i + 1]] if i + 1 < len(levels)
                      else torch.tensor(1.0))
            eps = self.denoise(sample, k.repeat(shape[0]), features)
            x0 = ((sample - (1 - a_bar).sqrt() * eps) / a_bar.sqrt()).clamp(-5.0, 5.0)
            sample = a_prev.sqrt() * x0 + (1 - a_prev).sqrt() * eps
        local = self.normalizer.unactions(sample)
        world = torch.einsum("bji,bhj->bhi", rotation, local) + origin[:, None, :]
        return {"action": world}


def save_policy(policy: DiffusionPolicy, path: Path, extra: dict[str, Any] | None = None) -> None:
    """Write weights, buffers and config; loadable with ``torch.load(weights_only=True)``."""
    state = {k: v.detach().clone() for k, v in policy.state_dict().items()}
    torch.save({"format": CHECKPOINT_FORMAT, "config": asdict(policy.config),
                "state_dict": state, "extra": dict(extra or {})}, path)


def _refused(path: Path, problem: str, code: str = "bad_checkpoint") -> CheckpointError:
    return CheckpointError(
        f"{path}: {problem}; make a good one with `mosaic train push --checkpoint {path}`",
        code=code)


def _pickled_globals(path: Path) -> list[str]:
    """The Python objects a pickle (bare, or a torch zip's ``data.pkl``) asks for, read
    statically from its opcodes: nothing in it is run."""
    try:
        if zipfile.is_zipfile(path):
            with zipfile.ZipFile(path) as archive:
                name = next((n for n in archive.namelist() if n.endswith("data.pkl")), None)
                raw = archive.read(name) if name else b""
        else:
            raw = path.read_bytes()
        names: list[str] = []
        strings: list[str] = []
        for opcode, arg, _ in pickletools.genops(raw):
            if opcode.name in ("GLOBAL", "INST") and isinstance(arg, str):
                names.append(arg.replace(" ", "."))
            elif opcode.name == "STACK_GLOBAL" and len(strings) >= 2:
                names.append(f"{strings[-2]}.{strings[-1]}")
            elif isinstance(arg, str):
                strings.append(arg)
        return names
    except Exception:  # not a pickle at all: nothing it could ask for
        return []


def _why_unreadable(path: Path, error: Exception) -> str:
    """What torch's refusal means, in our words; torch's own text ends with advice to
    switch the safe loader off, which must never be passed on."""
    foreign = [n for n in _pickled_globals(path)
               if not n.startswith(("torch.", "collections.OrderedDict", "_codecs."))]
    if foreign:
        return (f"it holds Python objects besides tensors and plain data (it asks for "
                f"{foreign[0]}), so it was not written by `mosaic train push`; it was "
                "refused without running it")
    return f"torch cannot read it as a checkpoint ({type(error).__name__})"


def load_policy(path: Path) -> DiffusionPolicy:
    """Read a checkpoint written by :func:`save_policy` (tensors and plain data only).

    The file is read with ``torch.load(weights_only=True)``: a pickle that asks for any
    other Python object is refused without running it.

    Raises:
        CheckpointError: One line naming the file, what is wrong with it (missing, not a
            checkpoint, holding other objects, another format, weights that do not fit
            its config) and how to make a good one.
    """
    if not path.is_file():
        raise _refused(path, "no checkpoint file there", "checkpoint_not_found")
    try:
        with warnings.catch_warnings():  # torch warns about pickle protocols on stderr
            warnings.simplefilter("ignore")
            data = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises many types here; each means "not loadable"
        raise _refused(path, _why_unreadable(path, error)) from error
    if not isinstance(data, dict) or data.get("format") != CHECKPOINT_FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise _refused(path, f"not a push-policy checkpoint of format {CHECKPOINT_FORMAT} "
                       f"(found {found!r})", "unknown_checkpoint_format")
    try:
        policy = DiffusionPolicy(PolicyConfig(**data["config"]))
        policy.load_state_dict(data["state_dict"])
    except (KeyError, TypeError, ValueError, RuntimeError) as error:
        detail = " ".join(str(error).split())[:200]
        raise _refused(path, f"its weights do not match the policy its config describes "
                       f"({type(error).__name__}: {detail})", "checkpoint_mismatch") from error
    policy.eval()
    return policy


def check_checkpoint(path: Path) -> None:
    """Load a checkpoint as the push skill will, for ``mosaic validate``.

    Raises:
        CheckpointError: As :func:`load_policy`.
    """
    load_policy(path)


class DiffusionController:
    """The policy as a push controller: predicts a chunk, hands out its first ``action_exec``.

    Args:
        policy: A trained policy.
    """

    def __init__(self, policy: DiffusionPolicy) -> None:
        self.policy = policy
        self.generator = torch.Generator().manual_seed(0)
        # One intra-op thread: the policy's matrices are a few hundred wide, too small to
        # split, and torch's OpenMP workers spin after every product, taking the second
        # core from the simulation and from other workers (measured: a push call's policy
        # share fell from 18 % of its samples to a few, and the physics ran faster beside
        # it). One thread also makes the sampled chunks independent of the machine's cores.
        torch.set_num_threads(1)
        # The first call pays torch's one-off set-up (measured 80 ms); not the first push's.
        policy.predict_action(torch.zeros(1, policy.config.obs_horizon, 10), self.generator)

    def reset(self, rng: np.random.Generator) -> None:
        """Seed the sampling noise from ``rng``."""
        self.generator.manual_seed(int(rng.integers(2**62)))
        self.policy.reset()

    def act(self, history: FloatArray) -> FloatArray:
        """The next ``action_exec`` pusher positions, world x-y, shape (k, 2)."""
        with phase("policy"):
            chunk = self.policy.predict_action(history, self.generator)["action"][0]
        return chunk[: self.policy.config.action_exec].numpy().astype(float)
