"""``mosaic skills bench``: success rates, failure reasons and timings of every skill of a task.

Generators are called from ``state=None`` (their own islands). Connectors are
called between boundaries the way the planner would pair them: from the
start and from generator ends, to generator starts and to the goal, keeping
only pairs that their precheck admits. Everything is a real rollout.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from mosaic_spec.errors import MosaicError, PluginError
from mosaic_spec.profiling import PhaseProfile
from mosaic_spec.results import SkillCrash
from mosaic_spec.runtime.task import CompiledTask, TaskRef, check_task, open_task
from mosaic_spec.sdk import Connector, Generator, SkillResult, Target
from mosaic_spec.state import WorldState

__all__ = ["SkillBenchRow", "bench_skills", "bench_task_skills"]


@dataclass
class SkillBenchRow:
    """Figures of one skill in one role."""

    skill: str
    role: str
    calls: int = 0
    successes: int = 0
    reasons: Counter[str] = field(default_factory=Counter)
    wall_s: list[float] = field(default_factory=list)
    solve_s: list[float] = field(default_factory=list)
    sim_s: list[float] = field(default_factory=list)
    simulated_s: float = 0.0
    # Seconds per phase summed over the calls (``--profile``; see mosaic_spec.profiling).
    phases_s: dict[str, float] = field(default_factory=dict)
    # Why the skill's calls stopped: it raised (one line), and the file with the traceback.
    crash: str | None = None
    traceback_file: str | None = None

    def add(self, result: SkillResult, wall: float) -> None:
        """Count one call."""
        self.calls += 1
        self.successes += int(result.ok)
        if not result.ok:
            self.reasons[str(result.reason)] += 1
        self.wall_s.append(wall)
        self.solve_s.append(result.solve_time_s)
        self.sim_s.append(result.sim_wall_time_s)
        self.simulated_s += result.simulated_s

    def to_json(self) -> dict[str, Any]:
        """Summary figures, JSON-ready."""
        def q(values: list[float], p: float) -> float | None:
            return round(float(np.percentile(values, p)), 3) if values else None

        sim_wall = sum(self.sim_s)
        return {
            "skill": self.skill, "role": self.role, "calls": self.calls,
            "success_rate": round(self.successes / self.calls, 3) if self.calls else None,
            "failure_reasons": dict(self.reasons),
            "wall_s": {"median": q(self.wall_s, 50), "p90": q(self.wall_s, 90)},
            "solve_s": {"median": q(self.solve_s, 50), "p90": q(self.solve_s, 90)},
            "sim_s": {"median": q(self.sim_s, 50), "p90": q(self.sim_s, 90)},
            "real_time_factor": round(self.simulated_s / sim_wall, 2) if sim_wall else None,
            **({"phases_s_per_call": {k: round(v / self.calls, 4)
                                      for k, v in self.phases_s.items()}}
               if self.phases_s and self.calls else {}),
            **({"crash": self.crash, "traceback_file": self.traceback_file}
               if self.crash else {}),
        }


def bench_skills(task: CompiledTask, samples: int, seed: int = 0,
                 on_call: Callable[[str], None] | None = None,
                 profile: bool = False, crash_dir: Path | None = None) -> list[SkillBenchRow]:
    """Run every skill ``samples`` times on a compiled task.

    A skill that raises stops its own calls, not the bench: its row says what it raised,
    and its traceback is written to ``crash_dir`` (``out/skills-bench`` by default), in a
    file the row names; the other skills go on.

    Args:
        task: The compiled task.
        samples: Calls per skill and role.
        seed: Seed of every random choice.
        on_call: Called after each call with the skill's name (for progress bars).
        profile: Split each call's wall time by phase (:mod:`mosaic_spec.profiling`).
        crash_dir: Where the tracebacks of skills that raised are written.
    """
    rng = np.random.default_rng(seed)
    rows: dict[tuple[str, str], SkillBenchRow] = {}
    starts: list[WorldState] = []   # generator starts: connector targets
    ends: list[WorldState] = [task.start]  # sources

    def call(name: str, role: str, fn: Callable[[], SkillResult]) -> SkillResult:
        t0 = time.perf_counter()
        with PhaseProfile() if profile else nullcontext() as phases:
            result = _named_crash(name, role, fn)
        row = rows.setdefault((name, role), SkillBenchRow(name, role))
        row.add(result, time.perf_counter() - t0)
        if isinstance(phases, PhaseProfile):
            for key, seconds in phases.seconds.items():
                row.phases_s[key] = row.phases_s.get(key, 0.0) + seconds
        if on_call is not None:
            on_call(name)
        return result

    def crashed(name: str, role: str, error: _Crashed) -> None:
        folder = crash_dir if crash_dir is not None else Path("out") / "skills-bench"
        folder.mkdir(parents=True, exist_ok=True)
        file = folder / f"{name}.{role}.traceback.txt"
        file.write_text(error.crash.traceback, encoding="utf-8")
        row = rows.setdefault((name, role), SkillBenchRow(name, role))
        row.crash, row.traceback_file = error.message, str(file)

    for name, skill in ((str(key), skill) for key, skill in task.skills.items()):
        if not (isinstance(skill, Generator) and skill.is_generator):
            continue
        try:
            for _ in range(samples):
                theta = _named_crash(name, "sample_theta", partial(skill.sample_theta, rng))
                result = call(name, "generator", partial(skill.generate, None, theta, rng))
                if result.ok and result.end is not None:
                    starts.append(result.start)
                    ends.append(result.end)
        except _Crashed as error:
            crashed(name, "generator", error)
    targets: list[Target] = [*starts, task.goal]
    for name, skill in ((str(key), skill) for key, skill in task.skills.items()):
        if not (isinstance(skill, Connector) and skill.is_connector):
            continue
        try:
            pairs = [(s, t) for s in ends for t in targets
                     if _named_crash(name, "precheck", partial(skill.precheck, s, t)) is None]
            for _ in range(samples if pairs else 0):
                source, target = pairs[int(rng.integers(len(pairs)))]
                theta = _named_crash(name, "sample_theta", partial(skill.sample_theta, rng))
                call(name, "connector", partial(skill.connect, source, target, theta, rng))
        except _Crashed as error:
            crashed(name, "connector", error)
    return list(rows.values())


R = TypeVar("R")


class _Crashed(PluginError):
    """A skill raised during the bench; carries the crash with its traceback."""

    def __init__(self, message: str, crash: SkillCrash) -> None:
        super().__init__(message, code="skill_crashed")
        self.crash = crash


def _named_crash(skill: str, during: str, fn: Callable[[], R]) -> R:
    """``fn()``; an exception it raises becomes one line naming the skill (that skill's
    calls stop: every later one would be measured on a bug)."""
    try:
        return fn()
    except (MosaicError, KeyboardInterrupt):
        raise
    except Exception as exc:
        crash = SkillCrash.of(exc)
        raise _Crashed(f"skill '{skill}' raised {crash.error_type} in {during}: "
                       f"{crash.message} (at {crash.where})", crash) from exc


def bench_task_skills(ref: TaskRef, samples: int, seed: int = 0, *,
                      on_start: Callable[[int], None] | None = None,
                      on_call: Callable[[str], None] | None = None,
                      profile: bool = False,
                      crash_dir: Path | None = None) -> list[SkillBenchRow]:
    """Compile a task and run :func:`bench_skills` on it.

    Args:
        ref: The task.
        samples: Calls per skill and role.
        seed: Seed of every random choice.
        on_start: Called once the task is compiled, with the number of calls to come
            (``samples`` per skill and role; fewer when no connector pair passes its
            precheck).
        on_call: Called after each call with the skill's name.
        profile: Split each call's wall time by phase.
        crash_dir: Where the tracebacks of skills that raised are written.

    Raises:
        MosaicError: If the task does not load, its scene does not compile, or it fails any
            other check of ``mosaic validate`` (every issue, located).
    """
    check_task(ref)
    task = open_task(ref)
    if on_start is not None:
        on_start(samples * sum(len(s.roles) for s in task.skills.values()))
    return bench_skills(task, samples, seed, on_call=on_call, profile=profile,
                        crash_dir=crash_dir)
