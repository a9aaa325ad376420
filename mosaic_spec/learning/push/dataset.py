"""Demonstrations for the push policy: the scripted expert in the real Drake scene.

Each episode draws a start and a target plate pose (:class:`PairDistribution`)
from its own generator, seeded by ``[seed, index]``, and records the expert's
push: the observation and the named pusher position at every tick. Generation is
resumable: finished episodes are flushed to ``push_demos.partial.npz`` every few
episodes, and a rerun with the same config continues where the last one stopped,
producing the same dataset as an uninterrupted run. The result is a compressed
``push_demos.npz`` beside ``push_demos.json`` (the config that made it, a summary,
and a content hash of the arrays).

Arrays of ``push_demos.npz``: ``obs`` (N, 10) and ``actions`` (N, 2) per tick,
``episode_ends`` (E,) (exclusive end index of each episode), and per episode
``starts`` and ``targets`` (E, 3: x, y, yaw), ``final_error_m`` (E,).
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mosaic_spec.errors import MosaicError
from mosaic_spec.geometry import FloatArray, quat_from_rpy
from mosaic_spec.learning.push.expert import ExpertConfig, ScriptedExpert
from mosaic_spec.sdk import SkillContext
from mosaic_spec.skills.push._private import PushSettings, target_box
from mosaic_spec.skills.push.executor import PushExecutor
from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.task_geometry import TopFace

__all__ = ["DatasetConfig", "PairDistribution", "arrays_hash", "generate", "load_dataset"]

DATA_NAME = "push_demos"
Progress = Callable[[int, int, str], None]
"""``progress(done, total, note)``, called after every episode."""


@dataclass(frozen=True)
class PairDistribution:
    """Where pushes start and end.

    Attributes:
        start_margin_m: The start plate's rim stays this far inside every table edge.
        overhang_edges: Edges a target may overhang: the sides that Pick grasps from.
            Overhangs of the near and far edges are left out, because recovering an
            overshoot there needs the pusher beside the robot base or beyond its reach.
        max_overhang_m: Largest target overhang of those edges (Pick uses 5-8 cm).
        min_distance_m: Shortest push.
        max_distance_m: Longest push (scenario (a) needs about 0.45 m to a side edge).
    """

    start_margin_m: float = 0.05
    overhang_edges: tuple[str, ...] = ("-y", "+y")
    max_overhang_m: float = 0.08
    min_distance_m: float = 0.05
    max_distance_m: float = 0.55

    def sample(self, face: TopFace, radius: float, rng: np.random.Generator
               ) -> tuple[FloatArray, FloatArray]:
        """A start and a target, each ``[x, y, yaw]``, on table face ``face``."""
        lo_s = face.lo + radius + self.start_margin_m
        hi_s = face.hi - radius - self.start_margin_m
        lo_t, hi_t = target_box(face, radius, self.overhang_edges, self.max_overhang_m)
        while True:
            start = np.array([*rng.uniform(lo_s, hi_s), rng.uniform(-math.pi, math.pi)])
            target = np.array([*rng.uniform(lo_t, hi_t), rng.uniform(-math.pi, math.pi)])
            d = float(np.linalg.norm(target[:2] - start[:2]))
            if self.min_distance_m <= d <= self.max_distance_m:
                return start, target


@dataclass(frozen=True)
class DatasetConfig:
    """What ``mosaic train push`` generates demonstrations from.

    Attributes:
        task: Task file whose scene is used (relative to the working directory).
        object: The plate.
        fixture: The table.
        episodes: Number of expert pushes attempted.
        seed: Seed of episode ``i``'s generator, ``[seed, i]``.
        out_of_place_fraction: Share of episodes whose pusher starts at a random spot
            round the plate, so that re-approaches and recoveries are demonstrated.
        success_tolerance_m: Episodes ending farther from the target are left out.
        pairs: Start and target distribution.
        expert: Expert gains.
        settings: Execution settings (the same in evaluation and in the skill).
    """

    task: str = "tasks/plate_transport.yaml"
    object: str = "plate"
    fixture: str = "table"
    episodes: int = 500
    seed: int = 0
    out_of_place_fraction: float = 0.3
    success_tolerance_m: float = 0.02
    pairs: PairDistribution = field(default_factory=PairDistribution)
    expert: ExpertConfig = field(default_factory=ExpertConfig)
    settings: PushSettings = field(default_factory=PushSettings)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return json.loads(json.dumps(asdict(self)))

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> DatasetConfig:
        """Inverse of :meth:`to_json`."""
        d = dict(data)
        pairs = dict(d.pop("pairs"))
        pairs["overhang_edges"] = tuple(pairs["overhang_edges"])
        return cls(pairs=PairDistribution(**pairs), expert=ExpertConfig(**d.pop("expert")),
                   settings=PushSettings(**d.pop("settings")), **d)


def arrays_hash(arrays: dict[str, np.ndarray]) -> str:
    """SHA-256 of array names, dtypes, shapes and bytes (zip timestamps do not count)."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape};".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _save(path: Path, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
    """Write ``path`` (.npz) and its .json atomically (rename after writing)."""
    tmp = path.with_suffix(".tmp.npz")
    savez: Any = np.savez_compressed
    savez(tmp, **arrays)
    tmp.replace(path)
    json_path = path.with_suffix(".json")
    tmp_json = json_path.with_suffix(".tmp.json")
    tmp_json.write_text(json.dumps(meta, indent=2) + "\n")
    tmp_json.replace(json_path)


def load_dataset(path: Path) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The arrays of a finished dataset and its JSON metadata."""
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    return arrays, json.loads(path.with_suffix(".json").read_text())


def _empty() -> dict[str, list[np.ndarray]]:
    return {"obs": [], "actions": [], "starts": [], "targets": [],
            "final_error_m": []}


def generate(config: DatasetConfig, out_dir: Path, *, progress: Progress | None = None,
             flush_every: int = 10) -> Path:
    """Generate (or finish generating) the demonstrations; the path of ``push_demos.npz``.

    Args:
        config: What to generate.
        out_dir: Folder of the dataset (created).
        progress: Called after every episode (after it was saved, if it was).
        flush_every: Episodes between saves of the partial dataset (what a resume keeps).

    Raises:
        MosaicError: A partial or finished dataset in ``out_dir`` was made with another config.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    final, partial = out_dir / f"{DATA_NAME}.npz", out_dir / f"{DATA_NAME}.partial.npz"
    wanted = config.to_json()
    for existing in (final, partial):
        if existing.exists():
            meta = json.loads(existing.with_suffix(".json").read_text())
            if meta["config"] != wanted:
                raise MosaicError(f"{existing} was generated with another config; remove it "
                                  "or generate into another folder")
            if existing is final:
                return final
    rec = _empty()
    done, kept, elapsed = 0, 0, 0.0
    if partial.exists():
        arrays, meta = load_dataset(partial)
        done, elapsed = int(meta["next_episode"]), float(meta["wall_time_s"])
        ends = np.concatenate([[0], arrays["episode_ends"]])
        for i in range(len(arrays["episode_ends"])):
            rec["obs"].append(arrays["obs"][ends[i]:ends[i + 1]])
            rec["actions"].append(arrays["actions"][ends[i]:ends[i + 1]])
            for key in ("starts", "targets", "final_error_m"):
                rec[key].append(arrays[key][i])
        kept = len(arrays["episode_ends"])
    context = SkillContext.for_task(load_task(config.task))
    executor = PushExecutor(context, config.object, config.fixture, config.settings)
    expert = ScriptedExpert(config.expert, contact_distance_m=executor.contact_distance)
    base = context.start_state()
    z = base.X_WO[config.object][2]
    t_run = time.perf_counter()
    for index in range(done, config.episodes):
        rng = np.random.default_rng([config.seed, index])
        start_xyt, target = config.pairs.sample(executor.face, executor.radius, rng)
        X = np.array([start_xyt[0], start_xyt[1], z, *quat_from_rpy([0, 0, start_xyt[2]])])
        pusher = None
        if rng.uniform() < config.out_of_place_fraction:
            angle = rng.uniform(-math.pi, math.pi)
            r = executor.contact_distance + rng.uniform(0.015, 0.05)
            pusher = start_xyt[:2] + r * np.array([math.cos(angle), math.sin(angle)])
        outcome = executor.run(base.with_objects(**{config.object: X}), target, expert, rng,
                               approach=False, pusher_start=pusher)
        error = (float(np.linalg.norm(outcome.end.X_WO[config.object][:2] - target[:2]))
                 if outcome.rollout is not None else math.inf)
        good = (outcome.reason is None and outcome.rollout is not None and outcome.rollout.ok
                and error <= config.success_tolerance_m and len(outcome.actions) > 0)
        if good:
            rec["obs"].append(outcome.observations.astype(np.float32))
            rec["actions"].append(outcome.actions.astype(np.float32))
            rec["starts"].append(start_xyt)
            rec["targets"].append(target)
            rec["final_error_m"].append(np.asarray(error))
            kept += 1
        finished = index + 1
        if finished % flush_every == 0 or finished == config.episodes:
            wall = elapsed + time.perf_counter() - t_run
            arrays = _pack(rec)
            meta = {"config": wanted, "next_episode": finished, "kept": kept,
                    "wall_time_s": round(wall, 1)}
            if finished < config.episodes:
                _save(partial, arrays, meta)
            else:
                meta.update({"samples": len(arrays["obs"]), "sha256": arrays_hash(arrays),
                             "success_rate": kept / max(1, config.episodes)})
                _save(final, arrays, meta)
                partial.unlink(missing_ok=True)
                partial.with_suffix(".json").unlink(missing_ok=True)
        if progress is not None:
            progress(finished, config.episodes, f"kept {kept} of {finished}")
    return final


def _pack(rec: dict[str, list[np.ndarray]]) -> dict[str, np.ndarray]:
    lengths = [len(a) for a in rec["actions"]]
    return {
        "obs": (np.concatenate(rec["obs"]) if rec["obs"]
                else np.zeros((0, 10), np.float32)),
        "actions": (np.concatenate(rec["actions"]) if rec["actions"]
                    else np.zeros((0, 2), np.float32)),
        "episode_ends": np.cumsum(lengths).astype(np.int64),
        "starts": np.array(rec["starts"], dtype=np.float64).reshape(-1, 3),
        "targets": np.array(rec["targets"], dtype=np.float64).reshape(-1, 3),
        "final_error_m": np.array(rec["final_error_m"], dtype=np.float64),
    }
