"""``mosaic eval push``: closed-loop pushes on held-out start/target pairs.

The runner knows the environment; the policy does not (``run(policy) -> metrics``,
as diffusion_policy's env runners). Pair ``i`` of seed ``S`` is drawn from the
training distribution by a generator seeded ``[0xE7A1, S, i]``; demonstrations use
``[seed, i]``, a different seed sequence, so evaluation pairs are never training
pairs.

Success is a final plate position within ``position_tol_m`` (2 cm) of the target
and an orientation error within ``angle_tol_deg`` (10 degrees). The plate is
axisymmetric, so its orientation error is its tilt: a turn about its own axis
leaves the plate unchanged. The 10-degree criterion therefore holds trivially for a
plate that still lies flat; the yaw error is reported for information only.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from mosaic_spec.geometry import quat_from_rpy, rotation_from_quat, yaw_of
from mosaic_spec.learning.push.dataset import DatasetConfig, Progress
from mosaic_spec.sdk import SkillContext
from mosaic_spec.skills.push._private import PushController
from mosaic_spec.skills.push.executor import PushExecutor
from mosaic_spec.spec.loader import load_task

__all__ = ["EvalConfig", "EvalRunner", "PolicyKind", "evaluate_push", "summarise"]

_EVAL_STREAM = 0xE7A1

PolicyKind = Literal["diffusion", "scripted"]
"""Who pushes: the learned diffusion policy or the scripted MPC expert."""


@dataclass(frozen=True)
class EvalConfig:
    """What the evaluation runs.

    Attributes:
        pairs: Number of held-out start/target pairs.
        seed: Which held-out pairs.
        approach: Start the arm at the task's home and plan the approach, as the skill
            does, instead of at the first contact point (as the demonstrations do).
        position_tol_m: Success radius.
        angle_tol_deg: Success bound on the orientation error (the plate's tilt).
        data: Scene, distribution and execution settings of the demonstrations.
    """

    pairs: int = 50
    seed: int = 0
    approach: bool = False
    position_tol_m: float = 0.02
    angle_tol_deg: float = 10.0
    data: DatasetConfig = field(default_factory=DatasetConfig)


def _stats(values: list[float], scale: float = 1.0, digits: int = 4) -> dict[str, float]:
    if not values:
        return {}
    a = np.asarray(values, dtype=float) * scale
    return {"mean": round(float(a.mean()), digits), "median": round(float(np.median(a)), digits),
            "p90": round(float(np.percentile(a, 90)), digits),
            "max": round(float(a.max()), digits)}


class EvalRunner:
    """Runs a push controller on held-out pairs and measures it.

    Args:
        config: What to run.
        context: Services on the scene (built from ``config.data.task`` when omitted).
    """

    def __init__(self, config: EvalConfig, context: SkillContext | None = None) -> None:
        self.config = config
        self.context = context or SkillContext.for_task(load_task(config.data.task))
        d = config.data
        self.executor = PushExecutor(self.context, d.object, d.fixture, d.settings)

    def pair(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """Held-out pair ``index``: start and target, each ``[x, y, yaw]``."""
        rng = np.random.default_rng([_EVAL_STREAM, self.config.seed, index])
        return self.config.data.pairs.sample(self.executor.face, self.executor.radius, rng)

    def run(self, controller: PushController, *, progress: Progress | None = None
            ) -> dict[str, Any]:
        """Push every pair with ``controller``; the metrics (see :func:`summarise`)."""
        c, obj = self.config, self.config.data.object
        base = self.context.start_state()
        z = base.X_WO[obj][2]
        pushes: list[dict[str, Any]] = []
        for i in range(c.pairs):
            start, target = self.pair(i)
            X = np.array([start[0], start[1], z, *quat_from_rpy([0, 0, start[2]])])
            rng = np.random.default_rng([_EVAL_STREAM, c.seed, i, 1])
            t0 = time.perf_counter()
            out = self.executor.run(base.with_objects(**{obj: X}), target, controller, rng,
                                    approach=c.approach)
            wall = time.perf_counter() - t0
            end = out.end.X_WO[obj]
            error = float(np.linalg.norm(end[:2] - target[:2]))
            tilt = math.degrees(math.acos(float(np.clip(rotation_from_quat(end[3:])[2, 2],
                                                        -1, 1))))
            yaw = math.degrees(abs(math.remainder(yaw_of(end[3:]) - target[2], 2 * math.pi)))
            reason = out.reason or (out.rollout.reason if out.rollout is not None else None)
            ok = (reason is None and error <= c.position_tol_m and tilt <= c.angle_tol_deg)
            pushes.append({
                "start": [round(float(v), 4) for v in start],
                "target": [round(float(v), 4) for v in target],
                "initial_distance_m": round(float(np.linalg.norm(target[:2] - start[:2])), 4),
                "final_error_m": round(error, 4), "tilt_deg": round(tilt, 2),
                "yaw_error_deg": round(yaw, 1), "success": ok,
                "reason": None if reason is None else str(reason),
                "message": out.message or (out.rollout.message if out.rollout else ""),
                "ticks": len(out.actions), "reapproaches": out.reapproaches,
                "inference_s": [round(v, 5) for v in out.inference_s],
                "wall_s": round(wall, 3),
                "sim_s": round(out.rollout.sim_time_s, 2) if out.rollout else 0.0,
            })
            if progress is not None:
                done = sum(p["success"] for p in pushes)
                progress(i + 1, c.pairs, f"{done} of {i + 1} within tolerance")
        return summarise(pushes, c)


def evaluate_push(config: EvalConfig, policy: PolicyKind = "diffusion",
                  checkpoint: Path = Path("mosaic_spec/data/skills/push_policy.pt"), *,
                  threads: int = 1,
                  progress: Progress | None = None) -> dict[str, Any]:
    """Evaluate a push controller on held-out pairs (``mosaic eval push``).

    Args:
        config: What to run.
        policy: The learned policy (loaded from ``checkpoint``) or the scripted expert.
        checkpoint: The diffusion policy's checkpoint.
        threads: torch CPU threads (diffusion only).
        progress: Called after each push.

    Returns:
        The metrics of :func:`summarise`, with ``policy`` first.

    Raises:
        MosaicError: If the task's scene does not build or the checkpoint is not a
            push-policy checkpoint.
    """
    runner = EvalRunner(config)
    controller: PushController
    if policy == "scripted":
        from mosaic_spec.learning.push.expert import ScriptedExpert

        controller = ScriptedExpert(config.data.expert,
                                    contact_distance_m=runner.executor.contact_distance)
    else:
        import torch

        from mosaic_spec.learning.push.policy import DiffusionController, load_policy

        torch.set_num_threads(threads)
        controller = DiffusionController(load_policy(checkpoint))
    return {"policy": policy, **runner.run(controller, progress=progress)}


def summarise(pushes: list[dict[str, Any]], config: EvalConfig) -> dict[str, Any]:
    """Success rate, error distribution, inference and wall times of evaluated pushes."""
    errors = [p["final_error_m"] for p in pushes]
    inference = [v for p in pushes for v in p["inference_s"]]
    bins = [0.0, 0.01, 0.02, 0.05, math.inf]
    labels = ["<1 cm", "1-2 cm", "2-5 cm", ">5 cm"]
    histogram = {label: int(sum(lo <= e < hi for e in errors))
                 for label, lo, hi in zip(labels, bins[:-1], bins[1:], strict=True)}
    return {
        "pairs": len(pushes), "seed": config.seed, "approach": config.approach,
        "success_rate": round(sum(p["success"] for p in pushes) / max(1, len(pushes)), 4),
        "criterion": (f"final position within {config.position_tol_m * 100:.0f} cm and "
                      f"orientation within {config.angle_tol_deg:.0f} deg; the plate is "
                      "axisymmetric, so orientation error is its tilt and the angle criterion "
                      "holds trivially while it lies flat (yaw error is reported only)"),
        "final_error_m": {**_stats(errors), "histogram": histogram},
        "initial_distance_m": _stats([p["initial_distance_m"] for p in pushes]),
        "tilt_deg": _stats([p["tilt_deg"] for p in pushes], digits=2),
        "yaw_error_deg": _stats([p["yaw_error_deg"] for p in pushes], digits=1),
        "inference_ms_per_chunk": {**_stats(inference, 1000.0, 2), "calls": len(inference)},
        "wall_s_per_push": _stats([p["wall_s"] for p in pushes], digits=2),
        "sim_s_per_push": _stats([p["sim_s"] for p in pushes], digits=2),
        "reapproaches_per_push": round(float(np.mean([p["reapproaches"] for p in pushes]))
                                       if pushes else 0.0, 2),
        "failures": dict(Counter(p["reason"] or "missed" for p in pushes if not p["success"])),
        "pushes": pushes,
    }
