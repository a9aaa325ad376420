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
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from mosaic_spec.planners.problem import SkillWorld
from mosaic_spec.skills.base import SkillResult
from mosaic_spec.state import WorldState

__all__ = ["SkillBenchRow", "bench_skills"]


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

    def add(self, result: SkillResult, wall: float) -> None:
        """Count one call."""
        self.calls += 1
        self.successes += int(result.ok)
        if not result.ok:
            self.reasons[str(result.reason)] += 1
        self.wall_s.append(wall)
        self.solve_s.append(result.solve_time_s)
        self.sim_s.append(result.sim_time_s)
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
        }


def bench_skills(world: SkillWorld, samples: int, seed: int = 0,
                 on_call: Callable[[str], None] | None = None) -> list[SkillBenchRow]:
    """Run every skill ``samples`` times on a task's world.

    Args:
        world: The task's compiled world.
        samples: Calls per skill and role.
        seed: Seed of every random choice.
        on_call: Called after each call with the skill's name (for progress bars).
    """
    rng = np.random.default_rng(seed)
    rows: dict[tuple[str, str], SkillBenchRow] = {}
    starts: list[WorldState] = []   # generator starts: connector targets
    ends: list[WorldState] = [world.start]  # sources

    def call(name: str, role: str, fn: Callable[[], SkillResult]) -> SkillResult:
        t0 = time.perf_counter()
        result = fn()
        row = rows.setdefault((name, role), SkillBenchRow(name, role))
        row.add(result, time.perf_counter() - t0)
        if on_call is not None:
            on_call(name)
        return result

    for name, skill in world.skills.items():
        if "generator" not in skill.roles:
            continue
        for _ in range(samples):
            theta = skill.sample_theta(rng)
            result = call(name, "generator", partial(skill.generate, None, theta, rng))
            if result.ok and result.end is not None:
                starts.append(result.start)
                ends.append(result.end)
    for name, skill in world.skills.items():
        if "connector" not in skill.roles:
            continue
        pairs = [(s, t) for s in ends for t in [*starts, world.goal]
                 if skill.precheck(s, t) is None]
        if not pairs:
            continue
        for _ in range(samples):
            source, target = pairs[int(rng.integers(len(pairs)))]
            theta = skill.sample_theta(rng)
            call(name, "connector", partial(skill.connect, source, target, theta, rng))
    return list(rows.values())
